#pragma once
// Vulkan calls that must not fail: VK_CHECK reports the VkResult by name with file:line and aborts.
#include <vulkan/vulkan.h>

namespace fl::gpu {

const char* vkResultName(VkResult result);
[[noreturn]] void vkFail(VkResult result, const char* call, const char* file, int line);

} // namespace fl::gpu

#define VK_CHECK(call)                                                                             \
    do {                                                                                           \
        VkResult vkCheckResult_ = (call);                                                          \
        if (vkCheckResult_ < 0)                                                                    \
            ::fl::gpu::vkFail(vkCheckResult_, #call, __FILE__, __LINE__);                          \
    } while (0)
