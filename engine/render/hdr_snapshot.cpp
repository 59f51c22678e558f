#include "render/hdr_snapshot.h"

#include <Imath/half.h>

#include <cstring>

namespace fl::render {

std::vector<float> hdrPixelsFromHalves(const uint16_t* halves, size_t count) {
    std::vector<float> pixels(count);
    for (size_t i = 0; i < count; ++i) {
        Imath::half h;
        h.setBits(halves[i]);
        pixels[i] = float(h);
    }
    return pixels;
}

void HdrSnapshot::destroy() {
    if (ctx_) gpu::destroyBuffer(*ctx_, buffer_);
    buffer_ = {};
    taken_ = false;
}

HdrPass HdrSnapshot::pass() {
    return [this](VkCommandBuffer cmd, const HdrPassInfo& info, gpu::GpuTimer&) {
        const VkDeviceSize bytes = VkDeviceSize(info.extent.width) * info.extent.height * 8;
        if (buffer_.size < bytes) { // between frames: the last one has completed (each is waited for)
            gpu::destroyBuffer(*ctx_, buffer_);
            buffer_ = gpu::createBuffer(*ctx_, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryKind::HostVisible);
        }
        extent_ = info.extent;
        gpu::transitionImage(cmd, info.hdrImage, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                             VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {info.extent.width, info.extent.height, 1};
        vkCmdCopyImageToBuffer(cmd, info.hdrImage, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buffer_.buffer, 1, &region);
        gpu::transitionImage(cmd, info.hdrImage, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                             VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
        taken_ = true;
    };
}

std::vector<float> HdrSnapshot::pixels() {
    vkQueueWaitIdle(ctx_->queue);
    taken_ = false;
    const size_t count = size_t(extent_.width) * extent_.height * 4;
    return hdrPixelsFromHalves(static_cast<const uint16_t*>(buffer_.mapped), count);
}

} // namespace fl::render
