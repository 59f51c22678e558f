// The command line as a user meets it: help, version, and bad values with their exit code and message.
#include "support/run_cli.h"

#include <gtest/gtest.h>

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

TEST(Cli, ViewWithoutDisplayFailsCleanly) {
    CliResult r = runFlarelab({"view", "--frames", "1"}, {"DISPLAY=", "WAYLAND_DISPLAY="});
    EXPECT_NE(r.exitCode, 0);
    EXPECT_LT(r.exitCode, 128) << r.output;
    EXPECT_NE(r.output.find("display"), std::string::npos) << r.output;
}

} // namespace
} // namespace fl::test
