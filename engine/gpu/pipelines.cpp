#include "gpu/pipelines.h"

#include "gpu/descriptor_limits.h"

#include "core/paths.h"
#include "gpu/vk_check.h"

#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace fl::gpu {

namespace {

// 32-bit specialization constants, constant_id 0, 1, ... in order; `entries` holds the map the info points at.
// Null when there are none.
const VkSpecializationInfo* specializationInfo(const std::vector<uint32_t>& values,
                                               std::vector<VkSpecializationMapEntry>& entries,
                                               VkSpecializationInfo& info) {
    entries.clear();
    for (uint32_t i = 0; i < values.size(); ++i)
        entries.push_back({i, i * uint32_t(sizeof(uint32_t)), sizeof(uint32_t)});
    info = {uint32_t(entries.size()), entries.data(), values.size() * sizeof(uint32_t), values.data()};
    return values.empty() ? nullptr : &info;
}

} // namespace

bool readSpirv(const std::string& name, std::vector<uint32_t>& words, std::string& error) {
    const std::filesystem::path path = shaderDir() / (name + ".spv");
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        error = path.string() + ": cannot open compiled shader";
        return false;
    }
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
    if (bytes.empty() || bytes.size() % 4 != 0) {
        error = path.string() + ": not a SPIR-V module";
        return false;
    }
    words.resize(bytes.size() / 4);
    std::memcpy(words.data(), bytes.data(), bytes.size());
    return true;
}

VkShaderModule loadShaderModule(const Context& ctx, const std::string& name, std::string& error,
                                std::vector<ShaderBinding>* used) {
    std::vector<uint32_t> words;
    if (!readSpirv(name, words, error)) return VK_NULL_HANDLE;
    if (used && !reflectShaderBindings(words, *used, error)) {
        error = (shaderDir() / (name + ".spv")).string() + ": " + error;
        return VK_NULL_HANDLE;
    }
    VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    info.codeSize = words.size() * sizeof(uint32_t);
    info.pCode = words.data();
    VkShaderModule module = VK_NULL_HANDLE;
    if (vkCreateShaderModule(ctx.device, &info, nullptr, &module) != VK_SUCCESS) {
        error = (shaderDir() / (name + ".spv")).string() + ": vkCreateShaderModule failed";
        return VK_NULL_HANDLE;
    }
    return module;
}

namespace {

// maxPushDescriptors where set 0 is pushed; 0 (not checked) where it is bound from the arena.
uint32_t pushedLimit(const Context& ctx) { return ctx.descriptorArena ? 0 : ctx.maxPushDescriptors; }

void createLayout(const Context& ctx, const std::vector<VkDescriptorSetLayoutBinding>& bindings,
                  uint32_t pushBytes, VkShaderStageFlags pushStages, Pipeline& out,
                  const std::vector<VkDescriptorSetLayout>& extraSets = {}) {
    VkDescriptorSetLayoutCreateInfo setInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    // Pushed, except under GPU-assisted validation (gpu/descriptor_arena.h).
    setInfo.flags = ctx.descriptorArena ? 0 : VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
    setInfo.bindingCount = uint32_t(bindings.size());
    setInfo.pBindings = bindings.data();
    VK_CHECK(vkCreateDescriptorSetLayout(ctx.device, &setInfo, nullptr, &out.setLayout));
    VkPushConstantRange range{pushStages, 0, pushBytes};
    std::vector<VkDescriptorSetLayout> sets = {out.setLayout};
    sets.insert(sets.end(), extraSets.begin(), extraSets.end());
    VkPipelineLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layoutInfo.setLayoutCount = uint32_t(sets.size());
    layoutInfo.pSetLayouts = sets.data();
    layoutInfo.pushConstantRangeCount = pushBytes ? 1 : 0;
    layoutInfo.pPushConstantRanges = &range;
    VK_CHECK(vkCreatePipelineLayout(ctx.device, &layoutInfo, nullptr, &out.layout));
}

} // namespace

