// A flat-shaded triangle on a cleared RGBA16F target, read back: the pixels inside must hold exactly the
// triangle's colour and the ones outside exactly the clear colour (both chosen exactly representable in FP16).
#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "support/gpu_test.h"

#include <Imath/half.h>
#include <glm/glm.hpp>

namespace fl::test {
namespace {

struct FlatPush {
    glm::vec4 corners[3];
    glm::vec4 color;
};

class TriangleTest : public GpuTest {};

TEST_F(TriangleTest, PixelsInsideAndOutsideMatchTheirColours) {
    const VkExtent2D extent{64, 48};
    const VkFormat format = VK_FORMAT_R16G16B16A16_SFLOAT;
    gpu::Image target = gpu::createImage2D(ctx, extent, format,
                                           VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    gpu::GraphicsPipelineDesc desc;
    desc.vertexShader = "test_flat.vert";
    desc.fragmentShader = "test_flat.frag";
    desc.colorFormats = {format};
    desc.pushConstantBytes = sizeof(FlatPush);
    gpu::Pipeline pipeline;
    std::string error;
    ASSERT_TRUE(gpu::createGraphicsPipeline(ctx, desc, pipeline, error)) << error;

    // Lower-left half of the viewport: corners in clip space (Vulkan: y down).
    FlatPush push{{{-1, -1, 0, 1}, {-1, 1, 0, 1}, {1, 1, 0, 1}}, {1.0f, 0.5f, 0.25f, 1.0f}};
    const float clear[4] = {0.125f, 0.25f, 0.75f, 1.0f};
    gpu::submitNow(ctx, [&](VkCommandBuffer cmd) {
        gpu::transitionImage(cmd, target.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
        VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        color.imageView = target.view;
        color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        for (int i = 0; i < 4; ++i)
            color.clearValue.color.float32[i] = clear[i];
        VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
        info.renderArea = {{0, 0}, extent};
        info.layerCount = 1;
        info.colorAttachmentCount = 1;
        info.pColorAttachments = &color;
        vkCmdBeginRendering(cmd, &info);
        VkViewport viewport{0, 0, float(extent.width), float(extent.height), 0, 1};
        VkRect2D scissor{{0, 0}, extent};
        vkCmdSetViewport(cmd, 0, 1, &viewport);
        vkCmdSetScissor(cmd, 0, 1, &scissor);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.pipeline);
        vkCmdPushConstants(cmd, pipeline.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                           sizeof(push), &push);
        vkCmdDraw(cmd, 3, 1, 0, 0);
        vkCmdEndRendering(cmd);
        gpu::transitionImage(cmd, target.image, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                             VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    });
    std::vector<uint8_t> bytes =
        gpu::readbackImage(ctx, target.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, extent, 8);
    auto pixel = [&](uint32_t x, uint32_t y, int c) {
        const uint16_t* h = reinterpret_cast<const uint16_t*>(bytes.data()) + (size_t(y) * extent.width + x) * 4;
        Imath::half v;
        v.setBits(h[c]);
        return float(v);
    };
    // The triangle covers pixels whose centre (x+0.5, y+0.5) satisfies x/W <= y/H (below the diagonal from
    // top-left to bottom-right). Check every pixel at least one pixel away from the diagonal.
    int inside = 0, outside = 0;
    for (uint32_t y = 0; y < extent.height; ++y)
        for (uint32_t x = 0; x < extent.width; ++x) {
            double u = (x + 0.5) / extent.width, v = (y + 0.5) / extent.height;
            if (std::abs(u - v) < 2.0 / extent.height)
                continue;
            bool in = u < v;
            for (int c = 0; c < 4; ++c) {
                float expected = in ? push.color[c] : clear[c];
                ASSERT_EQ(pixel(x, y, c), expected) << "pixel " << x << "," << y << " channel " << c;
            }
            (in ? inside : outside)++;
        }
    EXPECT_GT(inside, 1000);
    EXPECT_GT(outside, 1000);
    gpu::destroyPipeline(ctx, pipeline);
    gpu::destroyImage(ctx, target);
}

} // namespace
} // namespace fl::test
