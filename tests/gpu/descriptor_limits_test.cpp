// Pipelines' descriptor sets against the device's limits (gpu/descriptor_limits.h), on limits written here:
// Vulkan's guaranteed minimums (the specification's table of required limits) and a desktop driver's.
#include "gpu/descriptor_limits.h"

#include <gtest/gtest.h>

namespace fl::test {
namespace {

VkDescriptorSetLayoutBinding binding(uint32_t i, VkDescriptorType type, VkShaderStageFlags stages, uint32_t count = 1) {
    return VkDescriptorSetLayoutBinding{i, type, count, stages, nullptr};
}

// The smallest limits a Vulkan 1.3 device may have (Vulkan specification, "Required Limits").
VkPhysicalDeviceLimits minimumLimits() {
    VkPhysicalDeviceLimits l{};
    l.maxPerStageDescriptorSamplers = 16;
    l.maxPerStageDescriptorUniformBuffers = 12;
    l.maxPerStageDescriptorStorageBuffers = 4;
    l.maxPerStageDescriptorSampledImages = 16;
    l.maxPerStageDescriptorStorageImages = 4;
    l.maxPerStageDescriptorInputAttachments = 4;
    l.maxPerStageResources = 128;
    l.maxDescriptorSetSamplers = 96;
    l.maxDescriptorSetUniformBuffers = 72;
    l.maxDescriptorSetStorageBuffers = 24;
    l.maxDescriptorSetSampledImages = 96;
    l.maxDescriptorSetStorageImages = 24;
    l.maxDescriptorSetInputAttachments = 4;
    return l;
}

// A compute layout like the flare passes': 5 uniform buffers, 11 storage buffers, the aperture's sampler.
std::vector<VkDescriptorSetLayoutBinding> flareLikeCompute() {
    std::vector<VkDescriptorSetLayoutBinding> b;
    for (uint32_t i = 0; i < 17; ++i)
        b.push_back(binding(i, i < 5 ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER
                               : i == 16 ? VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER
                                         : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                            VK_SHADER_STAGE_COMPUTE_BIT));
    return b;
}

TEST(DescriptorLimits, ElevenStorageBuffersInOneStagePassADesktopDriverAndNotTheMinimum) {
    VkPhysicalDeviceLimits desktop = minimumLimits();
    desktop.maxPerStageDescriptorStorageBuffers = 1u << 20;
    EXPECT_EQ(gpu::descriptorLimitProblem(desktop, 32, flareLikeCompute()), "");
    const std::string problem = gpu::descriptorLimitProblem(minimumLimits(), 32, flareLikeCompute());
    EXPECT_EQ(problem, "needs 11 storage buffers in the compute stage, more than this device allows "
                       "(maxPerStageDescriptorStorageBuffers 4)");
}

TEST(DescriptorLimits, EachStageIsCountedOnItsOwnAndACombinedSamplerIsBothKinds) {
    VkPhysicalDeviceLimits l = minimumLimits();
    l.maxPerStageDescriptorSamplers = 2;
    // Two samplers in each of the vertex and fragment stages: within a per-stage limit of 2.
    std::vector<VkDescriptorSetLayoutBinding> b = {
        binding(0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT),
        binding(1, VK_DESCRIPTOR_TYPE_SAMPLER, VK_SHADER_STAGE_VERTEX_BIT),
        binding(2, VK_DESCRIPTOR_TYPE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT)};
    EXPECT_EQ(gpu::descriptorLimitProblem(l, 32, b), "");
    b.push_back(binding(3, VK_DESCRIPTOR_TYPE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT));
    EXPECT_EQ(gpu::descriptorLimitProblem(l, 32, b),
              "needs 3 samplers in the fragment stage, more than this device allows (maxPerStageDescriptorSamplers 2)");
    // The combined sampler is a sampled image too: 17 of them against 16.
    l = minimumLimits();
    EXPECT_NE(gpu::descriptorLimitProblem(
                  l, 0, {binding(0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT, 17)})
                  .find("maxPerStageDescriptorSamplers 16"),
              std::string::npos);
    l.maxPerStageDescriptorSamplers = 64;
    EXPECT_NE(gpu::descriptorLimitProblem(
                  l, 0, {binding(0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT, 17)})
                  .find("maxPerStageDescriptorSampledImages 16"),
              std::string::npos);
}

TEST(DescriptorLimits, TheSetsTotalsAndThePushedCountHaveLimitsOfTheirOwn) {
    VkPhysicalDeviceLimits l = minimumLimits();
    l.maxPerStageDescriptorStorageBuffers = 16;
    l.maxDescriptorSetStorageBuffers = 20;
    // 12 storage buffers in each of two stages: within the stages' 16, past the set's 20 (24 bindings).
    std::vector<VkDescriptorSetLayoutBinding> b;
    for (uint32_t i = 0; i < 24; ++i)
        b.push_back(binding(i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                            i < 12 ? VK_SHADER_STAGE_VERTEX_BIT : VK_SHADER_STAGE_FRAGMENT_BIT));
    EXPECT_EQ(gpu::descriptorLimitProblem(l, 0, b),
              "needs 24 storage buffers in one descriptor set, more than this device allows "
              "(maxDescriptorSetStorageBuffers 20)");
    l.maxDescriptorSetStorageBuffers = 24;
    EXPECT_EQ(gpu::descriptorLimitProblem(l, 0, b), "");
    EXPECT_EQ(gpu::descriptorLimitProblem(l, 32, b), "");
    EXPECT_EQ(gpu::descriptorLimitProblem(l, 23, b),
              "needs 24 descriptors pushed at once, more than this device allows (maxPushDescriptors 23)");
}

} // namespace
} // namespace fl::test