bool createGraphicsPipeline(const Context& ctx, const GraphicsPipelineDesc& desc, Pipeline& out,
                            std::string& error) {
    const std::string problem = descriptorLimitProblem(ctx.properties.limits, pushedLimit(ctx), desc.bindings);
    if (!problem.empty()) {
        error = desc.vertexShader + "+" + desc.fragmentShader + ": its descriptor set " + problem;
        return false;
    }
    std::vector<ShaderBinding> vsUsed, fsUsed;
    VkShaderModule vs = loadShaderModule(ctx, desc.vertexShader, error, &vsUsed);
    if (!vs)
        return false;
    VkShaderModule fs = loadShaderModule(ctx, desc.fragmentShader, error, &fsUsed);
    if (!fs) {
        vkDestroyShaderModule(ctx.device, vs, nullptr);
        return false;
    }
    std::string mismatch = layoutMismatch(vsUsed, VK_SHADER_STAGE_VERTEX_BIT, desc.bindings);
    if (mismatch.empty()) mismatch = layoutMismatch(fsUsed, VK_SHADER_STAGE_FRAGMENT_BIT, desc.bindings);
    if (!mismatch.empty()) {
        error = desc.vertexShader + "+" + desc.fragmentShader + ": " + mismatch;
        vkDestroyShaderModule(ctx.device, vs, nullptr);
        vkDestroyShaderModule(ctx.device, fs, nullptr);
        return false;
    }
    Pipeline p;
    p.bindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    createLayout(ctx, desc.bindings, desc.pushConstantBytes,
                 VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, p, desc.extraSetLayouts);

    std::array<VkPipelineShaderStageCreateInfo, 2> stages{};
    stages[0] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, vs,
                 "main", nullptr};
    std::vector<VkSpecializationMapEntry> entries;
    VkSpecializationInfo spec{};
    stages[1] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT, fs,
                 "main", specializationInfo(desc.fragmentSpecialization, entries, spec)};
    VkPipelineVertexInputStateCreateInfo vertexInput{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkVertexInputBindingDescription vertexBinding{0, desc.vertexStride, VK_VERTEX_INPUT_RATE_VERTEX};
    if (desc.vertexStride) {
        vertexInput.vertexBindingDescriptionCount = 1;
        vertexInput.pVertexBindingDescriptions = &vertexBinding;
        vertexInput.vertexAttributeDescriptionCount = uint32_t(desc.vertexAttributes.size());
        vertexInput.pVertexAttributeDescriptions = desc.vertexAttributes.data();
    }
    VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    assembly.topology = desc.topology;
    VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    viewport.viewportCount = 1;
    viewport.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    raster.polygonMode = desc.polygonMode;
    raster.cullMode = desc.cullMode;
    raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    raster.lineWidth = 1.0f;
    raster.depthBiasEnable = desc.depthBias;
    raster.depthBiasConstantFactor = desc.depthBias ? 1.5f : 0.0f;
    raster.depthBiasSlopeFactor = desc.depthBias ? 2.0f : 0.0f;
    raster.depthClampEnable = desc.depthClamp;
    VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    depth.depthTestEnable = desc.depthTest;
    depth.depthWriteEnable = desc.depthWrite;
    depth.depthCompareOp = desc.depthCompare;
    std::vector<VkPipelineColorBlendAttachmentState> blends(desc.colorFormats.size());
    for (VkPipelineColorBlendAttachmentState& b : blends) {
        b.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT |
                           VK_COLOR_COMPONENT_A_BIT;
        if (desc.blend == BlendMode::Additive) {
            b.blendEnable = VK_TRUE;
            b.srcColorBlendFactor = VK_BLEND_FACTOR_ONE;
            b.dstColorBlendFactor = VK_BLEND_FACTOR_ONE;
            b.colorBlendOp = VK_BLEND_OP_ADD;
            b.srcAlphaBlendFactor = VK_BLEND_FACTOR_ZERO;
            b.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
            b.alphaBlendOp = VK_BLEND_OP_ADD;
        } else if (desc.blend == BlendMode::Alpha) {
            b.blendEnable = VK_TRUE;
            b.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
            b.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
            b.colorBlendOp = VK_BLEND_OP_ADD;
            b.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
            b.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
            b.alphaBlendOp = VK_BLEND_OP_ADD;
        }
    }
    VkPipelineColorBlendStateCreateInfo blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    blend.attachmentCount = uint32_t(blends.size());
    blend.pAttachments = blends.data();
    std::vector<VkDynamicState> dynamicStates = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    if (desc.dynamicCullMode)
        dynamicStates.push_back(VK_DYNAMIC_STATE_CULL_MODE);
    VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dynamic.dynamicStateCount = uint32_t(dynamicStates.size());
    dynamic.pDynamicStates = dynamicStates.data();
    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = uint32_t(desc.colorFormats.size());
    rendering.pColorAttachmentFormats = desc.colorFormats.data();
    rendering.depthAttachmentFormat = desc.depthFormat;

    VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    info.pNext = &rendering;
    info.stageCount = uint32_t(stages.size());
    info.pStages = stages.data();
    info.pVertexInputState = &vertexInput;
    info.pInputAssemblyState = &assembly;
    info.pViewportState = &viewport;
    info.pRasterizationState = &raster;
    info.pMultisampleState = &multisample;
    info.pDepthStencilState = &depth;
    info.pColorBlendState = &blend;
    info.pDynamicState = &dynamic;
    info.layout = p.layout;
    VkResult result = vkCreateGraphicsPipelines(ctx.device, VK_NULL_HANDLE, 1, &info, nullptr, &p.pipeline);
    vkDestroyShaderModule(ctx.device, vs, nullptr);
    vkDestroyShaderModule(ctx.device, fs, nullptr);
    if (result != VK_SUCCESS) {
        error = desc.vertexShader + "+" + desc.fragmentShader + ": pipeline creation failed: " + vkResultName(result);
        destroyPipeline(ctx, p);
        return false;
    }
    out = p;
    return true;
}

