#pragma once
// Anamorphic streaks from the HDR frame: highlights above a luminance threshold, box-downsampled by
// `downsample` (anamorphic_prefilter.comp), blurred in 1D along the streak direction (anamorphic_blur.comp;
// "separable": the along pass, and an optional short across pass for thickness), and added back with
// additive blending at `energyFraction` of the highlights' energy (anamorphic_composite.frag). The blur's
// weights sum to 1 and the box mean and the bilinear upsampling keep energy per area, so the streak holds
// energyFraction of sum(max(L - threshold, 0)) over the frame. Off by default for spherical lenses
// (defaultAnamorphic). The HDR target goes COLOR_ATTACHMENT -> SHADER_READ_ONLY -> COLOR_ATTACHMENT.
//
//   AnamorphicPass a; a.init(ctx, settings);  per frame: a.record(cmd, info, timer);   (scope "anamorphic")

#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "gpu/timestamps.h"
#include "optics/lens.h"
#include "render/renderer.h"

namespace fl::flare_family {

struct AnamorphicSettings {
    double threshold = 5.0;        // pre-exposed luminance (display units) above which light streaks
    double energyFraction = 0.05;  // of the highlights' energy above the threshold
    double angleDeg = 0.0;         // 0: horizontal
    double squeeze = 2.0;          // anamorphic squeeze: the streak's length scales with it
    double lengthFraction = 0.15;  // e-folding length of the streak per unit squeeze, as a fraction of the width
    int downsample = 4;
    glm::dvec3 tint{0.6, 0.8, 1.0}; // blue coating reflection typical of anamorphic streaks (mean ~0.8)
};

// False for every lens here (all spherical); true when the lens's name says "anamorphic".
bool defaultAnamorphic(const optics::Lens& lens);

class AnamorphicPass {
public:
    void init(const gpu::Context& ctx, const AnamorphicSettings& settings);
    void destroy();
    // alone: clear the frame after reading its highlights, so that only the streak remains (its own view).
    void record(VkCommandBuffer cmd, const render::HdrPassInfo& info, gpu::GpuTimer& timer, bool alone = false);
    const AnamorphicSettings& settings() const { return settings_; }

private:
    void ensureImages(VkExtent2D extent);
    const gpu::Context* ctx_ = nullptr;
    AnamorphicSettings settings_;
    gpu::Image highlights_, streak_;
    VkExtent2D extent_{};
    VkSampler sampler_ = VK_NULL_HANDLE;
    gpu::Pipeline prefilter_, blur_, composite_;
};

} // namespace fl::flare_family
