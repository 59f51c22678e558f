#include "gpu/device_support.h"

#include <cstring>

namespace fl::gpu {
namespace {

bool hasExtension(VkPhysicalDevice device, const char* name) {
    uint32_t count = 0;
    vkEnumerateDeviceExtensionProperties(device, nullptr, &count, nullptr);
    std::vector<VkExtensionProperties> extensions(count);
    vkEnumerateDeviceExtensionProperties(device, nullptr, &count, extensions.data());
    for (const VkExtensionProperties& e : extensions)
        if (std::strcmp(e.extensionName, name) == 0) return true;
    return false;
}

// Optimal-tiling features of `format` (VkFormatProperties3: the depth comparison bit is only there).
bool formatHas(VkPhysicalDevice device, VkFormat format, VkFormatFeatureFlags2 features) {
    VkFormatProperties3 p3{VK_STRUCTURE_TYPE_FORMAT_PROPERTIES_3};
    VkFormatProperties2 p{VK_STRUCTURE_TYPE_FORMAT_PROPERTIES_2};
    p.pNext = &p3;
    vkGetPhysicalDeviceFormatProperties2(device, format, &p);
    return (p3.optimalTilingFeatures & features) == features;
}

} // namespace

std::vector<DeviceNeed> deviceNeeds(VkPhysicalDevice device) {
    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    features.pNext = &f13;
    vkGetPhysicalDeviceFeatures2(device, &features);
    const VkPhysicalDeviceFeatures& f = features.features;
    return {
        {"dynamicRendering", "every render pass (Vulkan 1.3)", f13.dynamicRendering != 0},
        {"synchronization2", "every barrier (Vulkan 1.3)", f13.synchronization2 != 0},
        {"maintenance4", "the compute shaders' SPIR-V (Vulkan 1.3)", f13.maintenance4 != 0},
        {VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME, "every pipeline's descriptor set 0",
         hasExtension(device, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME)},
        {"fillModeNonSolid", "the flare's grid view (wireframe)", f.fillModeNonSolid != 0},
        {"R32_SFLOAT SAMPLED_IMAGE_FILTER_LINEAR", "the aperture's distance field, sampled bilinearly",
         formatHas(device, VK_FORMAT_R32_SFLOAT,
                   VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT)},
        // The shadow map is sampled with a comparison (sampler2DShadow): the depth comparison bit, not linear
        // filtering, is what the specification asks of the format for it.
        {"D32_SFLOAT DEPTH_STENCIL_ATTACHMENT + SAMPLED_IMAGE_DEPTH_COMPARISON",
         "the depth buffer and the sun's shadow map",
         formatHas(device, VK_FORMAT_D32_SFLOAT,
                   VK_FORMAT_FEATURE_2_DEPTH_STENCIL_ATTACHMENT_BIT | VK_FORMAT_FEATURE_2_SAMPLED_IMAGE_BIT |
                       VK_FORMAT_FEATURE_2_SAMPLED_IMAGE_DEPTH_COMPARISON_BIT)},
        {"R16G16B16A16_SFLOAT COLOR_ATTACHMENT_BLEND + STORAGE_IMAGE", "the HDR target (blended ghosts, diffraction)",
         formatHas(device, VK_FORMAT_R16G16B16A16_SFLOAT,
                   VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BLEND_BIT | VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT)},
        {"R32G32B32A32_SFLOAT STORAGE_IMAGE", "the flare's splat levels, the starburst and the anamorphic streaks",
         formatHas(device, VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT)},
    };
}

std::string missingNeeds(const std::vector<DeviceNeed>& needs) {
    std::string text;
    for (const DeviceNeed& n : needs)
        if (!n.present) text += (text.empty() ? "" : "; ") + n.name + " (" + n.usedBy + ")";
    return text;
}

} // namespace fl::gpu
