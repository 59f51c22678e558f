// The whole-frame diffraction pass (engine/flare_family/diffraction.h), shared by C++ and GLSL.
#ifndef FLARELAB_DIFFRACTION_SHARED_H
#define FLARELAB_DIFFRACTION_SHARED_H
#include "shared.h"
#ifdef __cplusplus
namespace fl::gpu {
#endif

// The kernel's core, (2 R + 1)^2 pixels around the source, is applied by direct convolution in float: it
// holds nearly all of a point's energy (the Airy core is far below a pixel), and a float FFT's error
// (~1e-7 of the largest value) would otherwise swamp the faint tails. The FFT carries the rest.
#define FL_DIFFRACTION_CORE_RADIUS 2
#define FL_DIFFRACTION_CORE_TAPS ((2 * FL_DIFFRACTION_CORE_RADIUS + 1) * (2 * FL_DIFFRACTION_CORE_RADIUS + 1))

// The far tails' level: s x s pixel blocks, and the width of the window's fall from near to far (pixels).
#define FL_DIFFRACTION_FAR_SCALE 4
#define FL_DIFFRACTION_TAPER_PX 32

struct GpuDiffractionPush {
    uvec4 size; // xy: the frame (pixels), zw: the grid of the level a dispatch works on
    uvec4 far;  // xy: the frame's blocks on the coarse level, zw: the coarse grid (0, 0: one level)
};
FL_CHECK_SIZE(GpuDiffractionPush, 32);

#ifdef __cplusplus
} // namespace fl::gpu
#else
// A value that cannot be spread over the whole frame by the FFT: NaN or infinity reads as black.
vec3 diffractionFinite(vec3 c) {
    return vec3(isnan(c.r) || isinf(c.r) ? 0.0 : c.r, isnan(c.g) || isinf(c.g) ? 0.0 : c.g,
                isnan(c.b) || isinf(c.b) ? 0.0 : c.b);
}
#endif
#endif
