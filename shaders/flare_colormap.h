// The colour maps of the flare debug views, shared by flare_ghost.frag and the viewer's legend (C++ with GLM),
// so the legend always shows the colours the view draws.
#ifndef FLARELAB_FLARE_COLORMAP_H
#define FLARELAB_FLARE_COLORMAP_H

#ifdef __cplusplus
#include <glm/glm.hpp>
namespace fl::gpu {
using glm::clamp;
using glm::mix;
using vec3 = glm::vec3;
#define FL_INLINE inline
#else
#define FL_INLINE
#endif

// `reldist` view: the maximum relative radius r in [0, 1) from green to orange; at or past 1 (outside a clear
// aperture) a dim orange; black where the ray missed.
FL_INLINE vec3 flareReldistColour(float r) {
    vec3 green = vec3(0.1, 0.9, 0.2), orange = vec3(1.0, 0.45, 0.0);
    return r < 1.0 ? mix(green, orange, r) : 0.3f * orange;
}

// `area` view: x in [0, 1] over the decades 1e-3 .. 1e2 of the irradiance scale: blue, cyan, green, yellow, red.
FL_INLINE vec3 flareLogColourMap(float x) {
    vec3 c0 = vec3(0.1, 0.1, 0.9), c1 = vec3(0.0, 0.8, 0.9), c2 = vec3(0.1, 0.9, 0.1), c3 = vec3(1.0, 0.9, 0.0),
         c4 = vec3(1.0, 0.1, 0.0);
    float t = clamp(x, 0.0f, 1.0f) * 4.0f;
    return t < 1.0 ? mix(c0, c1, t) : t < 2.0 ? mix(c1, c2, t - 1.0f) : t < 3.0 ? mix(c2, c3, t - 2.0f) : mix(c3, c4, t - 3.0f);
}

#ifdef __cplusplus
} // namespace fl::gpu
#endif
#undef FL_INLINE
#endif
