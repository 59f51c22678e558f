#pragma once
// A copy of the HDR target taken among the passes drawn over the scene: put first, it holds the scene without
// the lens flare of the same frame (a capture's "scene" layer from the frame that draws the beauty, instead of
// drawing the frame again). One host-visible buffer, grown to the frame; read once the frame has completed.

#include "gpu/resources.h"
#include "render/renderer.h"

#include <vector>

namespace fl::render {

class HdrSnapshot {
public:
    void init(const gpu::Context& ctx) { ctx_ = &ctx; }
    void destroy();

    // The pass that records the copy (its buffer made or grown here, between frames).
    HdrPass pass();
    // Waits for the device, then the last copy as RGBA float, top row first.
    std::vector<float> pixels();

private:
    const gpu::Context* ctx_ = nullptr;
    gpu::Buffer buffer_;
    VkExtent2D extent_{};
};

} // namespace fl::render
