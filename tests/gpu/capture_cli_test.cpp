// `flarelab capture` as a user runs it: exit code, files that standard readers open, metadata, no temp files.
#include "capture/image_io.h"
#include "support/run_cli.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace fl::test {
namespace {

TEST(CaptureCli, WritesReadableExrAndPng) {
    std::string out = makeTempDir("capture");
    CliResult r = runFlarelab({"capture", "--out", out, "--width", "200", "--height", "120"}, {"FLARELAB_VALIDATE=1"});
    ASSERT_EQ(r.exitCode, 0) << r.output;
    ExrImage exr = readExr(out + "/frame_0000.exr");
    EXPECT_EQ(exr.width, 200);
    EXPECT_EQ(exr.height, 120);
    EXPECT_EQ(exr.attributes["flarelab.version"], FLARELAB_VERSION);
    EXPECT_EQ(exr.attributes["flarelab.scene"], "demo");
    EXPECT_FALSE(exr.attributes["flarelab.camera"].empty());
    EXPECT_NEAR(std::stod(exr.attributes["flarelab.exposure"]), 1.0 / (1.2 * std::exp2(15.0)), 1e-12);
    for (float v : exr.rgba[""])
        ASSERT_TRUE(std::isfinite(v));
    PngImage png = readPng(out + "/frame_0000.png");
    EXPECT_EQ(png.width, 200);
    EXPECT_EQ(png.height, 120);
    for (const auto& entry : std::filesystem::directory_iterator(out))
        EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
    // exrheader (Debian package openexr) must open it too.
    CliResult header = runProcess({"exrheader", out + "/frame_0000.exr"});
    EXPECT_EQ(header.exitCode, 0) << header.output;
    EXPECT_NE(header.output.find("flarelab.scene"), std::string::npos) << header.output;
}

} // namespace
} // namespace fl::test

namespace fl::test {
namespace {

// The physical camera: f-number, shutter and ISO give EV100 = log2(N^2 / t * 100 / S) and the exposure
// 1 / (1.2 * 2^EV100), recorded with the frame.
TEST(CaptureCli, ShutterAndIsoGiveEv100) {
    std::string out = makeTempDir("ev") + "/f.exr";
    CliResult r = runFlarelab({"render", repoPath("scenes/validation.gltf"), "--out", out, "--width", "64", "--height",
                               "36", "--shutter-s", "0.0166666666667", "--iso", "400"},
                              {"FLARELAB_VALIDATE=1"});
    ASSERT_EQ(r.exitCode, 0) << r.output;
    ExrImage exr = readExr(out);
    const double ev = std::log2(16.0 * 16.0 / 0.0166666666667 * 100.0 / 400.0);
    EXPECT_NEAR(std::stod(exr.attributes["flarelab.ev100"]), ev, 1e-4);
    EXPECT_NEAR(std::stod(exr.attributes["flarelab.exposure"]), 1.0 / (1.2 * std::exp2(ev)), 1e-6 / std::exp2(ev));
}

} // namespace
} // namespace fl::test

namespace fl::test {
namespace {

// A sun behind the camera is an everyday scene: --sun-deg took only angles below 89 degrees. Past 90 the
// frame renders, the flare draws no ghosts and --flare-stats says why; angles that name no direction or
// lie beyond 180 degrees are still refused.
TEST(FrameCli, SunBehindTheCameraRendersWithoutGhosts) {
    const std::string out = makeTempDir("sun-behind");
    for (const char* sun : {"120,0", "-95,10", "0,180"}) {
        SCOPED_TRACE(sun);
        const std::string file = out + "/f.exr";
        const CliResult r = runFlarelab({"render", repoPath("scenes/outdoor.gltf"), "--lens",
                                         repoPath("lenses/dgauss-50mm.lens"), "--sun-deg", sun, "--flare-stats",
                                         "--width", "64", "--height", "36", "--out", file},
                                        {"FLARELAB_VALIDATE=1"});
        ASSERT_EQ(r.exitCode, 0) << r.output;
        EXPECT_NE(r.output.find("off the optical axis, behind the camera: no ghosts drawn"), std::string::npos)
            << r.output;
        EXPECT_NE(r.output.find(" 0 traced and drawn"), std::string::npos) << r.output;
        const ExrImage exr = readExr(file);
        for (float v : exr.rgba.at("")) ASSERT_TRUE(std::isfinite(v));
    }
    // In front of the camera the stats line is absent and ghosts are drawn.
    const CliResult front = runFlarelab({"render", repoPath("scenes/outdoor.gltf"), "--lens",
                                         repoPath("lenses/dgauss-50mm.lens"), "--sun-deg", "10,0", "--flare-stats",
                                         "--width", "64", "--height", "36", "--out", out + "/front.exr"},
                                        {"FLARELAB_VALIDATE=1"});
    ASSERT_EQ(front.exitCode, 0) << front.output;
    EXPECT_EQ(front.output.find("no ghosts drawn"), std::string::npos) << front.output;
    for (const char* bad : {"90,90", "181,0", "0,-200"}) {
        const CliResult r = runFlarelab({"render", repoPath("scenes/outdoor.gltf"), "--lens",
                                         repoPath("lenses/dgauss-50mm.lens"), "--sun-deg", bad, "--width", "64",
                                         "--height", "36", "--out", out + "/bad.exr"});
        EXPECT_EQ(r.exitCode, 1) << bad << ": " << r.output;
        EXPECT_NE(r.output.find("--sun-deg"), std::string::npos) << r.output;
        EXPECT_FALSE(std::filesystem::exists(out + "/bad.exr"));
    }
}

} // namespace
} // namespace fl::test
