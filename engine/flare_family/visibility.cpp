#include "flare_family/visibility.h"

#include "gpu/barriers.h"
#include "gpu/vk_check.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace fl::flare_family {

void LightVisibility::init(const gpu::Context& ctx) {
    ctx_ = &ctx;
    for (uint32_t i = 0; i < kSlots; ++i) {
        sources_[i] = gpu::createBuffer(ctx, sizeof(gpu::GpuFlareSource) * FL_VIS_MAX_SOURCES,
                                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryKind::HostVisible);
        visibility_[i] = gpu::createBuffer(ctx, sizeof(uint32_t) * FL_VIS_MAX_SOURCES,
                                           VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                           gpu::MemoryKind::HostVisible);
        std::memset(visibility_[i].mapped, 0, sizeof(uint32_t) * FL_VIS_MAX_SOURCES);
        VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
        qi.queryType = VK_QUERY_TYPE_OCCLUSION;
        qi.queryCount = FL_VIS_MAX_SOURCES;
        VK_CHECK(vkCreateQueryPool(ctx.device, &qi, nullptr, &queries_[i]));
    }
    gpu::GraphicsPipelineDesc d;
    d.vertexShader = "screen_ghost_visibility.vert";
    d.fragmentShader = "screen_ghost_visibility.frag";
    d.depthFormat = render::Renderer::kDepthFormat;
    d.depthTest = true;
    d.depthWrite = false;
    d.pushConstantBytes = 16;
    d.bindings = {gpu::binding(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT)};
    std::string error;
    if (!gpu::createGraphicsPipeline(ctx, d, probe_, error)) throw std::runtime_error(error);
}

void LightVisibility::destroy() {
    if (!ctx_) return;
    for (uint32_t i = 0; i < kSlots; ++i) {
        gpu::destroyBuffer(*ctx_, sources_[i]);
        gpu::destroyBuffer(*ctx_, visibility_[i]);
        vkDestroyQueryPool(ctx_->device, queries_[i], nullptr);
    }
    gpu::destroyPipeline(*ctx_, probe_);
    ctx_ = nullptr;
}

void LightVisibility::record(VkCommandBuffer cmd, const render::HdrPassInfo& info, const FlareFamilyFrame& frame) {
    slot_ = (slot_ + 1) % kSlots;
    count_ = uint32_t(std::min<size_t>(frame.sources.size(), FL_VIS_MAX_SOURCES));
    auto* out = static_cast<gpu::GpuFlareSource*>(sources_[slot_].mapped);
    const glm::dvec2 px(2.0 / info.extent.width, 2.0 / info.extent.height);
    for (uint32_t i = 0; i < count_; ++i) {
        const FlareSource& s = frame.sources[i];
        // Snap the probe's centre to a pixel corner so that an unoccluded probe covers exactly
        // kProbeSamples pixel centres.
        const glm::dvec2 snapped = glm::round((s.ndc + 1.0) / px) * px - 1.0;
        const bool forced = s.inFront && (s.visibilityKnown || (!s.onScreen && frame.offscreenLights));
        out[i].ndcDepth = glm::vec4(glm::vec2(snapped), float(std::min(1.0, s.depth * 1.001)), s.inFront ? 1.0f : 0.0f);
        out[i].irradiance = glm::vec4(glm::vec3(s.irradianceRgb), forced ? 1.0f : 0.0f);
    }
    vkCmdResetQueryPool(cmd, queries_[slot_], 0, FL_VIS_MAX_SOURCES);
    if (count_ > 0) {
        VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        depth.imageView = info.depthView;
        depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
        depth.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
        depth.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
        ri.renderArea = {{0, 0}, info.extent};
        ri.layerCount = 1;
        ri.pDepthAttachment = &depth;
        // The scene pass's depth writes must land before the probes test against them.
        gpu::memoryBarrier(cmd, gpu::MemoryUse::DepthWrite, gpu::MemoryUse::DepthWrite);
        vkCmdBeginRendering(cmd, &ri);
        VkViewport vp{0, 0, float(info.extent.width), float(info.extent.height), 0.0f, 1.0f};
        VkRect2D sc{{0, 0}, info.extent};
        vkCmdSetViewport(cmd, 0, 1, &vp);
        vkCmdSetScissor(cmd, 0, 1, &sc);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, probe_.pipeline);
        VkDescriptorBufferInfo bi{sources_[slot_].buffer, 0, VK_WHOLE_SIZE};
        gpu::pushDescriptors(*ctx_, cmd, probe_, {gpu::writeBuffer(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &bi)});
        const glm::vec4 push(float(px.x), float(px.y), 0.0f, 0.0f);
        vkCmdPushConstants(cmd, probe_.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push), &push);
        for (uint32_t i = 0; i < count_; ++i) {
            vkCmdBeginQuery(cmd, queries_[slot_], i, 0);
            vkCmdDraw(cmd, 6, 1, 0, i);
            vkCmdEndQuery(cmd, queries_[slot_], i);
        }
        vkCmdEndRendering(cmd);
    }
    if (count_ > 0)
        vkCmdCopyQueryPoolResults(cmd, queries_[slot_], 0, count_, visibility_[slot_].buffer, 0, sizeof(uint32_t),
                                  VK_QUERY_RESULT_WAIT_BIT);
    gpu::memoryBarrier(cmd, gpu::MemoryUse::TransferWrite,
                       gpu::MemoryUse::VertexRead | gpu::MemoryUse::FragmentRead | gpu::MemoryUse::HostRead);
}

std::vector<uint32_t> LightVisibility::readVisibility() const {
    const auto* v = static_cast<const uint32_t*>(visibility_[slot_].mapped);
    return std::vector<uint32_t>(v, v + count_);
}

} // namespace fl::flare_family
