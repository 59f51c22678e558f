#pragma once
// A copy of the HDR target taken among the passes drawn over the scene: put first, it holds the scene without
// the lens flare of the same frame (a capture's "scene" layer from the frame that draws the beauty, instead of
// drawing the frame again). One host-visible buffer, grown to the frame; read once the frame has completed.

#include "gpu/resources.h"
#include "render/renderer.h"

#include <cstdint>
#include <vector>

namespace fl::render {

// RGBA half floats (the HDR target's texels) as floats.
std::vector<float> hdrPixelsFromHalves(const uint16_t* halves, size_t count);

class HdrSnapshot {
public:
    void init(const gpu::Context& ctx) { ctx_ = &ctx; }
    void destroy();

    // The pass that records the copy (its buffer made or grown here, between frames).
    HdrPass pass();
    // Whether a pass has recorded a copy since the last pixels().
    bool taken() const { return taken_; }
    // Waits for the device, then the copy as RGBA float, top row first.
    std::vector<float> pixels();

private:
    const gpu::Context* ctx_ = nullptr;
    gpu::Buffer buffer_;
    VkExtent2D extent_{};
    bool taken_ = false;
};

} // namespace fl::render
