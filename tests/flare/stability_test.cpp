// Stability: suns on the axis, at the field edge, outside the frame, behind the camera; the stop wide open
// and nearly closed; a fisheye (wide angles, total internal reflection paths): every output buffer finite,
// no hang, no validation message (the fixture fails on any).
#include "flare_test_util.h"
#include "support/gpu_test.h"

#include <cmath>

namespace fl::test {
namespace {

class FlareStability : public GpuTest {
protected:
    void check(const optics::Lens& lens, flare::FlareConfig config, const glm::dvec3& light, const std::string& what) {
        flare::FlareRenderer renderer;
        renderer.init(ctx, lens, config);
        const flare::SensorImage im = flare::renderSensorImage(ctx, renderer, light, 48, 0);
        EXPECT_TRUE(allFinite(im.rgba)) << what << ": image";
        EXPECT_TRUE(allFinite(renderer.readOutputs())) << what << ": buffers";
        renderer.destroy();
    }
};

TEST_F(FlareStability, SunPositions) {
    const optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    flare::FlareConfig config = sensorConfig(0, 1); // adaptive grids, all ghosts
    config.maxAdaptiveGrid = 16;                     // lavapipe: keep it short
    check(lens, config, {0.0, 0.0, 1.0}, "exactly on axis");
    check(lens, config, flare::lightFromSunAngles(30.0, 20.0), "field edge");
    check(lens, config, flare::lightFromSunAngles(70.0, -50.0), "outside the frame");
    check(lens, config, glm::normalize(glm::dvec3(0.3, 0.1, -1.0)), "behind the camera");
    check(lens, config, glm::dvec3(1.0, 0.0, 0.0), "at 90 degrees");
}

TEST_F(FlareStability, ApertureOpenAndClosed) {
    const optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    flare::FlareConfig config = sensorConfig(16, 1);
    config.fNumber = 0.5; // far wider than the lens: the other clear apertures cut
    config.aperture.blades = 6;
    check(lens, config, flare::lightFromSunAngles(5.0, 2.0), "wide open");
    config.fNumber = 200.0;
    config.aperture.cornerRounding = 0.5;
    check(lens, config, flare::lightFromSunAngles(5.0, 2.0), "nearly closed");
}

TEST_F(FlareStability, FisheyeWithTotalInternalReflection) {
    const optics::Lens lens = repoLens("lenses/nikon-af-fisheye-10.5mm-f2.8g.lens");
    // Some ghost rays of this lens meet total internal reflection at wide angles (the CPU tracer says so).
    const optics::TraceContext tc = optics::makeTraceContext(lens, optics::kDLineNm);
    int tir = 0;
    for (const optics::Ghost& g : optics::enumerateGhosts(lens))
        for (double x = -10.0; x <= 10.0; x += 2.0) {
            optics::Ray ray{{x, 0.0, -1.0}, flare::lightFromSunAngles(60.0, 0.0)};
            ray.position -= ray.direction * 5.0;
            tir += optics::tracePath(tc, optics::ghostPath(lens, g), ray).status ==
                   optics::TraceStatus::TotalInternalReflection;
        }
    EXPECT_GT(tir, 0);
    const flare::FlareConfig config = sensorConfig(8, 2);
    check(lens, config, {0.0, 0.0, 1.0}, "fisheye on axis");
    check(lens, config, flare::lightFromSunAngles(60.0, 0.0), "fisheye at 60 degrees");
    check(lens, config, flare::lightFromSunAngles(85.0, 10.0), "fisheye at 85 degrees");
}

} // namespace
} // namespace fl::test
