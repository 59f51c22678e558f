// The viewer in a real window under Xvfb: it opens, draws a few frames, reads one back. The window's frame
// must match the headless capture of the same size (same renderer, only the presenter differs).
#include "capture/image_io.h"
#include "support/run_cli.h"

#include <gtest/gtest.h>

#include <cstdlib>

namespace fl::test {
namespace {

TEST(WindowXvfb, ViewerDrawsFramesMatchingHeadless) {
    std::string out = makeTempDir("window");
    std::string shot = out + "/window.png";
    CliResult r = runProcess({"xvfb-run", "-a", "-s", "-screen 0 640x480x24", FLARELAB_EXE, "view", "--frames", "5",
                              "--width", "320", "--height", "180", "--no-vsync", "--screenshot", shot},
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

} // namespace
} // namespace fl::test
