#pragma once
// Ghosts drawn at a reduced resolution, then added to the HDR target with bilinear upsampling. Ghosts are
// defocused images of the aperture, so most of their area is smooth; on a CPU rasteriser (lavapipe) the
// raster pass costs in proportion to the pixels the ghosts cover, so a divisor of 4 cuts it about 16 times.
// The sharp edges of small ghosts soften by up to the divisor in pixels: `--flare-resolution 1` draws at
// full resolution.

#include "flare/flare_renderer.h"
#include "render/renderer.h"

namespace fl::flare {

class FlareComposite {
public:
    // divisor 1: draw straight into the HDR target (no intermediate image).
    void init(const gpu::Context& ctx, int divisor);
    void destroy();
    int divisor() const { return divisor_; }
    // Draws `flare` for this frame into the HDR target of `info`.
    void record(VkCommandBuffer cmd, const render::HdrPassInfo& info, FlareRenderer& flare, FlareFrameInput input,
                gpu::GpuTimer& timer);

private:
    void ensureImage(VkExtent2D extent);
    const gpu::Context* ctx_ = nullptr;
    int divisor_ = 1;
    gpu::Image image_;
    VkSampler sampler_ = VK_NULL_HANDLE;
    gpu::Pipeline composite_;
};

} // namespace fl::flare
