#pragma once
// Memory barriers said as producer and consumer: what the commands before the barrier did to memory, and what
// the commands after it will do. Each use names its pipeline stage and its access, so a pass cannot name the
// compute stage and forget that the next command reads the same buffer as indirect arguments (a real GPU reads
// those before the shader stages: a stale dispatch size). lavapipe runs commands in order and forgives a
// missing stage; the synchronization validation does not (docs/GPU.md).

#include <vulkan/vulkan.h>

#include <cstdint>

namespace fl::gpu {

enum class MemoryUse : uint32_t {
    ComputeRead = 1u << 0,   // storage and uniform buffers, sampled and storage images, in a compute shader
    ComputeWrite = 1u << 1,  // storage buffers and images written (atomics too) by a compute shader
    IndirectRead = 1u << 2,  // vkCmdDispatchIndirect / vkCmdDrawIndirect arguments
    VertexRead = 1u << 3,    // storage and uniform buffers read by a vertex shader
    FragmentRead = 1u << 4,  // storage and uniform buffers, sampled and storage images, in a fragment shader
    ColorWrite = 1u << 5,    // colour attachments (blending reads them too)
    DepthWrite = 1u << 6,    // depth attachments (the depth test reads them too)
    TransferRead = 1u << 7,  // copy sources
    TransferWrite = 1u << 8, // copy destinations, vkCmdFillBuffer, vkCmdUpdateBuffer
    HostRead = 1u << 9,      // mapped memory read by the CPU after a fence
};

struct MemoryUses {
    uint32_t bits = 0;
    constexpr MemoryUses() = default;
    constexpr MemoryUses(MemoryUse u) : bits(uint32_t(u)) {}
    constexpr bool has(MemoryUse u) const { return (bits & uint32_t(u)) != 0; }
};
constexpr MemoryUses operator|(MemoryUses a, MemoryUses b) {
    MemoryUses m;
    m.bits = a.bits | b.bits;
    return m;
}
constexpr MemoryUses operator|(MemoryUse a, MemoryUse b) {
    return MemoryUses(a) | MemoryUses(b);
}

// Every shader stage's reads of buffers and images: the flare's uniform and storage buffers feed compute,
// vertex and fragment shaders alike.
constexpr MemoryUses kAnyShaderRead = MemoryUse::ComputeRead | MemoryUse::VertexRead | MemoryUse::FragmentRead;

// The barrier's stages and accesses, without a device (unit-tested). The producer's reads give only an
// execution dependency (write-after-read needs no access made visible); its writes are made available, and
// visible to every consumer's stage and access.
VkMemoryBarrier2 memoryBarrierInfo(MemoryUses producer, MemoryUses consumer);

// Records that barrier.
void memoryBarrier(VkCommandBuffer cmd, MemoryUses producer, MemoryUses consumer);

} // namespace fl::gpu
