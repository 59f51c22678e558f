// Structs of the flare family's passes (starburst, screen-space ghosts, visibility), shared by C++ and GLSL.
#ifndef FLARELAB_SCREEN_GHOST_SHARED_H
#define FLARELAB_SCREEN_GHOST_SHARED_H
#include "shared.h"
#ifdef __cplusplus
namespace fl::gpu {
#endif

// Samples of the visibility probe: a square of FL_VIS_PROBE_PX^2 pixels around the light's image.
#define FL_VIS_PROBE_PX 4
#define FL_VIS_MAX_SOURCES 64

// One light of the frame, projected on the CPU.
struct GpuFlareSource {
    vec4 ndcDepth;   // xy: NDC of the light's image, z: reverse-Z depth of the light, w: 1 = probe it
    vec4 irradiance; // rgb: pre-exposed irradiance at the lens, w: 1 = visible regardless of the probe
};
FL_CHECK_SIZE(GpuFlareSource, 32);

// One sprite: a textured quad of the aperture (ghost) or of the starburst.
struct GpuFlareSprite {
    vec4 centerHalfSize; // xy: centre in NDC, zw: half size in NDC (signed: a negative size flips the texture)
    vec4 color;          // rgb: value at the sprite's peak, w: source index (visibility)
    vec4 params;         // x: kind (0 aperture ghost, 1 starburst, 2 halo, 3 disc ghost), y: edge width (texture units),
                         // z: halo ring radius (uv), w: halo ring width (uv);
                         // starburst: y: texture half angle / sprite half angle, z: sprite half angle (rad),
                         // w: one pixel (rad)
    vec4 farField;       // starburst: rgb: far-field coefficient per channel (sr^-1 rad^3 per unit of the
                         // boundary table), w: angular smoothing half width (rad, the spiral filter's rotation)
};
FL_CHECK_SIZE(GpuFlareSprite, 64);

// The starburst's texture (FFT) is blended into its analytic far field between these fractions of the
// texture's half angle (starburst.h).
#define FL_STARBURST_BLEND_START 0.15
#define FL_STARBURST_BLEND_END 0.4

#ifdef __cplusplus
} // namespace fl::gpu
#endif
#endif
