// The command line as a user meets it: help, version, and bad values with their exit code and message.
#include "support/run_cli.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace fl::test {
namespace {

TEST(Cli, HelpAndVersion) {
    CliResult help = runFlarelab({"--help"});
    EXPECT_EQ(help.exitCode, 0);
    EXPECT_NE(help.output.find("capture"), std::string::npos);
    EXPECT_NE(help.output.find("view"), std::string::npos);
    CliResult version = runFlarelab({"--version"});
    EXPECT_EQ(version.exitCode, 0);
    EXPECT_NE(version.output.find(FLARELAB_VERSION), std::string::npos);
    CliResult sub = runFlarelab({"capture", "--help"});
    EXPECT_EQ(sub.exitCode, 0);
    EXPECT_NE(sub.output.find("--width"), std::string::npos);
    EXPECT_NE(sub.output.find("--out"), std::string::npos);
}

struct BadValue {
    std::vector<std::string> args;
    std::string expectedInMessage;
};

TEST(Cli, BadValuesFailWithAClearMessage) {
    std::string out = makeTempDir("cli");
    std::vector<BadValue> cases = {
        {{"capture", "--out", out, "--width", "0"}, "--width"},
        {{"capture", "--out", out, "--width", "-5"}, "--width"},
        {{"capture", "--out", out, "--width", "abc"}, "--width"},
        {{"capture", "--out", out, "--height", "99999"}, "--height"},
        {{"capture", "--out", out, "--tonemap", "sepia"}, "--tonemap"},
        {{"capture", "--out", out, "--exposure-ev100", "nan"}, "--exposure-ev100"},
        {{"capture"}, "--out"},
        {{"capture", "--out", "/proc/version/x"}, "/proc/version/x"},
        {{"view", "--width", "1.5"}, "--width"},
        {{"render", "--out", out + "/x.png", "--ghost-raster", "dots"}, "--ghost-raster"},
        {{"render", "--out", out + "/x.png", "--coatings", "double"}, "--coatings"},
        {{"reference", "ghosts", "--lens", "lenses/dgauss-50mm.lens", "--sun-deg", "5,0", "--out", out + "/r.exr",
          "--coatings", "triple"}, "--coatings"},
        {{"view", "--lens-dir", out + "/no-such-folder"}, "--lens-dir"},
        {{"lens", "list"}, "folder"},
        {{"bench", "frame", "--overlay", "maybe"}, "--overlay"},
        {{"bench", "frame", "--sizes", "640x"}, "--sizes"},
        {{"capture", repoPath("scripts/captures/demo.json"), "--out", out, "--part", "4/4"}, "--part"},
        {{"capture", repoPath("scripts/captures/demo.json"), "--out", out, "--part", "1"}, "--part"},
        {{"capture", repoPath("scripts/captures/demo.json"), "--out", out, "--frames", "3-12"}, "--frames"},
        {{"capture", "--out", out, "--part", "0/2"}, "--part"},
        {{"flare", "compare", "--lens", repoPath("lenses/dgauss-50mm.lens"), "--grid", "0"}, "--flare-quality"},
        {{"flare", "compare", "--lens", repoPath("lenses/dgauss-50mm.lens"), "--grid", "2"}, "--grid"},
        {{"flare", "compare", "--lens", repoPath("lenses/dgauss-50mm.lens"), "--cut-loss-budget", "0.01"},
         "--cut-loss-budget"},
        {{"flare", "compare", "--lens", repoPath("lenses/dgauss-50mm.lens"), "--flare-quality", "best"}, "--flare-quality"},
        {{"frobnicate"}, "frobnicate"},
        {{}, "subcommand"},
    };
    for (const BadValue& c : cases) {
        CliResult r = runFlarelab(c.args);
        std::string joined;
        for (const std::string& a : c.args)
            joined += a + " ";
        EXPECT_NE(r.exitCode, 0) << joined << "\n" << r.output;
        EXPECT_LT(r.exitCode, 128) << "crashed: " << joined << "\n" << r.output;
        EXPECT_NE(r.output.find(c.expectedInMessage), std::string::npos) << joined << "\n" << r.output;
    }
}

// What a render farm's task would render, without a GPU: the demo's 12 frames in 4 parts of 3 (written out).
TEST(Cli, CapturePlanNamesTheFramesOfAPart) {
    std::string out = makeTempDir("plan") + "/never";
    CliResult r = runFlarelab({"capture", repoPath("scripts/captures/demo.json"), "--out", out, "--part", "1/4",
                               "--plan"});
    ASSERT_EQ(r.exitCode, 0) << r.output;
    for (const char* line : {"frames=12\n", "fps=6\n", "name=demo_%04d\n", "png=1\n", "first=3\n", "last=5\n",
                             "count=3\n"})
        EXPECT_NE(r.output.find(line), std::string::npos) << line << " in\n" << r.output;
    CliResult some = runFlarelab({"capture", repoPath("scripts/captures/demo.json"), "--out", out, "--frames",
                                  "4-9", "--part", "1/2", "--plan"});
    ASSERT_EQ(some.exitCode, 0) << some.output;
    EXPECT_NE(some.output.find("first=7\nlast=9\n"), std::string::npos) << some.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << "--plan renders and writes nothing";
}

TEST(Cli, ViewWithoutDisplayFailsCleanly) {
    CliResult r = runFlarelab({"view", "--frames", "1"}, {"DISPLAY=", "WAYLAND_DISPLAY="});
    EXPECT_NE(r.exitCode, 0);
    EXPECT_LT(r.exitCode, 128) << r.output;
    EXPECT_NE(r.output.find("display"), std::string::npos) << r.output;
}

} // namespace
} // namespace fl::test
