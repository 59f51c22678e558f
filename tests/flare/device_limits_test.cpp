// The flare's buffers against the device's limits: every buffer is bound whole, so one past
// maxStorageBufferRange would be undefined behaviour (validation: VUID-VkWriteDescriptorSet-descriptorType-00333).
// The coarse grids of every ghost and wavelength cannot shrink: too many are refused before anything is
// allocated, with the largest wavelength count that fits. (The splat sums give way to the triangle raster:
// tests/gpu/device_limits_cli_test.cpp.)
#include "core/error.h"
#include "flare_test_util.h"
#include "optics/ghosts.h"
#include "support/gpu_test.h"
#include "core/input_limits.h"

namespace fl::test {
namespace {

class FlareDeviceLimits : public GpuTest {};

// The renderer's refusal of `config` (its UserError's message), "" where it was accepted; nothing is left made.
std::string refusal(const gpu::Context& ctx, const optics::Lens& lens, const flare::FlareConfig& config) {
    flare::FlareRenderer renderer;
    try {
        renderer.init(ctx, lens, config);
        renderer.destroy();
        return "";
    } catch (const UserError& e) {
        EXPECT_FALSE(renderer.initialised());
        return e.what();
    }
}

TEST_F(FlareDeviceLimits, CoarseGridsPastTheStorageRangeAreRefusedBeforeAllocating) {
    const optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    flare::FlareConfig config = sensorConfig(8, 16);
    config.coarseGrid = 32; // the default presets'
    const uint64_t ghosts = optics::enumerateGhosts(lens).size();
    const uint64_t perWavelength = ghosts * 32 * 32 * 48; // FlareVertex: 48 bytes (flare_shared.h)
    const uint64_t range = ctx.properties.limits.maxStorageBufferRange;
    const uint64_t turned = ghosts * 16 * 16 * 48; // the sun disc's turned light, every other vertex each way
    const uint64_t fits = (range - turned) / perWavelength;
    ASSERT_GT(perWavelength * 16 + turned, range) << "this device binds it all: nothing to refuse";
    const std::string what = refusal(ctx, lens, config);
    ASSERT_NE(what, "") << "accepted";
    EXPECT_NE(what.find("maxStorageBufferRange"), std::string::npos) << what;
    EXPECT_NE(what.find(std::to_string(ghosts) + " ghosts x 16 wavelengths on a 32 x 32 grid"), std::string::npos)
        << what;
    EXPECT_NE(what.find("at most " + std::to_string(fits) + " wavelengths"), std::string::npos) << what;
    // The count it names fits.
    config.wavelengths = int(std::max<uint64_t>(1, fits));
    flare::FlareRenderer renderer;
    renderer.init(ctx, lens, config);
    EXPECT_TRUE(renderer.initialised());
    renderer.destroy();
}

// The tracer reads the lens from uniform buffers of FL_FLARE_MAX_SURFACES surfaces. The lens readers refuse a
// longer lens; one made in code is refused by the renderer, with its name and both counts, and nothing is made.
TEST_F(FlareDeviceLimits, ALensOfMoreSurfacesThanTheTracerHoldsIsRefused) {
    optics::Lens lens = repoLens("lenses/dgauss-50mm.lens");
    while (lens.surfaces.size() <= limits::kMaxLensSurfaces) lens.surfaces.insert(lens.surfaces.begin(), lens.surfaces[0]);
    const std::string what = refusal(ctx, lens, sensorConfig(8, 3));
    ASSERT_NE(what, "") << "accepted";
    EXPECT_NE(what.find(std::to_string(lens.surfaces.size())), std::string::npos) << what;
    EXPECT_NE(what.find("maximum " + std::to_string(limits::kMaxLensSurfaces)), std::string::npos) << what;
}

// flare_alloc.comp's room check multiplies grid x grid x wavelengths in 32 bits: a largest adaptive grid past 256
// is refused before anything is made.
TEST_F(FlareDeviceLimits, AnAdaptiveGridPast256IsRefused) {
    const optics::Lens lens = repoLens("lenses/dgauss-50mm.lens");
    flare::FlareConfig config = sensorConfig(0, 3);
    config.maxAdaptiveGrid = 16384;
    const std::string what = refusal(ctx, lens, config);
    EXPECT_NE(what.find("at most 256"), std::string::npos) << (what.empty() ? "accepted" : what);
}

} // namespace
} // namespace fl::test
