#pragma once
// Buffers and images with their memory: plain structs with create/destroy. The owner destroys them before
// the Context. Also one-shot command submission and layout transitions.

#include "gpu/context.h"

#include <functional>
#include <vector>

namespace fl::gpu {

struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize size = 0;
    void* mapped = nullptr; // host-visible buffers stay mapped
};

struct Image {
    VkImage image = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkExtent2D extent{};
    VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
};

enum class MemoryKind { DeviceLocal, HostVisible };

uint32_t findMemoryType(const Context& ctx, uint32_t typeBits, VkMemoryPropertyFlags flags);

Buffer createBuffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryKind kind);
void destroyBuffer(const Context& ctx, Buffer& buffer);

Image createImage2D(const Context& ctx, VkExtent2D extent, VkFormat format, VkImageUsageFlags usage);

struct ImageDesc {
    VkExtent2D extent{};
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkImageUsageFlags usage = VK_IMAGE_USAGE_SAMPLED_BIT;
    uint32_t mipLevels = 1;
    uint32_t layers = 1;
    VkImageViewType viewType = VK_IMAGE_VIEW_TYPE_2D;
};
Image createImage(const Context& ctx, const ImageDesc& desc);
// A sampler of one mip level, clamped to the edge, with `filter` both ways (full-screen passes, lookup tables).
VkSampler createClampSampler(const Context& ctx, VkFilter filter);
// A sampled texture filled from host data: levels[m] holds mip m of every layer, tightly packed, layer after
// layer. Leaves the image in SHADER_READ_ONLY_OPTIMAL.
Image createTextureWithData(const Context& ctx, ImageDesc desc, const std::vector<std::vector<uint8_t>>& levels,
                            uint32_t bytesPerTexel);
void destroyImage(const Context& ctx, Image& image);

// Records with `record`, submits on the context's queue and waits for completion.
void submitNow(const Context& ctx, const std::function<void(VkCommandBuffer)>& record);

// A full-subresource layout transition with synchronization2 (conservative stage masks).
void transitionImage(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to,
                     VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT);

// vkCmdBeginRendering on one colour attachment (in COLOR_ATTACHMENT_OPTIMAL) over its whole extent, with the
// viewport and scissor set to it; a clear is to opaque black. End with vkCmdEndRendering.
void beginColorRendering(VkCommandBuffer cmd, VkImageView view, VkExtent2D extent,
                         VkAttachmentLoadOp load = VK_ATTACHMENT_LOAD_OP_LOAD);

// Records a copy of the colour image (in `layout`, and left in it) into `buffer`, tightly packed.
void recordImageToBuffer(VkCommandBuffer cmd, VkImage image, VkImageLayout layout, VkExtent2D extent, VkBuffer buffer);
// Copies a 2D colour image (in `layout`, which it keeps) to host memory, tightly packed.
std::vector<uint8_t> readbackImage(const Context& ctx, VkImage image, VkImageLayout layout, VkExtent2D extent,
                                   uint32_t bytesPerPixel);

// Uploads `bytes` into a device-local buffer through a staging buffer.
Buffer createDeviceBufferWithData(const Context& ctx, const void* bytes, VkDeviceSize size,
                                  VkBufferUsageFlags usage);

} // namespace fl::gpu
