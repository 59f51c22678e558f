#include "gpu/shader_reflection.h"

#include <spirv_cross/spirv_cross_c.h>

#include <memory>

namespace fl::gpu {

namespace {

const char* typeName(VkDescriptorType t) {
    switch (t) {
    case VK_DESCRIPTOR_TYPE_SAMPLER: return "sampler";
    case VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER: return "combined image sampler";
    case VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE: return "sampled image";
    case VK_DESCRIPTOR_TYPE_STORAGE_IMAGE: return "storage image";
    case VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER: return "uniform texel buffer";
    case VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER: return "storage texel buffer";
    case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER: return "uniform buffer";
    case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER: return "storage buffer";
    case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC: return "dynamic uniform buffer";
    case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC: return "dynamic storage buffer";
    case VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT: return "input attachment";
    default: return "descriptor of another kind";
    }
}

// A layout's type serves the shader's: the same, or the dynamic form of a buffer.
bool serves(VkDescriptorType layout, VkDescriptorType shader) {
    if (layout == shader) return true;
    if (shader == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER) return layout == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC;
    if (shader == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER) return layout == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC;
    return false;
}

const char* stageName(VkShaderStageFlagBits s) {
    switch (s) {
    case VK_SHADER_STAGE_VERTEX_BIT: return "vertex";
    case VK_SHADER_STAGE_FRAGMENT_BIT: return "fragment";
    case VK_SHADER_STAGE_COMPUTE_BIT: return "compute";
    default: return "other";
    }
}

struct ContextDeleter {
    void operator()(spvc_context_s* c) const { spvc_context_destroy(c); }
};

} // namespace

bool reflectShaderBindings(const std::vector<uint32_t>& spirv, std::vector<ShaderBinding>& out, std::string& error) {
    out.clear();
    spvc_context raw = nullptr;
    if (spvc_context_create(&raw) != SPVC_SUCCESS) {
        error = "SPIRV-Cross: cannot create a context";
        return false;
    }
    std::unique_ptr<spvc_context_s, ContextDeleter> ctx(raw);
    spvc_parsed_ir ir = nullptr;
    spvc_compiler compiler = nullptr;
    spvc_set active = nullptr;
    spvc_resources resources = nullptr;
    if (spvc_context_parse_spirv(raw, spirv.data(), spirv.size(), &ir) != SPVC_SUCCESS ||
        spvc_context_create_compiler(raw, SPVC_BACKEND_NONE, ir, SPVC_CAPTURE_MODE_TAKE_OWNERSHIP, &compiler) !=
            SPVC_SUCCESS ||
        spvc_compiler_get_active_interface_variables(compiler, &active) != SPVC_SUCCESS ||
        spvc_compiler_create_shader_resources_for_active_variables(compiler, &resources, active) != SPVC_SUCCESS) {
        error = std::string("SPIRV-Cross: ") + spvc_context_get_last_error_string(raw);
        return false;
    }
    struct Kind {
        spvc_resource_type resource;
        VkDescriptorType type, texelType; // texelType: for an image of dimension Buffer
    };
    const Kind kinds[] = {
        {SPVC_RESOURCE_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER},
        {SPVC_RESOURCE_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
        {SPVC_RESOURCE_TYPE_SAMPLED_IMAGE, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
         VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER},
        {SPVC_RESOURCE_TYPE_SEPARATE_IMAGE, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER},
        {SPVC_RESOURCE_TYPE_SEPARATE_SAMPLERS, VK_DESCRIPTOR_TYPE_SAMPLER, VK_DESCRIPTOR_TYPE_SAMPLER},
        {SPVC_RESOURCE_TYPE_STORAGE_IMAGE, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER},
        {SPVC_RESOURCE_TYPE_SUBPASS_INPUT, VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT, VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT},
    };
    for (const Kind& k : kinds) {
        const spvc_reflected_resource* list = nullptr;
        size_t n = 0;
        if (spvc_resources_get_resource_list_for_type(resources, k.resource, &list, &n) != SPVC_SUCCESS) continue;
        for (size_t i = 0; i < n; ++i) {
            ShaderBinding b;
            b.set = spvc_compiler_get_decoration(compiler, list[i].id, SpvDecorationDescriptorSet);
            b.binding = spvc_compiler_get_decoration(compiler, list[i].id, SpvDecorationBinding);
            b.name = list[i].name ? list[i].name : "";
            spvc_type type = spvc_compiler_get_type_handle(compiler, list[i].type_id);
            const bool image = k.resource == SPVC_RESOURCE_TYPE_SAMPLED_IMAGE ||
                               k.resource == SPVC_RESOURCE_TYPE_SEPARATE_IMAGE ||
                               k.resource == SPVC_RESOURCE_TYPE_STORAGE_IMAGE;
            const spvc_type base = spvc_compiler_get_type_handle(compiler, list[i].base_type_id);
            const bool texel = image && spvc_type_get_image_dimension(base) == SpvDimBuffer;
            b.type = texel ? k.texelType : k.type;
            for (unsigned d = 0; d < spvc_type_get_num_array_dimensions(type); ++d)
                b.count *= spvc_type_array_dimension_is_literal(type, d) ? spvc_type_get_array_dimension(type, d) : 0u;
            out.push_back(b);
        }
    }
    return true;
}

std::string layoutMismatch(const std::vector<ShaderBinding>& used, VkShaderStageFlagBits stage,
                           const std::vector<VkDescriptorSetLayoutBinding>& layout) {
    for (const ShaderBinding& u : used) {
        if (u.set != 0) continue;
        const std::string what = "binding " + std::to_string(u.binding) + " (`" + u.name + "`)";
        const VkDescriptorSetLayoutBinding* l = nullptr;
        for (const VkDescriptorSetLayoutBinding& b : layout)
            if (b.binding == u.binding) l = &b;
        if (!l) return "the " + std::string(stageName(stage)) + " shader uses " + what + ", a " + typeName(u.type) +
                       ", which the pipeline's layout does not have";
        if (!serves(l->descriptorType, u.type))
            return "the " + std::string(stageName(stage)) + " shader uses " + what + " as a " + typeName(u.type) +
                   ", and the pipeline's layout has a " + typeName(l->descriptorType) + " there";
        if (!(l->stageFlags & stage))
            return "the " + std::string(stageName(stage)) + " shader uses " + what +
                   ", which the pipeline's layout does not show to that stage";
        if (u.count > l->descriptorCount)
            return "the " + std::string(stageName(stage)) + " shader uses " + what + " as an array of " +
                   std::to_string(u.count) + ", and the pipeline's layout holds " + std::to_string(l->descriptorCount);
    }
    return {};
}

} // namespace fl::gpu
