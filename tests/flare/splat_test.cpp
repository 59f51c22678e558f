// The splat pass (the default beauty path, flare_splat.comp) against the triangle raster
// (flare_ghost.vert/.frag), two independent ways of landing the same triangles in pixels: the same image
// within float rounding; and the splat's fixed-point sums make it the same bit for bit from run to run.
// Its agreement with the brute-force reference is FlareReference's (it is what renderSensorImage draws).
#include "flare/sensor_image.h"
#include "flare_test_util.h"
#include "support/gpu_test.h"

#include <cmath>

namespace fl::test {
namespace {

class FlareSplat : public GpuTest {};

flare::SensorImage render(const gpu::Context& ctx, const optics::Lens& lens, flare::FlareConfig config, bool splat,
                          const glm::dvec3& light, int widthPx = 96) {
    config.splat = splat;
    flare::FlareRenderer renderer;
    renderer.init(ctx, lens, config);
    flare::SensorImage image = flare::renderSensorImage(ctx, renderer, light, widthPx, 0);
    renderer.destroy();
    return image;
}

TEST_F(FlareSplat, MatchesTheTriangleRasterAndRepeatsExactly) {
    const optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    // A bright ghost, one crossing the stop three times, and a wide faint one; the sun off axis so that the
    // bundles are clipped by the clear apertures and the stop (both cuts exercised).
    const std::vector<optics::Ghost> ghosts = {ghost(lens, "6,5"), ghost(lens, "19,14"), ghost(lens, "3,1"),
                                               ghost(lens, "28,26")};
    const glm::dvec3 light = flare::lightFromSunAngles(12.0, 4.0);
    flare::FlareConfig config = sensorConfig(48, 3, ghosts);
    config.aperture.blades = 6; // a polygonal stop: its edges cross triangles
    const flare::SensorImage triangles = render(ctx, lens, config, false, light);
    const flare::SensorImage splat = render(ctx, lens, config, true, light);
    const flare::SensorImage again = render(ctx, lens, config, true, light);
    ASSERT_EQ(splat.rgba.size(), triangles.rgba.size());
    ASSERT_TRUE(allFinite(splat.rgba));
    const double pixelArea = splat.pixelWidthMm * splat.pixelHeightMm;
    const double powerSplat = flare::imagePowerMm2(splat.rgba, pixelArea);
    const double powerTriangles = flare::imagePowerMm2(triangles.rgba, pixelArea);
    ASSERT_GT(powerTriangles, 0.0);
    const double l1 = flare::relativeL1(splat.rgba, triangles.rgba);
    std::printf("splat vs triangles: power %.6g vs %.6g mm^2, relative L1 %.3g\n", powerSplat, powerTriangles, l1);
    EXPECT_NEAR(powerSplat / powerTriangles, 1.0, 1e-4);
    EXPECT_LT(l1, 1e-3);
    EXPECT_EQ(splat.rgba, again.rgba) << "the fixed-point sums must not depend on the order of the invocations";
}

// Centre sampling (what the splat does for a ghost whose grid cells span a pixel or more and whose bundle does not
// fold) against the exact clip of every triangle (centreSampling off, what the triangle raster integrates): the
// same power within 0.3% and the same image within 2% L1, and not the same image, so the centre path ran.
TEST_F(FlareSplat, CentreSamplingMatchesTheExactClipWhereCellsSpanPixels) {
    const optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    const std::vector<optics::Ghost> ghosts = {ghost(lens, "6,5"), ghost(lens, "19,14"), ghost(lens, "3,1"),
                                               ghost(lens, "28,26")};
    const glm::dvec3 light = flare::lightFromSunAngles(12.0, 4.0);
    flare::FlareConfig config = sensorConfig(16, 3, ghosts);
    config.aperture.blades = 6;
    const flare::SensorImage centre = render(ctx, lens, config, true, light, 384);
    config.centreSampling = false;
    const flare::SensorImage exact = render(ctx, lens, config, true, light, 384);
    ASSERT_EQ(centre.rgba.size(), exact.rgba.size());
    ASSERT_TRUE(allFinite(centre.rgba));
    const double pixelArea = exact.pixelWidthMm * exact.pixelHeightMm;
    const double powerCentre = flare::imagePowerMm2(centre.rgba, pixelArea);
    const double powerExact = flare::imagePowerMm2(exact.rgba, pixelArea);
    ASSERT_GT(powerExact, 0.0);
    const double l1 = flare::relativeL1(centre.rgba, exact.rgba);
    std::printf("centre vs exact: power %.6g vs %.6g mm^2, relative L1 %.3g\n", powerCentre, powerExact, l1);
    EXPECT_NEAR(powerCentre / powerExact, 1.0, 3e-3);
    EXPECT_LT(l1, 0.02);
    EXPECT_GT(l1, 1e-5) << "no ghost took the centre path";
}

} // namespace
} // namespace fl::test
