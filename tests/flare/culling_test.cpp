// The coarse pass's culling keeps its promise: the ghosts it skips are the dimmest whose estimated peaks sum
// to at most the threshold, so the culled image differs from the full one by at most about the threshold
// in any pixel (display units), while skipping most ghosts. Also: the sun behind the camera draws nothing.
#include "flare_test_util.h"
#include "support/gpu_test.h"

#include <cmath>

namespace fl::test {
namespace {

class FlareCulling : public GpuTest {};

TEST_F(FlareCulling, CulledImageWithinThreshold) {
    const optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    const glm::dvec3 light = flare::lightFromSunAngles(6.0, 3.0);
    const glm::dvec3 sunScale(40.0); // a 100000 lx sun through f/4.4 at EV 15: about 40 display units per unit g
    const double threshold = 2e-3;
    flare::FlareConfig full = sensorConfig(16, 1);
    flare::FlareConfig culled = full;
    culled.cullThreshold = threshold;
    flare::FlareRenderer a, b;
    a.init(ctx, lens, full);
    b.init(ctx, lens, culled);
    const flare::SensorImage fullImage = flare::renderSensorImage(ctx, a, light, 96, 0, -1, sunScale);
    const flare::SensorImage culledImage = flare::renderSensorImage(ctx, b, light, 96, 0, -1, sunScale);
    const flare::FlareStats stats = b.readStats();
    EXPECT_GT(stats.culled, stats.ghosts.size() / 4) << "many ghosts of this lens are faint";
    EXPECT_GT(stats.drawn, 0u);
    EXPECT_LE(stats.culledPeakSum, 0.5 * threshold); // the estimate, with the renderer's safety factor
    double worst = 0.0;
    for (size_t i = 0; i < fullImage.rgba.size(); ++i)
        if (i % 4 != 3) worst = std::max(worst, double(std::abs(fullImage.rgba[i] - culledImage.rgba[i])));
    std::printf("culled %u of %zu ghosts, worst pixel difference %.3g (threshold %.3g)\n", stats.culled,
                stats.ghosts.size(), worst, threshold);
    EXPECT_LE(worst, threshold);
    a.destroy();
    b.destroy();
}

TEST_F(FlareCulling, SunBehindTheCameraDrawsNothing) {
    const optics::Lens lens = repoLens("lenses/dgauss-50mm.lens");
    flare::FlareRenderer r;
    r.init(ctx, lens, sensorConfig(16, 1));
    const flare::SensorImage im = flare::renderSensorImage(ctx, r, {0.1, 0.0, -1.0}, 32, 0);
    double sum = 0.0;
    for (size_t i = 0; i < im.rgba.size(); ++i)
        if (i % 4 != 3) sum += std::abs(im.rgba[i]);
    EXPECT_EQ(sum, 0.0);
    EXPECT_EQ(r.readStats().drawn, 0u);
    r.destroy();
}

} // namespace
} // namespace fl::test
