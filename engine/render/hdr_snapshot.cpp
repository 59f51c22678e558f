#include "render/hdr_snapshot.h"

namespace fl::render {

void HdrSnapshot::destroy() {
    if (ctx_) gpu::destroyBuffer(*ctx_, buffer_);
}

HdrPass HdrSnapshot::pass() {
    return [this](VkCommandBuffer cmd, const HdrPassInfo& info, gpu::GpuTimer&) {
        const VkDeviceSize bytes = VkDeviceSize(info.extent.width) * info.extent.height * 8;
        if (buffer_.size < bytes) { // between frames: the last one has completed (each is waited for)
            gpu::destroyBuffer(*ctx_, buffer_);
            buffer_ = gpu::createBuffer(*ctx_, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryKind::HostVisible);
        }
        extent_ = info.extent;
        gpu::recordImageToBuffer(cmd, info.hdrImage, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, info.extent, buffer_.buffer);
    };
}

std::vector<float> HdrSnapshot::pixels() {
    vkQueueWaitIdle(ctx_->queue);
    return hdrPixelsFromHalves(static_cast<const uint16_t*>(buffer_.mapped), size_t(extent_.width) * extent_.height * 4);
}

} // namespace fl::render
