#pragma once
// The descriptor bindings a shader's SPIR-V statically uses, read with SPIRV-Cross, and the check that a
// pipeline's layout holds them: the C++ tables of binding types (one per layout) are checked against the shaders
// they serve when each pipeline is made, so a binding changed on one side is named there, not left to the
// validation layer or to undefined behaviour without it.

#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>
#include <vector>

namespace fl::gpu {

struct ShaderBinding {
    uint32_t set = 0, binding = 0;
    VkDescriptorType type = VK_DESCRIPTOR_TYPE_MAX_ENUM;
    uint32_t count = 1; // descriptors in the binding's array (0: runtime-sized)
    std::string name;   // the variable's name in the shader, for messages
};

// The resources the module uses (its active interface: declared but unused ones are left out, as Vulkan
// allows a layout to lack them). False with a message where SPIRV-Cross cannot parse the module.
bool reflectShaderBindings(const std::vector<uint32_t>& spirv, std::vector<ShaderBinding>& out, std::string& error);

// Empty when every binding `used` has in set 0 is in `layout` with a compatible type, at least its count and
// `stage` among its stages; else the first difference, naming the binding and both sides. Sets 1.. (shared
// layouts the pipeline does not own) are not checked here.
std::string layoutMismatch(const std::vector<ShaderBinding>& used, VkShaderStageFlagBits stage,
                           const std::vector<VkDescriptorSetLayoutBinding>& layout);

} // namespace fl::gpu
