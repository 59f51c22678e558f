#pragma once
// What the program needs of a Vulkan device beyond Vulkan 1.3's guarantees, checked when the context is made so
// that a GPU without it gets the feature's name instead of undefined behaviour later (docs/GPU.md lists which
// GPUs lack which). Descriptor counts are checked per pipeline (gpu/descriptor_limits.h).

#include <vulkan/vulkan.h>

#include <string>
#include <vector>

namespace fl::gpu {

struct DeviceNeed {
    std::string name;   // the feature, extension or format property as the specification names it
    std::string usedBy; // what in Flarelab needs it
    bool present = false;
};

// Every need and whether `device` has it.
std::vector<DeviceNeed> deviceNeeds(VkPhysicalDevice device);

// "" when every need is met, else one line naming each missing one and its user.
std::string missingNeeds(const std::vector<DeviceNeed>& needs);

} // namespace fl::gpu
