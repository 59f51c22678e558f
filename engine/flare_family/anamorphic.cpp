#include "flare_family/anamorphic.h"

#include "flare_family/starburst.h"
#include "gpu/vk_check.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace fl::flare_family {

namespace {
struct PrefilterPush {
    int32_t w, h, down;
    float threshold;
};
struct BlurPush {
    int32_t w, h;
    float dx, dy;
    int32_t taps;
    float falloffSteps;
};
} // namespace

bool defaultAnamorphic(const optics::Lens& lens) {
    std::string name = lens.name;
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return name.find("anamorphic") != std::string::npos;
}

void AnamorphicPass::init(const gpu::Context& ctx, const AnamorphicSettings& settings) {
    ctx_ = &ctx;
    settings_ = settings;
    std::string error;
    const auto cs = VK_SHADER_STAGE_COMPUTE_BIT;
    const std::vector<VkDescriptorSetLayoutBinding> b = {
        gpu::binding(0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, cs),
        gpu::binding(1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, cs)};
    gpu::GraphicsPipelineDesc d;
    d.vertexShader = "fullscreen.vert";
    d.fragmentShader = "anamorphic_composite.frag";
    d.colorFormats = {render::Renderer::kHdrFormat};
    d.blend = gpu::BlendMode::Additive;
    d.pushConstantBytes = 16;
    d.bindings = {gpu::binding(0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT)};
    if (!gpu::createComputePipeline(ctx, "anamorphic_prefilter.comp", b, sizeof(PrefilterPush), prefilter_, error) ||
        !gpu::createComputePipeline(ctx, "anamorphic_blur.comp", b, sizeof(BlurPush), blur_, error) ||
        !gpu::createGraphicsPipeline(ctx, d, composite_, error))
        throw std::runtime_error(error);
    VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    si.magFilter = si.minFilter = VK_FILTER_LINEAR;
    si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER;
    si.borderColor = VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK;
    VK_CHECK(vkCreateSampler(ctx.device, &si, nullptr, &sampler_));
}

void AnamorphicPass::destroy() {
    if (!ctx_) return;
    gpu::destroyImage(*ctx_, highlights_);
    gpu::destroyImage(*ctx_, streak_);
    vkDestroySampler(ctx_->device, sampler_, nullptr);
    gpu::destroyPipeline(*ctx_, prefilter_);
    gpu::destroyPipeline(*ctx_, blur_);
    gpu::destroyPipeline(*ctx_, composite_);
    ctx_ = nullptr;
}

void AnamorphicPass::ensureImages(VkExtent2D extent) {
    const uint32_t d = uint32_t(std::max(1, settings_.downsample));
    const VkExtent2D small{std::max(1u, (extent.width + d - 1) / d), std::max(1u, (extent.height + d - 1) / d)};
    if (highlights_.image && small.width == extent_.width && small.height == extent_.height) return;
    if (highlights_.image) {
        VK_CHECK(vkDeviceWaitIdle(ctx_->device));
        gpu::destroyImage(*ctx_, highlights_);
        gpu::destroyImage(*ctx_, streak_);
    }
    const VkImageUsageFlags usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
    highlights_ = gpu::createImage2D(*ctx_, small, VK_FORMAT_R32G32B32A32_SFLOAT, usage);
    streak_ = gpu::createImage2D(*ctx_, small, VK_FORMAT_R32G32B32A32_SFLOAT, usage);
    extent_ = small;
}

void AnamorphicPass::record(VkCommandBuffer cmd, const render::HdrPassInfo& info, gpu::GpuTimer& timer,
                            bool alone) {
    timer.begin(cmd, "anamorphic");
    ensureImages(info.extent);
    const gpu::Context& ctx = *ctx_;
    const uint32_t gx = (extent_.width + 7) / 8, gy = (extent_.height + 7) / 8;
    gpu::transitionImage(cmd, info.hdrImage, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                         VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    gpu::transitionImage(cmd, highlights_.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
    gpu::transitionImage(cmd, streak_.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
    {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, prefilter_.pipeline);
        VkDescriptorImageInfo src{sampler_, info.hdrView, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
        VkDescriptorImageInfo dst{VK_NULL_HANDLE, highlights_.view, VK_IMAGE_LAYOUT_GENERAL};
        gpu::pushDescriptors(ctx, cmd, prefilter_, {gpu::writeImage(0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &src),
                                                    gpu::writeImage(1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, &dst)});
        const PrefilterPush p{int32_t(extent_.width), int32_t(extent_.height), std::max(1, settings_.downsample),
                              float(settings_.threshold)};
        vkCmdPushConstants(cmd, prefilter_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(p), &p);
        vkCmdDispatch(cmd, gx, gy, 1);
    }
    gpu::transitionImage(cmd, highlights_.image, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, blur_.pipeline);
        VkDescriptorImageInfo src{sampler_, highlights_.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
        VkDescriptorImageInfo dst{VK_NULL_HANDLE, streak_.view, VK_IMAGE_LAYOUT_GENERAL};
        gpu::pushDescriptors(ctx, cmd, blur_, {gpu::writeImage(0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &src),
                                               gpu::writeImage(1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, &dst)});
        // Falloff in low-resolution texels; taps one texel apart each side out to 4 falloff lengths (a stride
        // above one texel draws a small highlight as a comb of copies), at least 64, at most 1024.
        const double falloff = settings_.lengthFraction * settings_.squeeze * extent_.width;
        const int taps = std::clamp(int(std::ceil(4.0 * falloff)), 64, 1024);
        const double stride = std::max(1.0, 4.0 * falloff / taps);
        const double a = settings_.angleDeg * std::numbers::pi / 180.0;
        const BlurPush p{int32_t(extent_.width), int32_t(extent_.height), float(std::cos(a) * stride),
                         float(-std::sin(a) * stride), taps, float(std::max(1e-3, falloff / stride))};
        vkCmdPushConstants(cmd, blur_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(p), &p);
        vkCmdDispatch(cmd, gx, gy, 1);
    }
    gpu::transitionImage(cmd, streak_.image, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    gpu::transitionImage(cmd, info.hdrImage, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                         VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    gpu::beginColorRendering(cmd, info.hdrView, info.extent, alone ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_LOAD);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, composite_.pipeline);
    VkDescriptorImageInfo s{sampler_, streak_.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    gpu::pushDescriptors(ctx, cmd, composite_, {gpu::writeImage(0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &s)});
    const glm::vec4 scale(glm::vec3(settings_.tint * settings_.energyFraction), 0.0f);
    vkCmdPushConstants(cmd, composite_.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                       sizeof(scale), &scale);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    vkCmdEndRendering(cmd);
    timer.end(cmd);
}

} // namespace fl::flare_family
