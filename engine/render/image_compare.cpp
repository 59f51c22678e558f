#include "render/image_compare.h"

#include "capture/image_io.h"
#include "core/error.h"
#include "gpu/vk_check.h"
#include "image_compare_shared.h"

#include <cstring>
#include <stdexcept>

namespace fl::render {

const char* compareModeName(CompareMode mode) {
    switch (mode) {
    case CompareMode::SideBySide: return "side-by-side";
    case CompareMode::Wipe: return "wipe";
    case CompareMode::Difference: return "difference";
    default: return "off";
    }
}

CompareMode parseCompareMode(const std::string& text, const std::string& option) {
    for (CompareMode m : {CompareMode::Off, CompareMode::SideBySide, CompareMode::Wipe, CompareMode::Difference})
        if (text == compareModeName(m))
            return m;
    throwUserError(option + ": unknown mode '" + text + "' (off, side-by-side, wipe, difference)");
}

CompareMode nextCompareMode(CompareMode mode) { return CompareMode((int(mode) + 1) % 4); }

void ImageCompare::init(gpu::Context& ctx, VkFormat outputFormat, int width, int height, const std::vector<float>& rgba) {
    ctx_ = &ctx;
    gpu::ImageDesc desc;
    desc.extent = {uint32_t(width), uint32_t(height)};
    desc.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    std::vector<uint8_t> bytes(rgba.size() * sizeof(float));
    std::memcpy(bytes.data(), rgba.data(), bytes.size());
    reference_ = gpu::createTextureWithData(ctx, desc, {bytes}, 16);
    sampler_ = gpu::createClampSampler(ctx, VK_FILTER_NEAREST);
    gpu::GraphicsPipelineDesc p;
    p.vertexShader = "fullscreen.vert";
    p.fragmentShader = "image_compare.frag";
    p.colorFormats = {outputFormat};
    p.pushConstantBytes = sizeof(gpu::ComparePush);
    p.bindings = {gpu::binding(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT),
                  gpu::binding(1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT),
                  gpu::binding(2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT)};
    std::string error;
    if (!gpu::createGraphicsPipeline(ctx, p, pipeline_, error)) {
        destroy();
        throw std::runtime_error("reference comparison: " + error);
    }
}

void ImageCompare::destroy() {
    if (!ctx_)
        return;
    gpu::destroyPipeline(*ctx_, pipeline_);
    if (sampler_)
        vkDestroySampler(ctx_->device, sampler_, nullptr);
    sampler_ = VK_NULL_HANDLE;
    gpu::destroyImage(*ctx_, reference_);
    ctx_ = nullptr;
}

DisplayPass ImageCompare::pass(const CompareSettings* settings) {
    return [this, settings](VkCommandBuffer cmd, const DisplayPassInfo& info) {
        if (settings->mode == CompareMode::Off)
            return;
        gpu::ComparePush push{};
        push.params = glm::vec4(float(int(settings->mode)), float(settings->wipeFraction * info.extent.width),
                                float(settings->errorScale), float(settings->errorFloor));
        push.legendRect = settings->mode == CompareMode::Difference
                              ? glm::vec4(settings->legendX, settings->legendY, settings->legendW, settings->legendH)
                              : glm::vec4(0.0f);
        push.frameSize = glm::vec4(float(info.extent.width), float(info.extent.height), 0.0f, 0.0f);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_.pipeline);
        VkDescriptorBufferInfo frame{info.frameUniform, 0, sizeof(gpu::FrameConstants)};
        VkDescriptorImageInfo hdr{sampler_, info.hdrView, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
        VkDescriptorImageInfo ref{sampler_, reference_.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
        gpu::pushDescriptors(*ctx_, cmd, pipeline_,
                             {gpu::writeBuffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, &frame),
                              gpu::writeImage(1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &hdr),
                              gpu::writeImage(2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &ref)});
        vkCmdPushConstants(cmd, pipeline_.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                           sizeof(push), &push);
        vkCmdDraw(cmd, 3, 1, 0, 0);
    };
}

std::vector<float> readReferenceLayer(const std::string& path, const std::string& layer, int& width, int& height) {
    ExrImage image = readExr(path);
    auto it = image.rgba.find(layer);
    if (it == image.rgba.end()) {
        std::string names;
        for (const std::string& l : image.layers)
            names += (names.empty() ? "" : ", ") + (l.empty() ? std::string("(default)") : l);
        throwUserError(path, 0, "--reference-layer: no layer '" + layer + "' in this file (layers: " + names + ")");
    }
    width = image.width;
    height = image.height;
    return std::move(it->second);
}

} // namespace fl::render
