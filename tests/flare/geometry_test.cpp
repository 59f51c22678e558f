// Known geometry: with the sun on the axis every ghost is rotationally symmetric about the image centre;
// as the sun moves off axis, ghost centres stay on the line through the centre and the sun's image.
#include "flare_test_util.h"
#include "support/gpu_test.h"

#include <cmath>

namespace fl::test {
namespace {

class FlareGeometry : public GpuTest {};

TEST_F(FlareGeometry, OnAxisGhostsAreRotationallySymmetric) {
    optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    lens.sensorWidthMm = lens.sensorHeightMm = 24.0; // a square sensor: a quarter turn maps it onto itself
    const std::vector<optics::Ghost> ghosts = {ghost(lens, "6,5"), ghost(lens, "3,1"), ghost(lens, "19,14")};
    flare::FlareRenderer renderer;
    renderer.init(ctx, lens, sensorConfig(64, 1, ghosts));
    for (size_t i = 0; i < ghosts.size(); ++i) {
        const flare::SensorImage im = flare::renderSensorImage(ctx, renderer, {0.0, 0.0, 1.0}, 64, 64, int(i));
        std::vector<float> turned(im.rgba.size()), mirrored(im.rgba.size());
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x)
                for (int c = 0; c < 4; ++c) {
                    const size_t at = (size_t(y) * 64 + size_t(x)) * 4 + size_t(c);
                    turned[at] = im.rgba[(size_t(x) * 64 + size_t(63 - y)) * 4 + size_t(c)];
                    mirrored[at] = im.rgba[(size_t(y) * 64 + size_t(63 - x)) * 4 + size_t(c)];
                }
        double total = 0.0;
        const glm::dvec2 c = centroidMm(im, total);
        ASSERT_GT(total, 0.0) << optics::ghostLabel(ghosts[i]);
        EXPECT_LT(glm::length(c), 0.02) << optics::ghostLabel(ghosts[i]);
        EXPECT_LT(flare::relativeL1(turned, im.rgba), 0.03) << optics::ghostLabel(ghosts[i]);
        EXPECT_LT(flare::relativeL1(mirrored, im.rgba), 0.03) << optics::ghostLabel(ghosts[i]);
    }
    renderer.destroy();
}

TEST_F(FlareGeometry, GhostCentresMoveOnTheSunLine) {
    // Suns along the x axis and along the y axis: every ghost centre stays on that axis and moves outward
    // with the sun; a sun mirrored across the x axis mirrors the centres.
    const optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    const std::vector<optics::Ghost> ghosts = {ghost(lens, "6,5"), ghost(lens, "3,1"), ghost(lens, "14,9")};
    flare::FlareRenderer renderer;
    renderer.init(ctx, lens, sensorConfig(48, 1, ghosts));
    for (size_t i = 0; i < ghosts.size(); ++i) {
        const std::string label = optics::ghostLabel(ghosts[i]);
        double previous = 0.0;
        for (double t : {1.0, 2.0, 3.0}) {
            double tx = 0.0, ty = 0.0;
            const glm::dvec2 cx = centroidMm(flare::renderSensorImage(ctx, renderer, flare::lightFromSunAngles(t, 0.0), 96, 0, int(i)), tx);
            const glm::dvec2 cy = centroidMm(flare::renderSensorImage(ctx, renderer, flare::lightFromSunAngles(0.0, t), 96, 0, int(i)), ty);
            ASSERT_GT(tx, 0.0) << label;
            EXPECT_LT(std::abs(cx.y), 0.02 + 0.02 * std::abs(cx.x)) << label << " at " << t;
            EXPECT_LT(std::abs(cy.x), 0.02 + 0.02 * std::abs(cy.y)) << label << " at " << t;
            EXPECT_GT(std::abs(cx.x), previous) << label << ": the centre moves out with the sun";
            previous = std::abs(cx.x);
        }
        double ta = 0.0, tb = 0.0;
        const glm::dvec2 a = centroidMm(flare::renderSensorImage(ctx, renderer, flare::lightFromSunAngles(2.0, 1.2), 96, 0, int(i)), ta);
        const glm::dvec2 b = centroidMm(flare::renderSensorImage(ctx, renderer, flare::lightFromSunAngles(2.0, -1.2), 96, 0, int(i)), tb);
        // The triangulation's diagonal is not mirror symmetric: a few per cent on strongly bent bundles.
        EXPECT_NEAR(a.x, b.x, 0.03 + 0.1 * std::abs(a.x)) << label;
        EXPECT_NEAR(a.y, -b.y, 0.03 + 0.1 * std::abs(a.y)) << label;
    }
    renderer.destroy();
}

} // namespace
} // namespace fl::test
