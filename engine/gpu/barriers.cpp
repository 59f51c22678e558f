#include "gpu/barriers.h"

namespace fl::gpu {
namespace {

// A use's stage, what it writes (made available by a barrier after it) and what it reads (a barrier before it
// makes the earlier writes visible to both: a shader that writes also reads, atomics and read-modify-write).
struct UseScope {
    MemoryUse use;
    VkPipelineStageFlags2 stage;
    VkAccessFlags2 writes, reads;
};

constexpr VkAccessFlags2 kShaderReads =
    VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_UNIFORM_READ_BIT | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT;

constexpr UseScope kScopes[] = {
    {MemoryUse::ComputeRead, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, 0, kShaderReads},
    {MemoryUse::ComputeWrite, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
     VK_ACCESS_2_SHADER_STORAGE_READ_BIT},
    {MemoryUse::IndirectRead, VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT, 0, VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT},
    {MemoryUse::VertexRead, VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT, 0, kShaderReads},
    {MemoryUse::FragmentRead, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, 0, kShaderReads},
    {MemoryUse::ColorWrite, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
     VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT},
    {MemoryUse::DepthWrite, VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
     VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT},
    {MemoryUse::TransferRead, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, 0, VK_ACCESS_2_TRANSFER_READ_BIT},
    {MemoryUse::TransferWrite, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, 0},
    {MemoryUse::HostRead, VK_PIPELINE_STAGE_2_HOST_BIT, 0, VK_ACCESS_2_HOST_READ_BIT},
};

} // namespace

VkMemoryBarrier2 memoryBarrierInfo(MemoryUses producer, MemoryUses consumer) {
    VkMemoryBarrier2 b{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    for (const UseScope& s : kScopes) {
        if (producer.has(s.use)) {
            b.srcStageMask |= s.stage;
            b.srcAccessMask |= s.writes;
        }
        if (consumer.has(s.use)) {
            b.dstStageMask |= s.stage;
            b.dstAccessMask |= s.writes | s.reads;
        }
    }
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