bool createComputePipeline(const Context& ctx, const std::string& shader,
                           const std::vector<VkDescriptorSetLayoutBinding>& bindings, uint32_t pushConstantBytes,
                           Pipeline& out, std::string& error, const std::vector<uint32_t>& specialization) {
    const std::string problem = descriptorLimitProblem(ctx.properties.limits, pushedLimit(ctx), bindings);
    if (!problem.empty()) {
        error = shader + ": its descriptor set " + problem;
        return false;
    }
    std::vector<ShaderBinding> used;
    VkShaderModule cs = loadShaderModule(ctx, shader, error, &used);
    if (!cs)
        return false;
    if (const std::string mismatch = layoutMismatch(used, VK_SHADER_STAGE_COMPUTE_BIT, bindings); !mismatch.empty()) {
        error = shader + ": " + mismatch;
        vkDestroyShaderModule(ctx.device, cs, nullptr);
        return false;
    }
    Pipeline p;
    p.bindPoint = VK_PIPELINE_BIND_POINT_COMPUTE;
    createLayout(ctx, bindings, pushConstantBytes, VK_SHADER_STAGE_COMPUTE_BIT, p);
    std::vector<VkSpecializationMapEntry> entries;
    VkSpecializationInfo spec{};
    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, cs,
                  "main", specializationInfo(specialization, entries, spec)};
    info.layout = p.layout;
    VkResult result = vkCreateComputePipelines(ctx.device, VK_NULL_HANDLE, 1, &info, nullptr, &p.pipeline);
    vkDestroyShaderModule(ctx.device, cs, nullptr);
    if (result != VK_SUCCESS) {
        error = shader + ": compute pipeline creation failed: " + vkResultName(result);
        destroyPipeline(ctx, p);
        return false;
    }
    out = p;
    return true;
}

void destroyPipeline(const Context& ctx, Pipeline& p) {
    if (p.pipeline)
        vkDestroyPipeline(ctx.device, p.pipeline, nullptr);
    if (p.layout)
        vkDestroyPipelineLayout(ctx.device, p.layout, nullptr);
    if (p.setLayout)
        vkDestroyDescriptorSetLayout(ctx.device, p.setLayout, nullptr);
    p = Pipeline{};
}

void pushDescriptors(const Context& ctx, VkCommandBuffer cmd, const Pipeline& pipeline,
                     const std::vector<VkWriteDescriptorSet>& writes) {
    if (ctx.descriptorArena) {
        const VkDescriptorSet set = ctx.descriptorArena->write(ctx.device, pipeline.setLayout, writes);
        vkCmdBindDescriptorSets(cmd, pipeline.bindPoint, pipeline.layout, 0, 1, &set, 0, nullptr);
        return;
    }
    ctx.cmdPushDescriptorSet(cmd, pipeline.bindPoint, pipeline.layout, 0, uint32_t(writes.size()), writes.data());
}

VkDescriptorSetLayoutBinding binding(uint32_t index, VkDescriptorType type, VkShaderStageFlags stages) {
    return VkDescriptorSetLayoutBinding{index, type, 1, stages, nullptr};
}

VkWriteDescriptorSet writeImage(uint32_t binding, VkDescriptorType type, const VkDescriptorImageInfo* info) {
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstBinding = binding;
    w.descriptorCount = 1;
    w.descriptorType = type;
    w.pImageInfo = info;
    return w;
}

VkWriteDescriptorSet writeBuffer(uint32_t binding, VkDescriptorType type, const VkDescriptorBufferInfo* info) {
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstBinding = binding;
    w.descriptorCount = 1;
    w.descriptorType = type;
    w.pBufferInfo = info;
    return w;
}

bool recompileShaders(std::string& log) {
#if defined(FLARELAB_GLSLANG) && defined(FLARELAB_SHADER_SOURCE_DIR)
    namespace fs = std::filesystem;
    bool ok = true;
    fs::path source = FLARELAB_SHADER_SOURCE_DIR;
    fs::create_directories(shaderDir());
    for (const fs::directory_entry& entry : fs::directory_iterator(source)) {
        std::string ext = entry.path().extension().string();
        if (ext != ".vert" && ext != ".frag" && ext != ".comp")
            continue;
        fs::path output = shaderDir() / (entry.path().filename().string() + ".spv");
        std::string command = std::string(FLARELAB_GLSLANG) + " --target-env vulkan1.3 -I" + source.string() +
                              " -o " + output.string() + ".tmp " + entry.path().string() + " 2>&1";
        FILE* pipe = popen(command.c_str(), "r");
        if (!pipe) {
            log += "cannot run " + std::string(FLARELAB_GLSLANG) + "\n";
            return false;
        }
        std::string out;
        char buffer[512];
        while (fgets(buffer, sizeof(buffer), pipe))
            out += buffer;
        if (pclose(pipe) != 0) {
            ok = false;
            log += out;
            fs::remove(output.string() + ".tmp");
        } else {
            fs::rename(output.string() + ".tmp", output);
        }
    }
    return ok;
#else
    log = "shader recompilation is not available in this build";
    return false;
#endif
}

} // namespace fl::gpu
