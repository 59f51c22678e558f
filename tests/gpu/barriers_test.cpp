// gpu::memoryBarrierInfo without a device: each producer and consumer gives the stage and access the
// Vulkan specification's synchronization chapter asks for; the indirect argument read is never forgotten.
#include "gpu/barriers.h"

#include <gtest/gtest.h>

namespace fl::gpu {
namespace {

using Use = MemoryUse;

TEST(Barriers, ComputeWriteToIndirectReadWaitsAtTheIndirectStage) {
    const VkMemoryBarrier2 b = memoryBarrierInfo(Use::ComputeWrite, Use::IndirectRead | Use::ComputeRead);
    EXPECT_EQ(b.srcStageMask, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
    EXPECT_EQ(b.srcAccessMask, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    EXPECT_NE(b.dstStageMask & VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT, 0u);
    EXPECT_NE(b.dstAccessMask & VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT, 0u);
    EXPECT_NE(b.dstStageMask & VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, 0u);
    EXPECT_NE(b.dstAccessMask & VK_ACCESS_2_SHADER_STORAGE_READ_BIT, 0u);
    EXPECT_NE(b.dstAccessMask & VK_ACCESS_2_UNIFORM_READ_BIT, 0u); // the flare's counters are read as a uniform too
}

TEST(Barriers, ComputeWriteToGraphicsReads) {
    const VkMemoryBarrier2 b = memoryBarrierInfo(Use::ComputeWrite, Use::VertexRead | Use::FragmentRead);
    EXPECT_EQ(b.dstStageMask, VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT);
    EXPECT_NE(b.dstAccessMask & VK_ACCESS_2_SHADER_STORAGE_READ_BIT, 0u);
    EXPECT_EQ(b.dstAccessMask & VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, 0u);
}

TEST(Barriers, TransferToShaderAndShaderToHost) {
    const VkMemoryBarrier2 t = memoryBarrierInfo(Use::TransferWrite, kAnyShaderRead);
    EXPECT_EQ(t.srcStageMask, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT);
    EXPECT_EQ(t.srcAccessMask, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    EXPECT_EQ(t.dstStageMask, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT |
                                  VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT);
    const VkMemoryBarrier2 h = memoryBarrierInfo(Use::ComputeWrite, Use::HostRead);
    EXPECT_EQ(h.dstStageMask, VK_PIPELINE_STAGE_2_HOST_BIT);
    EXPECT_EQ(h.dstAccessMask, VK_ACCESS_2_HOST_READ_BIT);
}

TEST(Barriers, AReadBeforeAWriteIsAnExecutionDependencyOnly) {
    // Write-after-read: the reads must finish, but nothing they did needs to be made available.
    const VkMemoryBarrier2 b = memoryBarrierInfo(Use::FragmentRead | Use::IndirectRead, Use::ComputeWrite);
    EXPECT_EQ(b.srcStageMask, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT);
    EXPECT_EQ(b.srcAccessMask, 0u);
    // A shader that writes reads what it writes (atomics): both accesses wait.
    EXPECT_EQ(b.dstAccessMask, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
}

TEST(Barriers, AttachmentReadsAreNotMadeAvailable) {
    const VkMemoryBarrier2 b = memoryBarrierInfo(Use::ColorWrite | Use::DepthWrite, Use::FragmentRead);
    EXPECT_EQ(b.srcAccessMask, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
}

} // namespace
} // namespace fl::gpu
