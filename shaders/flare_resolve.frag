#version 460
// Adds the splat pass's sums (flare_splat.comp) to the target, one fragment per pixel: each wavelength's
// plane (fixed point) times its RGB weight, times the frame's sunScale (additive blending; fullscreen.vert).
// Ghosts splatted at a coarser level (FL_FLARE_SPLAT_LEVELS) are interpolated bilinearly from it (edges
// clamped), from its colour image (flare_level_colour.comp, run just before); only the levels some drawn ghost
// uses are read (FlareCounters.misc.z).
#extension GL_GOOGLE_include_directive : require
#include "flare_resolve_common.h"

layout(rgba32f, set = 0, binding = 4) uniform readonly image2D level1;
layout(rgba32f, set = 0, binding = 5) uniform readonly image2D level2;
layout(rgba32f, set = 0, binding = 6) uniform readonly image2D level3;
layout(location = 0) out vec4 outColour;

vec3 levelTexel(uint l, ivec2 p) {
    return (l == 1u ? imageLoad(level1, p) : l == 2u ? imageLoad(level2, p) : imageLoad(level3, p)).rgb;
}

void main() {
    uvec2 target = uvec2(frame.targetPx);
    uvec2 px = uvec2(gl_FragCoord.xy);
    uint levels = counters.misc.z; // the coarse levels in use (level 0 is always read)
    vec3 colour = vec3(0.0);
    // Level 0 starts the buffer.
    colour += flareSplatColour((px.y * target.x + px.x) * FL_FLARE_SPLAT_WORDS, target.x * target.y * FL_FLARE_SPLAT_WORDS);
    for (uint l = 1u; l < FL_FLARE_SPLAT_LEVELS; ++l) {
        if ((levels & (1u << l)) == 0u) continue;
        uvec2 size = flareLevelSize(target, l);
        // This pixel's centre in the level's pixels, and its four nearest level pixel centres.
        vec2 u = (vec2(px) + 0.5) / float(1u << l) - 0.5;
        vec2 f = fract(u);
        ivec2 i0 = ivec2(floor(u)), top = ivec2(size) - 1;
        ivec2 a = clamp(i0, ivec2(0), top), b = clamp(i0 + 1, ivec2(0), top);
        colour += mix(mix(levelTexel(l, a), levelTexel(l, ivec2(b.x, a.y)), f.x),
                      mix(levelTexel(l, ivec2(a.x, b.y)), levelTexel(l, b), f.x), f.y);
    }
    outColour = vec4(colour * frame.sunScale.rgb, 0.0);
}
