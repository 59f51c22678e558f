// Frames whose flare buffers would not fit the device's largest storage buffer (lavapipe's
// maxStorageBufferRange: 128 MiB). Bound anyway, it was undefined behaviour (14 validation errors,
// VUID-VkWriteDescriptorSet-descriptorType-00333, for the Nikon's 351 ghosts x 16 wavelengths on the 32 x 32
// coarse grid: 263 MiB). The coarse grids are refused before anything is allocated, naming the wavelength
// count that fits. Splat sums too large (the double Gauss at 1280 x 720 and 16 wavelengths: 149 MiB) give
// way to the triangle raster, with a warning, and the image is that method's: its flare carries the energy
// of the same frame at half the size drawn by the triangle raster (asked for); the irradiance ratio of a
// pixel does not depend on the pixel's size, so the two means agree up to the ghosts' edges. (The triangle
// raster itself gives 9% less ghost light than the splat here, 2% at 3 wavelengths: docs/HARDENING.md.)
#include "capture/image_io.h"
#include "support/run_cli.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <glm/glm.hpp>

namespace fl::test {
namespace {

std::vector<std::string> flareFrame(const std::string& out, int width, int height, const std::string& raster) {
    return {"render", "--validate", "--lens", repoPath("lenses/dgauss-50mm.lens"), "--sun-deg", "5,0",
            "--width", std::to_string(width), "--height", std::to_string(height), "--wavelengths", "16",
            "--flare-resolution", "1", "--grid", "8", "--view", "flare", "--flare", "ghosts", "--ghost-raster", raster,
            "--cull-threshold", "0", "--out", out};
}

glm::dvec3 meanRgb(const ExrImage& image) {
    glm::dvec3 sum(0.0);
    const std::vector<float>& rgba = image.rgba.at("");
    for (size_t i = 0; i < rgba.size(); i += 4) sum += glm::dvec3(rgba[i], rgba[i + 1], rgba[i + 2]);
    return sum / double(rgba.size() / 4);
}

TEST(DeviceLimitsCli, CoarseGridsPastTheStorageRangeAreRefusedBeforeAnyFrame) {
    const std::string dir = makeTempDir("coarse-limit");
    // The command as a user typed it.
    CliResult r = runFlarelab({"render", "--validate", "--lens", repoPath("lenses/nikon-28-75mm.lens"), "--sun-deg",
                               "5,0", "--width", "1920", "--height", "1080", "--wavelengths", "16",
                               "--flare-resolution", "1", "--grid", "8", "--out", dir + "/x.png"});
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_EQ(r.output.find("validation"), std::string::npos) << r.output;
    // 351 x 32 x 32 vertices of 48 bytes, 16.5 MiB, for each of 16 wavelengths, and 351 x 16 x 16 for the sun
    // disc's turned light.
    EXPECT_NE(r.output.find("the flare's coarse pass needs 267 MiB for 351 ghosts x 16 wavelengths on a 32 x 32 "
                            "grid"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("maxStorageBufferRange) (128 MiB): at most 7 wavelengths here"), std::string::npos)
        << r.output;
    EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(DeviceLimitsCli, SplatSumsPastTheStorageRangeAreDrawnByTheRasterWithAWarning) {
    const std::string dir = makeTempDir("splat-limit");
    CliResult large = runFlarelab(flareFrame(dir + "/large.exr", 1280, 720, "splat"));
    ASSERT_EQ(large.exitCode, 0) << large.output;
    EXPECT_EQ(large.output.find("validation"), std::string::npos) << large.output;
    EXPECT_NE(large.output.find("splat sums for 1280 x 720 pixels and 16 wavelengths need 149 MiB, more than this "
                                "device binds in one storage buffer (maxStorageBufferRange) (128 MiB): the ghosts "
                                "are drawn by the triangle raster instead"),
              std::string::npos) << large.output;
    CliResult half = runFlarelab(flareFrame(dir + "/half.exr", 640, 360, "triangles"));
    ASSERT_EQ(half.exitCode, 0) << half.output;
    const ExrImage a = readExr(dir + "/large.exr"), b = readExr(dir + "/half.exr");
    ASSERT_EQ(a.width, 1280);
    const glm::dvec3 ma = meanRgb(a), mb = meanRgb(b);
    for (int c = 0; c < 3; ++c) {
        ASSERT_TRUE(std::isfinite(ma[c]));
        EXPECT_GT(mb[c], 0.0) << "no flare in channel " << c;
        EXPECT_NEAR(ma[c] / mb[c], 1.0, 0.01) << "channel " << c << ": " << ma[c] << " against " << mb[c];
    }
}

} // namespace
} // namespace fl::test
