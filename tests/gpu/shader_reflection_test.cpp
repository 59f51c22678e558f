// The descriptor bindings read from the shaders' SPIR-V (gpu/shader_reflection.h) against the GLSL that declares
// them (flare_common.h: the one layout of the flare's compute passes, written out here as the reference), and a
// pipeline whose layout differs from its shader refused with the binding named.
#include "gpu/pipelines.h"
#include "gpu/shader_reflection.h"
#include "support/gpu_test.h"

#include <map>

namespace fl::test {
namespace {

// flare_common.h's declarations: bindings 0-3 and 14 uniform buffers, 13 the aperture's sampler, the others
// storage buffers.
VkDescriptorType declaredFlareBinding(uint32_t b) {
    if (b <= 3 || b == 14) return VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    if (b == 13) return VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}

std::map<uint32_t, gpu::ShaderBinding> reflect(const std::string& shader) {
    std::vector<gpu::ShaderBinding> used;
    std::vector<uint32_t> words;
    std::string error;
    EXPECT_TRUE(gpu::readSpirv(shader, words, error)) << error;
    EXPECT_TRUE(gpu::reflectShaderBindings(words, used, error)) << shader << ": " << error;
    std::map<uint32_t, gpu::ShaderBinding> byBinding;
    for (const gpu::ShaderBinding& b : used) {
        EXPECT_EQ(b.set, 0u) << shader;
        byBinding[b.binding] = b;
    }
    return byBinding;
}

TEST(ShaderReflection, TheFlareComputeShadersUseTheBindingsTheirGlslDeclares) {
    for (const char* shader : {"flare_trace.comp", "flare_plan.comp", "flare_alloc.comp", "flare_area.comp",
                               "flare_splat.comp"}) {
        const std::map<uint32_t, gpu::ShaderBinding> used = reflect(shader);
        EXPECT_FALSE(used.empty()) << shader;
        for (const auto& [binding, b] : used) {
            EXPECT_LE(binding, 16u) << shader;
            EXPECT_EQ(b.type, declaredFlareBinding(binding)) << shader << " binding " << binding << " " << b.name;
            EXPECT_EQ(b.count, 1u) << shader << " binding " << binding;
        }
    }
    // What each must use: the tracer the lens's surfaces (2), the vertices (8) and the aperture (13); the splat
    // its sums (12); declared but unused bindings are left out (the plan pass does not touch the splat sums).
    const std::map<uint32_t, gpu::ShaderBinding> trace = reflect("flare_trace.comp");
    for (uint32_t b : {2u, 8u, 13u}) EXPECT_TRUE(trace.count(b)) << "flare_trace.comp binding " << b;
    EXPECT_TRUE(reflect("flare_splat.comp").count(12));
    EXPECT_FALSE(reflect("flare_plan.comp").count(12));
}

TEST(ShaderReflection, ALayoutThatDiffersFromTheShaderIsNamed) {
    const std::vector<gpu::ShaderBinding> used = {{0, 4, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, "ReflBuf"},
                                                  {1, 0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, "SharedSet"}};
    const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
    auto layout = [&](VkDescriptorType t, VkShaderStageFlags stages, uint32_t count = 1) {
        return std::vector<VkDescriptorSetLayoutBinding>{{4, t, count, stages, nullptr}};
    };
    EXPECT_EQ(gpu::layoutMismatch(used, VK_SHADER_STAGE_COMPUTE_BIT, layout(VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs)),
              "");
    EXPECT_EQ(gpu::layoutMismatch(used, VK_SHADER_STAGE_COMPUTE_BIT,
                                  layout(VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC, cs)),
              "");
    EXPECT_EQ(gpu::layoutMismatch(used, VK_SHADER_STAGE_COMPUTE_BIT, layout(VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, cs)),
              "the compute shader uses binding 4 (`ReflBuf`) as a storage buffer, and the pipeline's layout has a "
              "uniform buffer there");
    EXPECT_EQ(gpu::layoutMismatch(used, VK_SHADER_STAGE_COMPUTE_BIT, {}),
              "the compute shader uses binding 4 (`ReflBuf`), a storage buffer, which the pipeline's layout does not "
              "have");
    EXPECT_EQ(gpu::layoutMismatch(used, VK_SHADER_STAGE_COMPUTE_BIT,
                                  layout(VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT)),
              "the compute shader uses binding 4 (`ReflBuf`), which the pipeline's layout does not show to that "
              "stage");
    const std::vector<gpu::ShaderBinding> array = {{0, 4, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 3, "Arr"}};
    EXPECT_EQ(gpu::layoutMismatch(array, VK_SHADER_STAGE_COMPUTE_BIT, layout(VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs, 2)),
              "the compute shader uses binding 4 (`Arr`) as an array of 3, and the pipeline's layout holds 2");
}

class ShaderReflectionGpu : public GpuTest {};

// The flare's allocation pass with its counters (binding 7) declared as a uniform buffer: refused before Vulkan
// sees it; with the declared layout it is made.
TEST_F(ShaderReflectionGpu, APipelineWhoseLayoutDiffersFromItsShaderIsRefused) {
    std::vector<VkDescriptorSetLayoutBinding> bindings;
    for (uint32_t i = 0; i < 17; ++i)
        bindings.push_back({i, declaredFlareBinding(i), 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
    gpu::Pipeline p;
    std::string error;
    ASSERT_TRUE(gpu::createComputePipeline(ctx, "flare_alloc.comp", bindings, 16, p, error)) << error;
    gpu::destroyPipeline(ctx, p);
    bindings[7].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    gpu::Pipeline wrong;
    EXPECT_FALSE(gpu::createComputePipeline(ctx, "flare_alloc.comp", bindings, 16, wrong, error));
    EXPECT_EQ(error, "flare_alloc.comp: the compute shader uses binding 7 (`" + reflect("flare_alloc.comp")[7].name +
                         "`) as a storage buffer, and the pipeline's layout has a uniform buffer there");
    EXPECT_EQ(wrong.pipeline, VK_NULL_HANDLE);
}

} // namespace
} // namespace fl::test
