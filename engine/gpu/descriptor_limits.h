#pragma once
// A pipeline's descriptor bindings against the device's per-stage and per-set limits. Vulkan guarantees only
// small counts (4 storage buffers and 12 uniform buffers in one stage); desktop drivers give far more, but a
// layout past the device's limit is invalid, so it is refused with the limit's name before it is made.

#include <vulkan/vulkan.h>

#include <string>
#include <vector>

namespace fl::gpu {

// Empty when the bindings of one push-descriptor set (every pipeline's set 0) fit `limits` and
// maxPushDescriptors (VkPhysicalDevicePushDescriptorPropertiesKHR; 0: not checked); else which stage needs how
// many descriptors of a kind, and the limit by name and value. The sets a pipeline shares with others (its sets
// 1..) are not counted here.
std::string descriptorLimitProblem(const VkPhysicalDeviceLimits& limits, uint32_t maxPushDescriptors,
                                   const std::vector<VkDescriptorSetLayoutBinding>& bindings);

} // namespace fl::gpu
