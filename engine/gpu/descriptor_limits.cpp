#include "gpu/descriptor_limits.h"

#include <array>
#include <cstdint>

namespace fl::gpu {

namespace {

enum Kind { kSamplers, kUniformBuffers, kStorageBuffers, kSampledImages, kStorageImages, kInputAttachments, kKinds };

// The kinds a descriptor type counts against (a combined image sampler is a sampler and a sampled image).
std::array<bool, kKinds> kindsOf(VkDescriptorType type) {
    std::array<bool, kKinds> k{};
    switch (type) {
    case VK_DESCRIPTOR_TYPE_SAMPLER: k[kSamplers] = true; break;
    case VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER: k[kSamplers] = k[kSampledImages] = true; break;
    case VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE:
    case VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER: k[kSampledImages] = true; break;
    case VK_DESCRIPTOR_TYPE_STORAGE_IMAGE:
    case VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER: k[kStorageImages] = true; break;
    case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER:
    case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC: k[kUniformBuffers] = true; break;
    case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER:
    case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC: k[kStorageBuffers] = true; break;
    case VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT: k[kInputAttachments] = true; break;
    default: break;
    }
    return k;
}

// Each kind's noun and its limits, per stage and per set, by member and by name.
struct KindLimits {
    const char* noun;
    uint32_t VkPhysicalDeviceLimits::*perStage;
    const char* perStageName;
    uint32_t VkPhysicalDeviceLimits::*perSet;
    const char* perSetName;
};
#define FL_KIND(noun, stage, set) {noun, &VkPhysicalDeviceLimits::stage, #stage, &VkPhysicalDeviceLimits::set, #set}
constexpr std::array<KindLimits, kKinds> kLimits = {{
    FL_KIND("samplers", maxPerStageDescriptorSamplers, maxDescriptorSetSamplers),
    FL_KIND("uniform buffers", maxPerStageDescriptorUniformBuffers, maxDescriptorSetUniformBuffers),
    FL_KIND("storage buffers", maxPerStageDescriptorStorageBuffers, maxDescriptorSetStorageBuffers),
    FL_KIND("sampled images", maxPerStageDescriptorSampledImages, maxDescriptorSetSampledImages),
    FL_KIND("storage images", maxPerStageDescriptorStorageImages, maxDescriptorSetStorageImages),
    FL_KIND("input attachments", maxPerStageDescriptorInputAttachments, maxDescriptorSetInputAttachments),
}};
#undef FL_KIND

} // namespace

std::string descriptorLimitProblem(const VkPhysicalDeviceLimits& limits, uint32_t maxPushDescriptors,
                                   const std::vector<VkDescriptorSetLayoutBinding>& bindings) {
    struct Stage {
        VkShaderStageFlagBits bit;
        const char* name;
    };
    constexpr std::array<Stage, 3> stages = {Stage{VK_SHADER_STAGE_VERTEX_BIT, "vertex"},
                                             Stage{VK_SHADER_STAGE_FRAGMENT_BIT, "fragment"},
                                             Stage{VK_SHADER_STAGE_COMPUTE_BIT, "compute"}};
    std::array<uint64_t, kKinds> inSet{};
    uint64_t resourcesWorst = 0;
    const char* resourcesStage = "";
    for (const Stage& stage : stages) {
        std::array<uint64_t, kKinds> count{};
        uint64_t resources = 0;
        for (const VkDescriptorSetLayoutBinding& b : bindings) {
            if (!(b.stageFlags & stage.bit)) continue;
            const std::array<bool, kKinds> k = kindsOf(b.descriptorType);
            for (int i = 0; i < kKinds; ++i) count[size_t(i)] += k[size_t(i)] ? b.descriptorCount : 0;
            // A combined image sampler is one resource (samplers do not count against maxPerStageResources).
            resources += b.descriptorType == VK_DESCRIPTOR_TYPE_SAMPLER ? 0 : b.descriptorCount;
        }
        for (int i = 0; i < kKinds; ++i)
            if (const KindLimits& k = kLimits[size_t(i)]; count[size_t(i)] > limits.*k.perStage)
                return "needs " + std::to_string(count[size_t(i)]) + " " + k.noun + " in the " + stage.name +
                       " stage, more than this device allows (" + k.perStageName + " " +
                       std::to_string(limits.*k.perStage) + ")";
        if (resources > resourcesWorst) resourcesWorst = resources, resourcesStage = stage.name;
    }
    if (resourcesWorst > limits.maxPerStageResources)
        return "needs " + std::to_string(resourcesWorst) + " resources in the " + resourcesStage +
               " stage, more than this device allows (maxPerStageResources " +
               std::to_string(limits.maxPerStageResources) + ")";
    uint64_t pushed = 0;
    for (const VkDescriptorSetLayoutBinding& b : bindings) {
        const std::array<bool, kKinds> k = kindsOf(b.descriptorType);
        for (int i = 0; i < kKinds; ++i) inSet[size_t(i)] += k[size_t(i)] ? b.descriptorCount : 0;
        pushed += b.descriptorCount;
    }
    if (maxPushDescriptors > 0 && pushed > maxPushDescriptors)
        return "needs " + std::to_string(pushed) + " descriptors pushed at once, more than this device allows "
               "(maxPushDescriptors " + std::to_string(maxPushDescriptors) + ")";
    for (int i = 0; i < kKinds; ++i)
        if (const KindLimits& k = kLimits[size_t(i)]; inSet[size_t(i)] > limits.*k.perSet)
            return "needs " + std::to_string(inSet[size_t(i)]) + " " + k.noun +
                   " in one descriptor set, more than this device allows (" + k.perSetName + " " +
                   std::to_string(limits.*k.perSet) + ")";
    return {};
}

} // namespace fl::gpu
