// The viewer in a real window under Xvfb: it opens, draws a few frames, reads one back. The window's frame
// must match the headless capture of the same size (same renderer, only the presenter differs).
#include "capture/image_io.h"
#include "support/run_cli.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace fl::test {
namespace {

TEST(WindowXvfb, ViewerDrawsFramesMatchingHeadless) {
    std::string out = makeTempDir("window");
    std::string shot = out + "/window.png";
    CliResult r = runProcess({"xvfb-run", "-a", "-s", "-screen 0 640x480x24", FLARELAB_EXE, "view", "--frames", "5",
                              "--width", "320", "--height", "180", "--no-vsync", "--no-overlay", "--screenshot", shot},
                             {"FLARELAB_VALIDATE=1"});
    ASSERT_EQ(r.exitCode, 0) << r.output;
    PngImage window = readPng(shot);
    ASSERT_EQ(window.width, 320);
    ASSERT_EQ(window.height, 180);
    CliResult c = runFlarelab({"capture", "--out", out, "--width", "320", "--height", "180"}, {"FLARELAB_VALIDATE=1"});
    ASSERT_EQ(c.exitCode, 0) << c.output;
    PngImage headless = readPng(out + "/frame_0000.png");
    int maxDiff = 0;
    for (size_t i = 0; i < window.rgba8.size(); i += 4)
        for (int ch = 0; ch < 3; ++ch)
            maxDiff = std::max(maxDiff, std::abs(int(window.rgba8[i + ch]) - int(headless.rgba8[i + ch])));
    EXPECT_LE(maxDiff, 1);
}

// Simulated key presses change what the window shows: V switches the debug view, N isolates the next ghost,
// O hides the overlay, L takes the next lens; each screenshot differs from the plain one.
TEST(WindowXvfb, KeyPressesSwitchViewGhostAndOverlay) {
    std::string out = makeTempDir("window-keys");
    auto shot = [&](const std::string& keys, const std::string& name) {
        std::vector<std::string> args = {"xvfb-run", "-a", "-s", "-screen 0 640x480x24", FLARELAB_EXE, "view",
                                         repoPath("scenes/outdoor.gltf"), "--lens", repoPath("lenses/dgauss-50mm.lens"),
                                         "--frames", "6", "--width", "160", "--height", "90", "--no-vsync",
                                         "--screenshot", out + "/" + name};
        if (!keys.empty()) {
            args.push_back("--keys");
            args.push_back(keys);
        }
        CliResult r = runProcess(args, {"FLARELAB_VALIDATE=1"});
        EXPECT_EQ(r.exitCode, 0) << r.output;
        return readPng(out + "/" + name).rgba8;
    };
    std::vector<uint8_t> plain = shot("", "plain.png");
    std::vector<uint8_t> view = shot("V", "view.png");       // beauty -> flare view
    std::vector<uint8_t> ghost = shot("N", "ghost.png");     // the first ghost alone
    std::vector<uint8_t> bare = shot("O", "bare.png");       // overlay hidden
    std::vector<uint8_t> lens = shot("L", "lens.png");       // the next lens of lenses/
    auto differing = [](const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
        size_t n = 0;
        for (size_t i = 0; i < a.size() && i < b.size(); ++i)
            n += a[i] != b[i];
        return n;
    };
    EXPECT_GT(differing(plain, view), 1000u);
    EXPECT_GT(differing(plain, ghost), 1000u);
    EXPECT_GT(differing(plain, bare), 100u);
    EXPECT_GT(differing(plain, lens), 1000u);
}

// Changing the exposure (+, -), the tone mapper (T), the view of the traced flare (V: the flare alone, then
// the relative-distance view) or the overlay (O) re-traces nothing: the renderer's counters, printed by
// --flare-stats when the viewer quits, show one trace for the first frame and the other frames drawn from
// what it kept. A turned sun (Right) is traced again, by the chosen quality once the sun is still (Wait).
TEST(WindowXvfb, ExposureToneMapViewAndOverlayRetraceNothing) {
    auto run = [&](const std::string& keys) {
        CliResult r = runProcess({"xvfb-run", "-a", "-s", "-screen 0 640x480x24", FLARELAB_EXE, "view",
                                  repoPath("scenes/outdoor.gltf"), "--lens", repoPath("lenses/dgauss-50mm.lens"),
                                  "--sun-deg", "4,3", "--frames", "8", "--width", "160", "--height", "90", "--no-vsync",
                                  "--flare-stats", "--keys", keys},
                                 {"FLARELAB_VALIDATE=1"});
        EXPECT_EQ(r.exitCode, 0) << r.output;
        return r.output;
    };
    auto counter = [](const std::string& out, const std::string& what) {
        const std::string line = "flare: reuse: ";
        const size_t at = out.find(line);
        if (at == std::string::npos) return -1L;
        const size_t end = out.find('\n', at);
        const std::string text = out.substr(at, end - at);
        const size_t w = text.find(" " + what);
        if (w == std::string::npos) return -1L;
        size_t start = text.rfind(' ', w - 1);
        return std::stol(text.substr(start + 1, w - start - 1));
    };
    const std::string still = run("Plus,T,O,V,V,Minus");
    EXPECT_EQ(counter(still, "frames"), 8) << still;
    EXPECT_EQ(counter(still, "traces"), 1) << still;
    EXPECT_EQ(counter(still, "plans made"), 1) << still;
    EXPECT_GE(counter(still, "frames re-traced nothing"), 4) << still; // the relative-distance frames redraw, untraced
    const std::string turned = run("Right");
    EXPECT_GE(counter(turned, "traces") + (turned.find("reuse (draft") != std::string::npos ? 1 : 0), 2) << turned;
    // Wait (no key, the frame half a second later): the sun has been still past kStillSeconds, so the chosen
    // quality traces the turned sun whatever the frame rate (the draft drew the frames while it moved).
    const std::string rested = run("Right,Wait");
    EXPECT_EQ(counter(rested, "traces"), 2) << rested;
}

// The cross-section panel (C) is drawn in the bottom-right corner and nowhere else; the ghost browser steps
// to the next ghost by energy (N twice shows another ghost than N once); f-number (F) and fly (W) keys
// change the frame. The overlay's text is off (its GPU times change from run to run).
TEST(WindowXvfb, CrossSectionGhostBrowserAndControls) {
    const int w = 320, h = 180;
    std::string out = makeTempDir("window-panel");
    auto shot = [&](const std::string& keys, const std::string& name) {
        std::vector<std::string> args = {"xvfb-run", "-a", "-s", "-screen 0 640x480x24", FLARELAB_EXE, "view",
                                         repoPath("scenes/outdoor.gltf"), "--lens", repoPath("lenses/dgauss-50mm.lens"),
                                         "--frames", "6", "--width", std::to_string(w), "--height", std::to_string(h),
                                         "--no-vsync", "--no-overlay", "--screenshot", out + "/" + name};
        if (!keys.empty()) {
            args.push_back("--keys");
            args.push_back(keys);
        }
        CliResult r = runProcess(args, {"FLARELAB_VALIDATE=1"});
        EXPECT_EQ(r.exitCode, 0) << r.output;
        return readPng(out + "/" + name).rgba8;
    };
    // The panel: 0.4 x 0.34 of the frame (at least 160 x 90), 8 pixels from the bottom-right corner.
    const int pw = std::max(160, int(0.4f * w)), ph = std::max(90, int(0.34f * h));
    const int px0 = w - pw - 8, py0 = h - ph - 8;
    auto inPanel = [&](size_t i) {
        const int x = int((i / 4) % size_t(w)), y = int((i / 4) / size_t(w));
        return x >= px0 - 2 && x <= px0 + pw + 2 && y >= py0 - 2 && y <= py0 + ph + 2;
    };
    std::vector<uint8_t> plain = shot("", "plain.png");
    std::vector<uint8_t> panel = shot("C", "panel.png");
    size_t insideChanged = 0, outsideChanged = 0;
    for (size_t i = 0; i < plain.size() && i < panel.size(); ++i)
        (inPanel(i) ? insideChanged : outsideChanged) += plain[i] != panel[i];
    EXPECT_GT(insideChanged, size_t(pw * ph / 2));
    EXPECT_EQ(outsideChanged, 0u);

    auto differing = [](const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
        size_t n = 0;
        for (size_t i = 0; i < a.size() && i < b.size(); ++i)
            n += a[i] != b[i];
        return n;
    };
    std::vector<uint8_t> first = shot("N", "ghost1.png");
    std::vector<uint8_t> second = shot("N,N", "ghost2.png");
    std::vector<uint8_t> back = shot("N,N,Shift+N", "ghost1again.png");
    EXPECT_GT(differing(plain, first), 1000u);
    EXPECT_GT(differing(first, second), 100u);
    EXPECT_EQ(differing(first, back), 0u); // Shift+N steps back to the brightest ghost
    EXPECT_GT(differing(plain, shot("F", "fnumber.png")), 1000u);
    EXPECT_GT(differing(plain, shot("W", "fly.png")), 1000u);
}

// `view --script` previews a capture script: its scene, lens and frame size.
TEST(WindowXvfb, ViewPreviewsACaptureScript) {
    std::string dir = makeTempDir("window-script");
    std::ofstream(dir + "/s.json") << "{\"scene\": \"" << repoPath("scenes/outdoor.gltf") << "\", \"lens\": \""
                                   << repoPath("lenses/dgauss-50mm.lens")
                                   << "\", \"width\": 200, \"height\": 100, \"frames\": 3,"
                                      " \"sun\": {\"keys\": [{\"time\": 0, \"azimuth_deg\": 3, \"elevation_deg\": 4}]}}";
    CliResult r = runProcess({"xvfb-run", "-a", "-s", "-screen 0 640x480x24", FLARELAB_EXE, "view", "--script",
                              dir + "/s.json", "--frames", "3", "--no-vsync", "--screenshot", dir + "/shot.png"},
                             {"FLARELAB_VALIDATE=1"});
    ASSERT_EQ(r.exitCode, 0) << r.output;
    PngImage shot = readPng(dir + "/shot.png");
    EXPECT_EQ(shot.width, 200);
    EXPECT_EQ(shot.height, 100);
}

} // namespace
} // namespace fl::test

