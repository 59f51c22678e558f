// Scripted captures as a pipeline runs them: byte-identical PNGs from two runs, a run killed mid-way and
// resumed gives the same files as an uninterrupted one and leaves nothing truncated, a frame range renders
// only its frames, and a bad script fails before any frame is written.
#include "capture/image_io.h"
#include "support/run_cli.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <fcntl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace fl::test {
namespace {

namespace fs = std::filesystem;

std::string writeScript(const std::string& dir, int frames) {
    std::string path = dir + "/shot.json";
    std::ofstream(path) << R"({
  "scene": ")" << repoPath("scenes/outdoor.gltf") << R"(",
  "lens": ")" << repoPath("lenses/dgauss-50mm.lens") << R"(",
  "width": 96, "height": 54, "frames": )" << frames << R"(, "fps": 4,
  "output": {"name": "f_%04d", "layers": ["beauty", "scene", "flare"]},
  "sun": {"keys": [{"time": 0, "azimuth_deg": -6, "elevation_deg": 4}, {"time": 2, "azimuth_deg": 6, "elevation_deg": 5}]},
  "shots": [{"from": 0, "to": )" << frames - 1 << R"(, "overlay": true}]
})";
    return path;
}

std::vector<uint8_t> bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), {});
}

std::vector<std::string> listing(const std::string& dir) {
    std::vector<std::string> names;
    for (const fs::directory_entry& e : fs::directory_iterator(dir))
        names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

TEST(CaptureScriptCli, TwoRunsGiveIdenticalPngs) {
    std::string dir = makeTempDir("capdet");
    std::string script = writeScript(dir, 2);
    CliResult a = runFlarelab({"capture", script, "--out", dir + "/a"}, {"FLARELAB_VALIDATE=1"});
    ASSERT_EQ(a.exitCode, 0) << a.output;
    CliResult b = runFlarelab({"capture", script, "--out", dir + "/b"}, {"FLARELAB_VALIDATE=1"});
    ASSERT_EQ(b.exitCode, 0) << b.output;
    for (const char* f : {"f_0000.png", "f_0001.png"})
        EXPECT_EQ(bytes(dir + "/a/" + f), bytes(dir + "/b/" + f)) << f;
    ExrImage exr = readExr(dir + "/a/f_0001.exr");
    EXPECT_EQ(exr.layers, (std::vector<std::string>{"", "flare", "scene"}));
    EXPECT_EQ(exr.attributes["flarelab.frame"], "1");
    EXPECT_TRUE(fs::exists(dir + "/a/contact_sheet.png"));
}

// The "scene" layer is copied from the beauty's own frame before its flare is drawn; without a PNG the capture
// draws the scene view on its own (no beauty to copy from), the independent reference: the same pixels, and the
// flare layer is the beauty less that scene.
TEST(CaptureScriptCli, TheSceneLayerIsTheSceneDrawnAlone) {
    std::string dir = makeTempDir("capscene");
    std::string copied = writeScript(dir, 2);
    std::string alone = dir + "/alone.json";
    {
        std::ifstream in(copied);
        std::string text((std::istreambuf_iterator<char>(in)), {});
        const std::string layers = R"("layers": ["beauty", "scene", "flare"])";
        const size_t at = text.find(layers);
        ASSERT_NE(at, std::string::npos);
        text.replace(at, layers.size(), R"("png": false, "layers": ["scene", "beauty", "flare"])");
        std::ofstream(alone) << text;
    }
    CliResult a = runFlarelab({"capture", copied, "--out", dir + "/copied"}, {"FLARELAB_VALIDATE=1"});
    ASSERT_EQ(a.exitCode, 0) << a.output;
    CliResult b = runFlarelab({"capture", alone, "--out", dir + "/alone"}, {"FLARELAB_VALIDATE=1"});
    ASSERT_EQ(b.exitCode, 0) << b.output;
    for (const char* f : {"f_0000.exr", "f_0001.exr"}) {
        ExrImage x = readExr(dir + "/copied/" + f), y = readExr(dir + "/alone/" + f);
        ASSERT_EQ(x.rgba["scene"].size(), y.rgba["scene"].size()) << f;
        EXPECT_EQ(x.rgba["scene"], y.rgba["scene"]) << f;
        EXPECT_EQ(x.rgba[""], y.rgba[""]) << f;
        double flare = 0.0;
        for (size_t i = 0; i < x.rgba[""].size(); ++i)
            if (i % 4 != 3) flare += std::max(0.0f, x.rgba[""][i] - x.rgba["scene"][i]);
        EXPECT_GT(flare, 0.0) << f << ": the beauty has its flare over the scene";
    }
}

TEST(CaptureScriptCli, KilledRunResumesToTheSameFiles) {
    std::string dir = makeTempDir("capresume");
    std::string script = writeScript(dir, 4);
    CliResult full = runFlarelab({"capture", script, "--out", dir + "/full"});
    ASSERT_EQ(full.exitCode, 0) << full.output;

    // Start a run and kill it once its first frame is on disk.
    fs::create_directories(dir + "/cut");
    pid_t pid = fork();
    if (pid == 0) {
        int null = open("/dev/null", O_WRONLY);
        dup2(null, 1);
        dup2(null, 2);
        execl(FLARELAB_EXE, FLARELAB_EXE, "capture", script.c_str(), "--out", (dir + "/cut").c_str(), nullptr);
        _exit(127);
    }
    auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (!fs::exists(dir + "/cut/f_0000.exr") && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(fs::exists(dir + "/cut/f_0000.exr"));
    EXPECT_FALSE(fs::exists(dir + "/cut/f_0003.png")) << "the run was meant to be cut short";
    // Whatever is there under a final name is complete: it decodes.
    for (const std::string& name : listing(dir + "/cut")) {
        if (name[0] != '.' && name.size() > 4 && name.substr(name.size() - 4) == ".png") {
            EXPECT_NO_THROW(readPng(dir + "/cut/" + name)) << name;
        }
    }

    CliResult resumed = runFlarelab({"capture", script, "--out", dir + "/cut", "--resume"}, {"FLARELAB_VALIDATE=1"});
    ASSERT_EQ(resumed.exitCode, 0) << resumed.output;
    EXPECT_NE(resumed.output.find("already there"), std::string::npos) << resumed.output;
    EXPECT_EQ(listing(dir + "/cut"), listing(dir + "/full"));
    for (const std::string& name : listing(dir + "/full"))
        EXPECT_EQ(bytes(dir + "/cut/" + name), bytes(dir + "/full/" + name)) << name;
}

TEST(CaptureScriptCli, FrameRangeAndBadScript) {
    std::string dir = makeTempDir("caprange");
    std::string script = writeScript(dir, 4);
    // Leftovers of a killed run: this range's are removed, another part's (which may be writing it right now
    // on another machine of a farm) are left alone.
    fs::create_directories(dir + "/r");
    std::ofstream(dir + "/r/.f_0002.tmp4242.png") << "cut short";
    std::ofstream(dir + "/r/.f_0000.tmp4242.exr") << "another part's";
    CliResult r = runFlarelab({"capture", script, "--out", dir + "/r", "--frames", "2-3"}, {"FLARELAB_VALIDATE=1"});
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(listing(dir + "/r"), (std::vector<std::string>{".f_0000.tmp4242.exr", "f_0002.exr", "f_0002.png",
                                                             "f_0003.exr", "f_0003.png"}));
    CliResult bad = runFlarelab({"capture", script, "--out", dir + "/r2", "--frames", "3-9"});
    EXPECT_EQ(bad.exitCode, 1);
    EXPECT_NE(bad.output.find("--frames"), std::string::npos) << bad.output;
    std::ofstream(dir + "/bad.json") << "{\n  \"scene\": \"" << repoPath("scenes/outdoor.gltf")
                                     << "\",\n  \"frames\": 3,\n  \"shots\": [{\"from\": 0, \"to\": 2, \"view\": \"x\"}]\n}";
    CliResult badScript = runFlarelab({"capture", dir + "/bad.json", "--out", dir + "/r3"});
    EXPECT_EQ(badScript.exitCode, 1);
    EXPECT_NE(badScript.output.find("bad.json:4:"), std::string::npos) << badScript.output;
    EXPECT_TRUE(!fs::exists(dir + "/r3") || fs::is_empty(dir + "/r3"));
}

} // namespace
} // namespace fl::test
