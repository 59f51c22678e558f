// GPU-assisted validation as the contract of the GPUs we cannot test on: it sees an out-of-bounds read through
// our descriptor path (set 0 bound from the context's DescriptorArena, not pushed: the layer of Debian 12
// checks push descriptors against stale state), and the flare, scene and capture run clean under it.
#include "gpu/context.h"
#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "support/run_cli.h"
#include "support/validation_env.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace fl::test {
namespace {

// One dispatch of test_out_of_bounds.comp reading data[index] from a buffer of `count` uints; returns the
// validation messages it raised.
uint32_t messagesReading(uint32_t count, uint32_t index) {
    EnvScope scope("FLARELAB_VALIDATE_CHECKS", "gpuav");
    gpu::Context ctx;
    gpu::ContextOptions options;
    options.validate = true;
    gpu::createContext(ctx, options);
    EXPECT_TRUE(ctx.validationChecks.gpuAssisted);
    EXPECT_TRUE(ctx.descriptorArena != nullptr);
    ctx.validation->quiet = index >= count;
    gpu::Buffer data = gpu::createBuffer(ctx, count * sizeof(uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                         gpu::MemoryKind::HostVisible);
    gpu::Buffer result = gpu::createBuffer(ctx, 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryKind::HostVisible);
    gpu::Pipeline pipeline;
    std::string error;
    const std::vector<VkDescriptorSetLayoutBinding> bindings = {
        gpu::binding(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT),
        gpu::binding(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT)};
    EXPECT_TRUE(gpu::createComputePipeline(ctx, "test_out_of_bounds.comp", bindings, sizeof(uint32_t), pipeline, error))
        << error;
    gpu::submitNow(ctx, [&](VkCommandBuffer cmd) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.pipeline);
        const VkDescriptorBufferInfo a{data.buffer, 0, VK_WHOLE_SIZE}, b{result.buffer, 0, VK_WHOLE_SIZE};
        gpu::pushDescriptors(ctx, cmd, pipeline,
                             {gpu::writeBuffer(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &a),
                              gpu::writeBuffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &b)});
        vkCmdPushConstants(cmd, pipeline.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(index), &index);
        vkCmdDispatch(cmd, 1, 1, 1);
    });
    gpu::destroyPipeline(ctx, pipeline);
    gpu::destroyBuffer(ctx, data);
    gpu::destroyBuffer(ctx, result);
    gpu::destroyContext(ctx);
    return ctx.validation->total();
}

TEST(ValidationChecks, AnUnknownCheckIsRefusedWithTheVariableNamed) {
    CliResult r = runFlarelab({"render", repoPath("scenes/validation.gltf"), "--width", "32", "--height", "32", "--out",
                               makeTempDir("checks") + "/x.png"},
                              {"FLARELAB_VALIDATE=1", "FLARELAB_VALIDATE_CHECKS=sync,bogus"});
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("FLARELAB_VALIDATE_CHECKS='sync,bogus': unknown check 'bogus'"), std::string::npos)
        << r.output;
}

TEST(GpuAssisted, SeesAReadOnePastTheEndOfABuffer) {
    EXPECT_EQ(messagesReading(64, 63), 0u) << "the last element is in bounds";
    EXPECT_GE(messagesReading(64, 64), 1u) << "one past the end must be reported";
}

// A render under GPU-assisted validation, with the debug-info shaders: no message, a finite image.
void expectCleanUnderGpuAssisted(std::vector<std::string> args) {
    const std::string dir = makeTempDir("gpuav");
    args.insert(args.end(), {"--width", "96", "--height", "54", "--out", dir + "/frame.exr"});
    CliResult r = runFlarelab(
        args, {"FLARELAB_VALIDATE=1", "FLARELAB_VALIDATE_CHECKS=gpuav", "FLARELAB_SHADER_DIR=" + debugShaderDir()});
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(r.output.find("validation"), std::string::npos) << r.output;
}

TEST(GpuAssisted, TracedFlareOutdoorsIsClean) {
    expectCleanUnderGpuAssisted({"render", repoPath("scenes/outdoor.gltf"), "--lens",
                                 repoPath("lenses/nikon-28-75mm.lens"), "--sun-deg", "4,2"});
}

TEST(GpuAssisted, SceneWithShadowsAndLightsIsClean) {
    expectCleanUnderGpuAssisted({"render", repoPath("scenes/validation.gltf")});
}

TEST(GpuAssisted, NightStreetScreenFlaresAreClean) {
    expectCleanUnderGpuAssisted({"render", repoPath("scenes/outdoor_night.gltf"), "--lens",
                                 repoPath("lenses/nikon-28-75mm.lens"), "--exposure-ev100", "4"});
}

TEST(GpuAssisted, FlareDebugViewsAreClean) {
    // The draft preset: the views' own shaders are what is checked here, the default's passes above.
    for (const char* view : {"reldist", "grid"})
        expectCleanUnderGpuAssisted({"render", repoPath("scenes/outdoor.gltf"), "--lens",
                                     repoPath("lenses/nikon-28-75mm.lens"), "--sun-deg", "4,2", "--view", view,
                                     "--flare-quality", "draft"});
}

TEST(GpuAssisted, CaptureWithAMovingSunIsClean) {
    // Three frames through the Nikon with the sun moving, the overlay on: kept plans, re-traces and the stats
    // read late, the paths a capture takes after its first frame.
    const std::string dir = makeTempDir("gpuav-capture");
    const std::string script = dir + "/shot.json";
    std::ofstream(script) << R"({
  "scene": ")" << repoPath("scenes/outdoor.gltf")
                          << R"(",
  "lens": ")" << repoPath("lenses/nikon-28-75mm.lens")
                          << R"(",
  "width": 96, "height": 54, "frames": 3, "fps": 4,
  "output": {"name": "f_%04d", "layers": ["beauty", "scene", "flare"]},
  "sun": {"keys": [{"time": 0, "azimuth_deg": -6, "elevation_deg": 4}, {"time": 1, "azimuth_deg": 6, "elevation_deg": 5}]},
  "shots": [{"from": 0, "to": 2, "overlay": true}]
})";
    CliResult r = runFlarelab(
        {"capture", script, "--out", dir + "/out"},
        {"FLARELAB_VALIDATE=1", "FLARELAB_VALIDATE_CHECKS=gpuav", "FLARELAB_SHADER_DIR=" + debugShaderDir()});
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(r.output.find("validation"), std::string::npos) << r.output;
}

} // namespace
} // namespace fl::test
