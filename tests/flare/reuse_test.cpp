// What a frame keeps from the frames before it (FlareConfig::replanDeg, reuseImage), checked on the
// renderer's counters and on the images against a renderer that keeps nothing: a frame with the same sun
// re-traces nothing and shows the kept sums under its own sun scale (an exposure change), and a sun much
// brighter than the traced one is traced again (culling is in display units); a sun turned within the
// re-plan angle keeps the plan (boxes, grids, culling) and traces again, within the error budget of a fresh
// plan; past the angle a new plan is made.
#include "flare_test_util.h"
#include "support/gpu_test.h"

#include "flare/flare_camera.h"
#include "flare/flare_quality.h"

#include <cmath>
#include <numbers>

namespace fl::test {
namespace {

class FlareReuse : public GpuTest {};

double channelSum(const flare::SensorImage& im) {
    double s = 0.0;
    for (size_t i = 0; i < im.rgba.size(); ++i)
        if (i % 4 != 3) s += im.rgba[i];
    return s;
}

double relativeL1(const flare::SensorImage& a, const flare::SensorImage& b) {
    double d = 0.0, n = 0.0;
    for (size_t i = 0; i < a.rgba.size(); ++i)
        if (i % 4 != 3) d += std::abs(a.rgba[i] - b.rgba[i]), n += std::abs(b.rgba[i]);
    return n > 0.0 ? d / n : 0.0;
}

TEST_F(FlareReuse, SameSunRetracesNothing) {
    const optics::Lens lens = repoLens("lenses/dgauss-50mm.lens");
    flare::FlareConfig config = sensorConfig(16, 3);
    config.cullThreshold = 1e-3;
    flare::FlareRenderer r;
    r.init(ctx, lens, config);
    const glm::dvec3 light = flare::lightFromSunAngles(8.0, 2.0);
    const flare::SensorImage a = flare::renderSensorImage(ctx, r, light, 64, 0, -1, glm::dvec3(20.0));
    const flare::FlareStats s0 = r.reuseStats();
    EXPECT_EQ(s0.traces, 1u);
    EXPECT_EQ(s0.plansMade, 1u);
    ASSERT_GT(channelSum(a), 0.0);
    // Half the exposure: nothing traced, the same sums at half the scale.
    const flare::SensorImage b = flare::renderSensorImage(ctx, r, light, 64, 0, -1, glm::dvec3(10.0));
    const flare::FlareStats s1 = r.reuseStats();
    EXPECT_EQ(s1.traces, 1u);
    EXPECT_EQ(s1.plansMade, 1u);
    EXPECT_EQ(s1.resolvesOnly, 1u);
    double worst = 0.0;
    for (size_t i = 0; i < a.rgba.size(); ++i)
        if (i % 4 != 3) worst = std::max(worst, std::abs(double(b.rgba[i]) - 0.5 * double(a.rgba[i])));
    EXPECT_LE(worst, 1e-6 * 20.0) << "the kept sums resolved at half the scale";
    // Three times the traced scale: ghosts culled for the dimmer sun could show: traced and planned again.
    flare::renderSensorImage(ctx, r, light, 64, 0, -1, glm::dvec3(60.0));
    const flare::FlareStats s2 = r.reuseStats();
    EXPECT_EQ(s2.traces, 2u);
    EXPECT_EQ(s2.plansMade, 2u);
    // Another size: traced again.
    flare::renderSensorImage(ctx, r, light, 48, 0, -1, glm::dvec3(60.0));
    EXPECT_EQ(r.reuseStats().traces, 3u);
    r.destroy();
}

TEST_F(FlareReuse, PlanKeptWithinTheAngle) {
    const optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    flare::FlareConfig config = flare::withFlareQuality(sensorConfig(0, 3), flare::FlareQuality::Default);
    ASSERT_GT(config.replanDeg, 0.0);
    flare::FlareConfig fresh = config;
    fresh.replanDeg = fresh.pilotReuseDeg = 0.0;
    flare::FlareRenderer kept, every;
    kept.init(ctx, lens, config);
    every.init(ctx, lens, fresh);
    const glm::dvec3 light = flare::lightFromSunAngles(10.0, 0.0);
    const glm::dvec3 scale(40.0);
    // Two plans, as a moving sun makes them (the second measures how the boxes move with the sun).
    flare::renderSensorImage(ctx, kept, flare::tiltLightDirection(light, -1.2 * config.replanDeg), 96, 0, -1, scale);
    flare::renderSensorImage(ctx, kept, light, 96, 0, -1, scale);
    EXPECT_EQ(kept.reuseStats().plansMade, 2u);
    // The sun turned by just under the re-plan angle: the plan kept, the rays traced again.
    const glm::dvec3 turned = flare::tiltLightDirection(light, 0.99 * config.replanDeg);
    const flare::SensorImage reused = flare::renderSensorImage(ctx, kept, turned, 96, 0, -1, scale);
    EXPECT_EQ(kept.reuseStats().plansMade, 2u);
    EXPECT_EQ(kept.reuseStats().traces, 3u);
    const flare::SensorImage planned = flare::renderSensorImage(ctx, every, turned, 96, 0, -1, scale);
    const double l1 = relativeL1(reused, planned), energy = channelSum(reused) / channelSum(planned) - 1.0;
    std::printf("plan kept over %.2f deg: L1 %.3f%%, energy %+.3f%% against a fresh plan\n", 0.99 * config.replanDeg,
                100.0 * l1, 100.0 * energy);
    EXPECT_LT(l1, 0.02);
    EXPECT_LT(std::abs(energy), 0.01);
    // Past the angle (from where the plan was made): a new plan.
    flare::renderSensorImage(ctx, kept, flare::tiltLightDirection(light, 1.5 * config.replanDeg), 96, 0, -1, scale);
    EXPECT_EQ(kept.reuseStats().plansMade, 3u);
    kept.destroy();
    every.destroy();
}

// A kept plan's boxes follow the sun (FlareConfig::shiftPlanBoxes): a degree away from the axis, and turned
// about the axis by 6 degrees of azimuth (a degree of arc at 10 degrees off the axis), the kept plan's image
// against a fresh plan's is within a third of the error of the same plan with its boxes where they were, and
// within 2% L1.
TEST_F(FlareReuse, KeptBoxesFollowTheSun) {
    const optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    flare::FlareConfig config = flare::withFlareQuality(sensorConfig(0, 3), flare::FlareQuality::Default);
    config.replanDeg = 1.2;
    flare::FlareConfig still = config, fresh = config;
    still.shiftPlanBoxes = false;
    fresh.replanDeg = fresh.pilotReuseDeg = 0.0;
    const glm::dvec3 light = flare::lightFromSunAngles(10.0, 0.0);
    const glm::dvec3 scale(40.0);
    const double azimuth = 6.0 * std::numbers::pi / 180.0;
    const glm::dvec3 away = flare::tiltLightDirection(light, 1.0);
    const glm::dvec3 around(light.x * std::cos(azimuth) - light.y * std::sin(azimuth),
                            light.x * std::sin(azimuth) + light.y * std::cos(azimuth), light.z);
    for (int which = 0; which < 2; ++which) {
        const glm::dvec3 turned = which == 0 ? away : around;
        double l1[2] = {0.0, 0.0};
        flare::FlareRenderer every;
        every.init(ctx, lens, fresh);
        const flare::SensorImage planned = flare::renderSensorImage(ctx, every, turned, 96, 0, -1, scale);
        every.destroy();
        for (int shifted = 0; shifted < 2; ++shifted) {
            flare::FlareRenderer kept;
            kept.init(ctx, lens, shifted ? config : still);
            flare::renderSensorImage(ctx, kept, flare::tiltLightDirection(light, -1.5), 96, 0, -1, scale);
            flare::renderSensorImage(ctx, kept, light, 96, 0, -1, scale);
            const flare::SensorImage reused = flare::renderSensorImage(ctx, kept, turned, 96, 0, -1, scale);
            EXPECT_EQ(kept.reuseStats().plansMade, 2u);
            kept.destroy();
            l1[shifted] = relativeL1(reused, planned);
        }
        std::printf("%s: the kept plan's L1 against a fresh plan %.3f%% with its boxes where they were, %.3f%% moved\n",
                    which == 0 ? "a degree away from the axis" : "6 degrees about the axis", 100.0 * l1[0],
                    100.0 * l1[1]);
        EXPECT_LT(l1[1], l1[0] / 3.0);
        EXPECT_LT(l1[1], 0.02);
    }
}

// The coarse splat levels' colour images are made for the largest target yet: a smaller target after a larger
// one draws the same image as a renderer that only ever drew the smaller one, and ghosts do land on the coarse
// levels at these sizes.
TEST_F(FlareReuse, ASmallerTargetAfterALargerOneDrawsTheSameImage) {
    const optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    const flare::FlareConfig config = flare::withFlareQuality(sensorConfig(0, 3), flare::FlareQuality::Default);
    flare::FlareRenderer grown, small;
    grown.init(ctx, lens, config);
    small.init(ctx, lens, config);
    const glm::dvec3 light = flare::lightFromSunAngles(10.0, 0.0), scale(40.0);
    flare::renderSensorImage(ctx, grown, light, 320, 0, -1, scale);
    const flare::SensorImage after = flare::renderSensorImage(ctx, grown, light, 200, 0, -1, scale);
    const flare::SensorImage alone = flare::renderSensorImage(ctx, small, light, 200, 0, -1, scale);
    uint32_t coarse = 0;
    for (const flare::GhostPlanInfo& g : small.readStats().ghosts) coarse += g.drawn && g.splatLevel > 0 ? 1u : 0u;
    EXPECT_GT(coarse, 0u) << "no ghost on a coarse splat level: the case is not exercised";
    ASSERT_EQ(after.rgba.size(), alone.rgba.size());
    ASSERT_GT(channelSum(alone), 0.0);
    size_t differ = 0;
    for (size_t i = 0; i < alone.rgba.size(); ++i) differ += after.rgba[i] != alone.rgba[i] ? 1 : 0;
    EXPECT_EQ(differ, 0u);
    grown.destroy();
    small.destroy();
}

// A new plan within pilotReuseDeg of the last pilot round starts from that round's boxes (no pilot traced),
// within the error budget of a plan with its own pilot; past that angle the pilot is traced again.
TEST_F(FlareReuse, PilotBoxesReusedWithinTheirAngle) {
    const optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    flare::FlareConfig config = flare::withFlareQuality(sensorConfig(0, 3), flare::FlareQuality::Default);
    ASSERT_GT(config.pilotReuseDeg, config.replanDeg);
    flare::FlareConfig fresh = config;
    fresh.replanDeg = fresh.pilotReuseDeg = 0.0;
    flare::FlareRenderer reusing, every;
    reusing.init(ctx, lens, config);
    every.init(ctx, lens, fresh);
    const glm::dvec3 scale(40.0);
    for (double fromDeg : {10.0, 25.0}) {
        const glm::dvec3 light = flare::lightFromSunAngles(fromDeg, 0.0);
        const uint64_t pilots = reusing.reuseStats().pilots, plans = reusing.reuseStats().plansMade;
        flare::renderSensorImage(ctx, reusing, light, 96, 0, -1, scale);
        // Turned by just under the pilot's angle: past the re-plan angle, so a new plan, from the old pilot boxes.
        const glm::dvec3 turned = flare::tiltLightDirection(light, 0.99 * config.pilotReuseDeg);
        const flare::SensorImage reused = flare::renderSensorImage(ctx, reusing, turned, 96, 0, -1, scale);
        EXPECT_EQ(reusing.reuseStats().plansMade, plans + 2);
        EXPECT_EQ(reusing.reuseStats().pilots, pilots + 1);
        const flare::SensorImage planned = flare::renderSensorImage(ctx, every, turned, 96, 0, -1, scale);
        const double l1 = relativeL1(reused, planned), energy = channelSum(reused) / channelSum(planned) - 1.0;
        std::printf("sun %.0f deg, pilot boxes %.2f deg old: L1 %.3f%%, energy %+.3f%% against a fresh pilot\n",
                    fromDeg, 0.99 * config.pilotReuseDeg, 100.0 * l1, 100.0 * energy);
        EXPECT_LT(l1, 0.02);
        EXPECT_LT(std::abs(energy), 0.01);
    }
    // Past the angle from the last pilot (and past the re-plan angle from the last plan): the pilot traced again.
    const uint64_t pilots = reusing.reuseStats().pilots;
    flare::renderSensorImage(ctx, reusing, flare::lightFromSunAngles(25.0 + 2.0 * config.pilotReuseDeg, 0.0), 96, 0,
                             -1, scale);
    EXPECT_EQ(reusing.reuseStats().pilots, pilots + 1);
    reusing.destroy();
    every.destroy();
}

// The fold counts are each trace's own: over a kept plan the second trace's count is that of its own sun, not the
// sum with the first's (the splat samples pixel centres only for ghosts whose bundle does not fold, so a count
// that added up would make a frame's image depend on the frames before it within the plan).
TEST_F(FlareReuse, FoldCountsAreEachTracesOwn) {
    const optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    flare::FlareConfig config = flare::withFlareQuality(sensorConfig(0, 3), flare::FlareQuality::Default);
    ASSERT_GT(config.replanDeg, 0.1);
    flare::FlareRenderer kept;
    kept.init(ctx, lens, config);
    flare::renderSensorImage(ctx, kept, flare::lightFromSunAngles(10.0, 0.0), 128, 0);
    const uint32_t first = kept.readStats().folds;
    flare::renderSensorImage(ctx, kept, flare::lightFromSunAngles(10.05, 0.0), 128, 0);
    const flare::FlareStats second = kept.readStats();
    EXPECT_EQ(second.plansMade, 1u) << "the plan was kept";
    EXPECT_EQ(second.traces, 2u);
    ASSERT_GT(first, 0u) << "no fold to count";
    EXPECT_LT(double(second.folds), 1.5 * double(first)) << "the second trace's folds added to the first's";
    kept.destroy();
}

} // namespace
} // namespace fl::test
