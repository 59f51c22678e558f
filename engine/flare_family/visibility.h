#pragma once
// Which flare sources the scene hides: one occlusion query per light over a small depth-tested probe at the
// light's image and depth (screen_ghost_visibility.vert), results copied on the GPU into a buffer that the
// sprite passes read in their vertex shaders (no CPU round trip, no stall). Lights behind the camera are
// not probed; lights outside the frame are clipped (0 samples) unless FlareFamilyFrame::offscreenLights.
//
//   LightVisibility vis; vis.init(ctx);
//   per frame, outside any rendering: vis.record(cmd, info, frame);  then bind vis.sourceBuffer() /
//   vis.visibilityBuffer() (uint per source: samples passed; full = kProbeSamples) in the sprite passes.

#include "flare_family/flare_sources.h"
#include "gpu/pipelines.h"
#include "gpu/resources.h"

#include "screen_ghost_shared.h"

#include <array>

namespace fl::flare_family {

class LightVisibility {
public:
    static constexpr uint32_t kProbeSamples = FL_VIS_PROBE_PX * FL_VIS_PROBE_PX;
    void init(const gpu::Context& ctx);
    void destroy();
    // Uploads the frame's sources into the next slot and records the probes (begins and ends its own
    // rendering on the depth attachment, reads it only) and the copy of the results.
    void record(VkCommandBuffer cmd, const render::HdrPassInfo& info, const FlareFamilyFrame& frame);
    const gpu::Buffer& sourceBuffer() const { return sources_[slot_]; }
    const gpu::Buffer& visibilityBuffer() const { return visibility_[slot_]; }
    uint32_t sourceCount() const { return count_; }
    // After the frame completed: samples per source of the last recorded frame (tests).
    std::vector<uint32_t> readVisibility() const;

private:
    static constexpr uint32_t kSlots = 2; // frames in flight
    const gpu::Context* ctx_ = nullptr;
    std::array<gpu::Buffer, kSlots> sources_, visibility_;
    std::array<VkQueryPool, kSlots> queries_{};
    gpu::Pipeline probe_;
    uint32_t slot_ = 0, count_ = 0;
};

} // namespace fl::flare_family