namespace fl::test {
namespace {

// A shader or pipeline the flare cannot build (here: a compiled flare shader missing from the shader
// folder) threw std::runtime_error out of the viewer, which caught only UserError: the viewer ended with
// "failure" (exit 4) and the user's session was lost. Now the error is shown and the viewer runs on
// without the flare.
TEST(WindowXvfb, FlareThatCannotBuildItsPipelinesLeavesTheViewerRunning) {
    const std::string shaders = makeTempDir("window-shaders");
    for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(FLARELAB_EXE).parent_path().parent_path() / "shaders"))
        if (e.path().filename() != "flare_trace.comp.spv") std::filesystem::copy(e.path(), shaders + "/" + e.path().filename().string());
    const std::string shot = makeTempDir("window-shader-error") + "/after.png";
    // No lens at the start (the scene draws); L then sets up the flare of the first lens of lenses/.
    CliResult r = runProcess({"xvfb-run", "-a", "-s", "-screen 0 640x480x24", FLARELAB_EXE, "view",
                              repoPath("scenes/outdoor.gltf"), "--frames", "4", "--width", "160", "--height", "90",
                              "--no-vsync", "--keys", "L", "--screenshot", shot},
                             {"FLARELAB_VALIDATE=1", "FLARELAB_SHADER_DIR=" + shaders});
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("flare_trace.comp.spv: cannot open compiled shader"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("failure"), std::string::npos) << r.output;
    EXPECT_EQ(readPng(shot).width, 160);
}

} // namespace
} // namespace fl::test
