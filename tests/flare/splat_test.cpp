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

// A bright ghost, one crossing the stop three times, and a wide faint one of the Nikon; the sun off axis so that
// the bundles are clipped by the clear apertures and the stop (both cuts exercised), and a polygonal stop whose
// edges cross triangles.
struct SplatScene {
    optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    glm::dvec3 light = flare::lightFromSunAngles(12.0, 4.0);
    flare::FlareConfig config(int grid) const {
        flare::FlareConfig c = sensorConfig(grid, 3, {ghost(lens, "6,5"), ghost(lens, "19,14"), ghost(lens, "3,1"),
                                                      ghost(lens, "28,26")});
        c.aperture.blades = 6;
        return c;
    }
};

// Power of `image` over that of `against`, and the relative L1 between them (printed as `what`).
struct Agreement {
    double powerRatio, l1;
};
Agreement compare(const flare::SensorImage& image, const flare::SensorImage& against, const char* what) {
    EXPECT_EQ(image.rgba.size(), against.rgba.size());
    EXPECT_TRUE(allFinite(image.rgba));
    const double pixelArea = against.pixelWidthMm * against.pixelHeightMm;
    const double power = flare::imagePowerMm2(image.rgba, pixelArea);
    const double powerAgainst = flare::imagePowerMm2(against.rgba, pixelArea);
    EXPECT_GT(powerAgainst, 0.0);
    const double l1 = flare::relativeL1(image.rgba, against.rgba);
    std::printf("%s: power %.6g vs %.6g mm^2, relative L1 %.3g\n", what, power, powerAgainst, l1);
    return {power / powerAgainst, l1};
}

TEST_F(FlareSplat, MatchesTheTriangleRasterAndRepeatsExactly) {
    const SplatScene scene;
    const flare::FlareConfig config = scene.config(48);
    const flare::SensorImage triangles = render(ctx, scene.lens, config, false, scene.light);
    const flare::SensorImage splat = render(ctx, scene.lens, config, true, scene.light);
    const flare::SensorImage again = render(ctx, scene.lens, config, true, scene.light);
    ASSERT_EQ(splat.rgba.size(), triangles.rgba.size());
    const Agreement a = compare(splat, triangles, "splat vs triangles");
    EXPECT_NEAR(a.powerRatio, 1.0, 1e-4);
    EXPECT_LT(a.l1, 1e-3);
    EXPECT_EQ(splat.rgba, again.rgba) << "the fixed-point sums must not depend on the order of the invocations";
}

// Centre sampling (what the splat does for a ghost whose grid cells span a pixel or more and whose bundle does not
// fold) against the exact clip of every triangle (centreSampling off, what the triangle raster integrates): the
// same power within 0.3% and the same image within 2% L1, and not the same image, so the centre path ran.
TEST_F(FlareSplat, CentreSamplingMatchesTheExactClipWhereCellsSpanPixels) {
    const SplatScene scene;
    flare::FlareConfig config = scene.config(16);
    const flare::SensorImage centre = render(ctx, scene.lens, config, true, scene.light, 384);
    config.centreSampling = false;
    const flare::SensorImage exact = render(ctx, scene.lens, config, true, scene.light, 384);
    ASSERT_EQ(centre.rgba.size(), exact.rgba.size());
    const Agreement a = compare(centre, exact, "centre vs exact");
    EXPECT_NEAR(a.powerRatio, 1.0, 3e-3);
    EXPECT_LT(a.l1, 0.02);
    EXPECT_GT(a.l1, 1e-5) << "no ghost took the centre path";
}

// One path for every wavelength (each ghost forced onto it): the splat's per-triangle colour (its corners'
// spectral throughputs over their middle-wavelength ones) against the raster's per-corner throughputs, the same
// image within 0.2% L1; and the one path ran for every ghost drawn.
TEST_F(FlareSplat, OnePathMatchesTheTriangleRaster) {
    const SplatScene scene;
    flare::FlareConfig config = scene.config(48);
    config.sharedPathPx = 64.0;
    config.sharedPathCells = 1e3;
    config.sharedPathFolds = true;
    flare::SensorImage images[2];
    for (int splat = 0; splat < 2; ++splat) {
        config.splat = splat == 1;
        flare::FlareRenderer renderer;
        renderer.init(ctx, scene.lens, config);
        images[splat] = flare::renderSensorImage(ctx, renderer, scene.light, 96, 0);
        const flare::FlareStats stats = renderer.readStats();
        EXPECT_GT(stats.drawn, 0u);
        EXPECT_GE(stats.sharedPaths + 1, stats.drawn); // a ghost with no quad whole at every wavelength stays off it
        renderer.destroy();
    }
    const Agreement a = compare(images[1], images[0], "one path: splat vs triangles");
    EXPECT_NEAR(a.powerRatio, 1.0, 1e-3);
    EXPECT_LT(a.l1, 2e-3);
}

} // namespace
} // namespace fl::test
