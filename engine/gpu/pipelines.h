#pragma once
// Shader modules loaded from the build's SPIR-V folder, and graphics/compute pipelines with one push-descriptor
// set and a push-constant block. Pipelines use dynamic rendering, so no render passes exist anywhere.
// Creation returns false with a message instead of aborting, so the viewer survives a bad shader edit.

#include "gpu/context.h"
#include "gpu/shader_reflection.h"

#include <string>
#include <vector>

namespace fl::gpu {

struct Pipeline {
    VkPipeline pipeline = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
    VkPipelineBindPoint bindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
};

enum class BlendMode { None, Additive, Alpha };

struct GraphicsPipelineDesc {
    std::string vertexShader;   // e.g. "fullscreen.vert" -> <shaderDir>/fullscreen.vert.spv
    std::string fragmentShader;
    std::vector<VkFormat> colorFormats;
    VkFormat depthFormat = VK_FORMAT_UNDEFINED;
    bool depthTest = false;
    bool depthWrite = false;
    VkCompareOp depthCompare = VK_COMPARE_OP_GREATER_OR_EQUAL; // reverse Z
    BlendMode blend = BlendMode::None;
    VkCullModeFlags cullMode = VK_CULL_MODE_NONE;
    VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPolygonMode polygonMode = VK_POLYGON_MODE_FILL;
    uint32_t pushConstantBytes = 0;
    std::vector<VkDescriptorSetLayoutBinding> bindings; // one push-descriptor set (set 0)
    std::vector<VkDescriptorSetLayout> extraSetLayouts; // sets 1.. (not owned by the pipeline)
    uint32_t vertexStride = 0;                          // 0: no vertex buffer (vertex pulling)
    std::vector<VkVertexInputAttributeDescription> vertexAttributes;
    bool depthBias = false;                             // slope-scaled bias (shadow maps)
    bool depthClamp = false;
    bool dynamicCullMode = false;                       // vkCmdSetCullMode before each draw
    // The fragment shader's 32-bit specialization constants, constant_id 0, 1, ...
    std::vector<uint32_t> fragmentSpecialization;
};

// Reads <shaderDir>/<name>.spv. Returns VK_NULL_HANDLE and sets `error` when missing or invalid.
// The build's SPIR-V of shader `name` (<shaderDir>/<name>.spv) as words; false with a message naming the file.
bool readSpirv(const std::string& name, std::vector<uint32_t>& words, std::string& error);
// `used`, when given: the descriptor bindings the module statically uses (gpu/shader_reflection.h).
VkShaderModule loadShaderModule(const Context& ctx, const std::string& name, std::string& error,
                                std::vector<ShaderBinding>* used = nullptr);

bool createGraphicsPipeline(const Context& ctx, const GraphicsPipelineDesc& desc, Pipeline& out,
                            std::string& error);
// `specialization`: the values of the shader's 32-bit specialization constants, constant_id 0, 1, ...
bool createComputePipeline(const Context& ctx, const std::string& shader,
                           const std::vector<VkDescriptorSetLayoutBinding>& bindings, uint32_t pushConstantBytes,
                           Pipeline& out, std::string& error, const std::vector<uint32_t>& specialization = {});
void destroyPipeline(const Context& ctx, Pipeline& pipeline);

// vkCmdPushDescriptorSetKHR on set 0 of `pipeline` (bound from the context's DescriptorArena under GPU-assisted
// validation).
void pushDescriptors(const Context& ctx, VkCommandBuffer cmd, const Pipeline& pipeline,
                     const std::vector<VkWriteDescriptorSet>& writes);

VkDescriptorSetLayoutBinding binding(uint32_t index, VkDescriptorType type, VkShaderStageFlags stages);
VkWriteDescriptorSet writeImage(uint32_t binding, VkDescriptorType type, const VkDescriptorImageInfo* info);
VkWriteDescriptorSet writeBuffer(uint32_t binding, VkDescriptorType type, const VkDescriptorBufferInfo* info);

// Recompiles every GLSL source of the project's shaders/ folder into the SPIR-V folder with glslangValidator
// (the viewer's R key). Returns false and the compiler's output when a shader fails.
bool recompileShaders(std::string& log);

} // namespace fl::gpu
