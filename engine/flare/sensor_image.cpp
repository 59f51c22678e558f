#include "flare/sensor_image.h"

#include "core/error.h"

#include <cmath>
#include <cstring>

namespace fl::flare {

SensorImage renderSensorImage(const gpu::Context& ctx, FlareRenderer& renderer, const glm::dvec3& light, int width,
                              int height, int soloGhost, const glm::dvec3& sunScale, double sunDiameterDeg) {
    const optics::Lens& lens = renderer.lens();
    if (renderer.config().targetFormat != VK_FORMAT_R32G32B32A32_SFLOAT)
        throw std::logic_error("renderSensorImage needs a renderer targeting RGBA32F");
    SensorImage out;
    out.width = width;
    out.height = height > 0 ? height : std::max(1, int(std::lround(width * lens.sensorHeightMm / lens.sensorWidthMm)));
    out.pixelWidthMm = lens.sensorWidthMm / out.width;
    out.pixelHeightMm = lens.sensorHeightMm / out.height;
    const VkExtent2D extent{uint32_t(out.width), uint32_t(out.height)};
    gpu::ImageDesc desc;
    desc.extent = extent;
    desc.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    desc.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    gpu::Image image = gpu::createImage(ctx, desc);
    gpu::GpuTimer timer;
    timer.init(ctx);
    FlareFrameInput in;
    in.lightDirection = light;
    in.sunScale = sunScale;
    in.frameWidthMm = lens.sensorWidthMm;
    in.frameHeightMm = lens.sensorHeightMm;
    in.soloGhost = soloGhost;
    in.clearTarget = true;
    in.sunDiameterDeg = sunDiameterDeg;
    gpu::submitNow(ctx, [&](VkCommandBuffer cmd) {
        timer.reset(cmd);
        gpu::transitionImage(cmd, image.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
        renderer.record(cmd, image.view, extent, in, timer);
    });
    const std::vector<uint8_t> bytes =
        gpu::readbackImage(ctx, image.image, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, extent, 16);
    out.rgba.resize(bytes.size() / sizeof(float));
    std::memcpy(out.rgba.data(), bytes.data(), bytes.size());
    for (size_t i = 3; i < out.rgba.size(); i += 4) out.rgba[i] = 1.0f;
    timer.destroy(ctx);
    gpu::destroyImage(ctx, image);
    return out;
}

} // namespace fl::flare
