// Every buffer index of the flare's passes in range, shown by GPU-assisted validation with the buffers sized to
// exactly what the frame needs: a frame is rendered once to learn its vertex count, then again with the vertex
// pool (vertices, areas, spectral throughputs, block table) of exactly that many, so that a pass reading or
// writing one vertex past the frame's last (an area pass's neighbour, a trace pair's second ray, a splat's
// triangle corner) reads past the buffer's end and is reported. The image must be the same as with room to spare.
#include "flare/sensor_image.h"
#include "flare_test_util.h"
#include "gpu/context.h"
#include "support/validation_env.h"

#include <gtest/gtest.h>


namespace fl::test {
namespace {

// A context under GPU-assisted validation with the debug-info shaders (messages name file:line), whatever the
// process's own validation mode.
class FlareExactBuffers : public ::testing::Test {
protected:
    void SetUp() override {
        gpu::ContextOptions options;
        options.validate = true;
        gpu::createContext(ctx, options);
        ASSERT_TRUE(ctx.validationChecks.gpuAssisted);
    }
    void TearDown() override {
        gpu::destroyContext(ctx);
        EXPECT_EQ(ctx.validation->total(), 0u) << "validation messages during the test (printed above)";
    }
    EnvScope checks_{"FLARELAB_VALIDATE_CHECKS", "gpuav"};
    EnvScope shaders_{"FLARELAB_SHADER_DIR", debugShaderDir()};
    gpu::Context ctx;
};

struct Frame {
    flare::SensorImage image;
    flare::FlareStats stats;
};

Frame render(const gpu::Context& ctx, const optics::Lens& lens, const flare::FlareConfig& config, double sunDiscDeg) {
    flare::FlareRenderer renderer;
    renderer.init(ctx, lens, config);
    Frame f;
    f.image = flare::renderSensorImage(ctx, renderer, flare::lightFromSunAngles(12.0, 4.0), 64, 0, -1, glm::dvec3(1.0),
                                       sunDiscDeg);
    f.stats = renderer.readStats();
    renderer.destroy();
    return f;
}

void expectInRangeWithExactBuffers(const gpu::Context& ctx, flare::FlareConfig config, double sunDiscDeg) {
    const optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    const Frame roomy = render(ctx, lens, config, sunDiscDeg);
    ASSERT_GT(roomy.stats.vertices, 0u);
    ASSERT_EQ(roomy.stats.lowered, 0u);
    config.maxVertices = roomy.stats.vertices;
    const Frame exact = render(ctx, lens, config, sunDiscDeg);
    EXPECT_EQ(exact.stats.vertices, roomy.stats.vertices);
    EXPECT_EQ(exact.stats.lowered, 0u) << "the exact pool must hold the frame's grids";
    EXPECT_TRUE(allFinite(exact.image.rgba));
    EXPECT_TRUE(exact.image.rgba == roomy.image.rgba) << "the same frame in an exactly sized pool";
}

TEST_F(FlareExactBuffers, FixedGridsSplat) {
    // Four ghosts (one crossing the stop three times, a wide faint one): GPU-AV's splat over all 351 takes minutes.
    const optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    expectInRangeWithExactBuffers(
        ctx, sensorConfig(8, 3, {ghost(lens, "6,5"), ghost(lens, "19,14"), ghost(lens, "3,1"), ghost(lens, "28,26")}),
        0.0);
}

TEST_F(FlareExactBuffers, FixedOddGridsTriangleRasterEveryGhost) {
    flare::FlareConfig c = sensorConfig(7, 3); // odd grids: a trace pair's second ray is each item's last vertex
    c.splat = false;
    expectInRangeWithExactBuffers(ctx, c, 0.0);
}

TEST_F(FlareExactBuffers, AdaptiveGridsWithTheSunsDisc) {
    // Eight ghosts of every kind (bright, three stop crossings, wide and faint, one-path): the disc's splat
    // over all 351 takes minutes under GPU-AV.
    const optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    std::vector<optics::Ghost> ghosts;
    for (const char* g : {"6,5", "19,14", "3,1", "28,26", "4,2", "12,10", "16,13", "9,3"}) ghosts.push_back(ghost(lens, g));
    flare::FlareConfig c = sensorConfig(0, 3, ghosts);
    c.maxAdaptiveGrid = 16;
    expectInRangeWithExactBuffers(ctx, c, 0.53);
}

} // namespace
} // namespace fl::test
