#pragma once
// Set 0 of every pipeline as an ordinary descriptor set, written and bound in place of vkCmdPushDescriptorSetKHR,
// where GPU-assisted validation is on: the Khronos layer of Debian 12 (1.3.239) checks a push descriptor's
// accesses against no descriptor or a stale one (Vulkan-ValidationLayers issue 5321, fixed after that
// release), so its bounds checks of our shaders are only meaningful through bound sets (docs/GPU.md).
// The sets live as long as the context (a validation mode for tests and short runs, not for a long viewer
// session); one owner, the Context, destroyed with it.

#include <vulkan/vulkan.h>

#include <mutex>
#include <vector>

namespace fl::gpu {

class DescriptorArena {
public:
    // A set of `layout`, written with `writes` (their dstSet ignored). Thread-safe.
    VkDescriptorSet write(VkDevice device, VkDescriptorSetLayout layout,
                          const std::vector<VkWriteDescriptorSet>& writes);
    void destroy(VkDevice device);

private:
    VkDescriptorPool newPool(VkDevice device);
    std::mutex mutex_;
    std::vector<VkDescriptorPool> pools_;
};

} // namespace fl::gpu
