// Proves that the validation plumbing catches errors: a deliberately invalid call must be counted, and the
// flarelab program must fail a run that produced a validation message.
#include "support/gpu_test.h"
#include "support/run_cli.h"

namespace fl::test {
namespace {

TEST(Validation, DeliberateErrorIsCounted) {
    gpu::Context ctx;
    gpu::ContextOptions options;
    options.validate = true;
    gpu::createContext(ctx, options);
    ctx.validation->quiet = true;
    // VUID-VkSamplerCreateInfo-mipLodBias-01069: mipLodBias above maxSamplerLodBias.
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.mipLodBias = ctx.properties.limits.maxSamplerLodBias * 2.0f + 100.0f;
    VkSampler sampler = VK_NULL_HANDLE;
    vkCreateSampler(ctx.device, &info, nullptr, &sampler);
    if (sampler)
        vkDestroySampler(ctx.device, sampler, nullptr);
    EXPECT_GE(ctx.validation->errors.load(), 1u);
    gpu::destroyContext(ctx);
}

TEST(Validation, ProgramFailsOnValidationMessage) {
    // FLARELAB_TEST_VALIDATION_ERROR makes the program commit one invalid call at start-up (test hook).
    std::string out = makeTempDir("validation");
    CliResult r = runFlarelab({"capture", "--out", out, "--width", "64", "--height", "64"},
                              {"FLARELAB_VALIDATE=1", "FLARELAB_TEST_VALIDATION_ERROR=1"});
    EXPECT_EQ(r.exitCode, 3) << r.output;
    EXPECT_NE(r.output.find("validation"), std::string::npos) << r.output;
}

} // namespace
} // namespace fl::test
