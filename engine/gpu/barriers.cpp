#include "gpu/barriers.h"

namespace fl::gpu {
namespace {

struct UseScope {
    MemoryUse use;
    VkPipelineStageFlags2 stage;
    VkAccessFlags2 access;
    bool write;
};

constexpr VkAccessFlags2 kShaderReads =
    VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_UNIFORM_READ_BIT | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT;

constexpr UseScope kScopes[] = {
    {MemoryUse::ComputeRead, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, kShaderReads, false},
    {MemoryUse::ComputeWrite, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, true},
    {MemoryUse::IndirectRead, VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT, VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT, false},
    {MemoryUse::VertexRead, VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT, kShaderReads, false},
    {MemoryUse::FragmentRead, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, kShaderReads, false},
    {MemoryUse::FragmentWrite, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, true},
    {MemoryUse::ColorWrite, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
     VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT, true},
    {MemoryUse::DepthWrite, VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
     VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT, true},
    {MemoryUse::TransferRead, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, false},
    {MemoryUse::TransferWrite, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, true},
    {MemoryUse::HostRead, VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT, false},
    {MemoryUse::HostWrite, VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_WRITE_BIT, true},
};

// An attachment's reads (blending, the depth test) are not made available: only its writes.
constexpr VkAccessFlags2 kAttachmentReads =
    VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT;

} // namespace

VkMemoryBarrier2 memoryBarrierInfo(MemoryUses producer, MemoryUses consumer) {
    VkMemoryBarrier2 b{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    for (const UseScope& s : kScopes) {
        if (producer.has(s.use)) {
            b.srcStageMask |= s.stage;
            if (s.write) b.srcAccessMask |= s.access & ~kAttachmentReads;
        }
        if (consumer.has(s.use)) {
            b.dstStageMask |= s.stage;
            b.dstAccessMask |= s.access;
        }
    }
    // A shader that writes also reads what it writes (atomics, read-modify-write): both accesses wait.
    if (consumer.has(MemoryUse::ComputeWrite)) b.dstAccessMask |= VK_ACCESS_2_SHADER_STORAGE_READ_BIT;
    if (consumer.has(MemoryUse::FragmentWrite)) b.dstAccessMask |= VK_ACCESS_2_SHADER_STORAGE_READ_BIT;
    if (b.srcStageMask == 0) b.srcStageMask = VK_PIPELINE_STAGE_2_NONE;
    if (b.dstStageMask == 0) b.dstStageMask = VK_PIPELINE_STAGE_2_NONE;
    return b;
}

void memoryBarrier(VkCommandBuffer cmd, MemoryUses producer, MemoryUses consumer) {
    const VkMemoryBarrier2 b = memoryBarrierInfo(producer, consumer);
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.memoryBarrierCount = 1;
    dep.pMemoryBarriers = &b;
    vkCmdPipelineBarrier2(cmd, &dep);
}

} // namespace fl::gpu
