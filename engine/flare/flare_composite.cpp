#include "flare/flare_composite.h"

#include "core/error.h"
#include "gpu/vk_check.h"

#include <stdexcept>

namespace fl::flare {

void FlareComposite::init(const gpu::Context& ctx, int divisor) {
    if (divisor != 1 && divisor != 2 && divisor != 4 && divisor != 8)
        throwUserError("--flare-resolution must be 1, 2, 4 or 8 (a divisor of the frame size), not " +
                       std::to_string(divisor));
    ctx_ = &ctx;
    divisor_ = divisor;
    if (divisor_ == 1)
        return;
    sampler_ = gpu::createClampSampler(ctx, VK_FILTER_LINEAR);
    gpu::GraphicsPipelineDesc desc;
    desc.vertexShader = "fullscreen.vert";
    desc.fragmentShader = "flare_composite.frag";
    desc.colorFormats = {render::Renderer::kHdrFormat};
    desc.blend = gpu::BlendMode::Additive;
    desc.bindings = {gpu::binding(0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT)};
    std::string error;
    if (!gpu::createGraphicsPipeline(ctx, desc, composite_, error))
        throw std::runtime_error(error);
}

void FlareComposite::destroy() {
    if (!ctx_)
        return;
    gpu::destroyPipeline(*ctx_, composite_);
    gpu::destroyImage(*ctx_, image_);
    if (sampler_)
        vkDestroySampler(ctx_->device, sampler_, nullptr);
    sampler_ = VK_NULL_HANDLE;
    ctx_ = nullptr;
}

void FlareComposite::ensureImage(VkExtent2D extent) {
    if (image_.image && image_.extent.width == extent.width && image_.extent.height == extent.height)
        return;
    vkDeviceWaitIdle(ctx_->device);
    gpu::destroyImage(*ctx_, image_);
    image_ = gpu::createImage2D(*ctx_, extent, render::Renderer::kHdrFormat,
                                VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT);
}

void FlareComposite::record(VkCommandBuffer cmd, const render::HdrPassInfo& info, FlareRenderer& flare,
                            FlareFrameInput input, gpu::GpuTimer& timer) {
    if (divisor_ == 1) {
        flare.record(cmd, info.hdrView, info.extent, input, timer);
        return;
    }
    VkExtent2D small{std::max(1u, info.extent.width / uint32_t(divisor_)),
                     std::max(1u, info.extent.height / uint32_t(divisor_))};
    ensureImage(small);
    const bool clearScene = input.clearTarget; // debug views replace the scene
    input.clearTarget = true;                  // the small image holds the flare alone
    gpu::transitionImage(cmd, image_.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    flare.record(cmd, image_.view, small, input, timer);
    gpu::transitionImage(cmd, image_.image, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                         VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    timer.begin(cmd, "flare.composite");
    gpu::beginColorRendering(cmd, info.hdrView, info.extent,
                             clearScene ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_LOAD);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, composite_.pipeline);
    VkDescriptorImageInfo imageInfo{sampler_, image_.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    gpu::pushDescriptors(*ctx_, cmd, composite_, {gpu::writeImage(0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &imageInfo)});
    vkCmdDraw(cmd, 3, 1, 0, 0);
    vkCmdEndRendering(cmd);
    timer.end(cmd);
}

} // namespace fl::flare
