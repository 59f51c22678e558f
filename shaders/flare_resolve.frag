#version 460
// Adds the splat pass's sums (flare_splat.comp) to the target, one fragment per pixel: each wavelength's
// plane (fixed point) times its RGB weight, times the frame's sunScale (additive blending; fullscreen.vert).
// Ghosts splatted at a coarser level (FL_FLARE_SPLAT_LEVELS) are interpolated bilinearly from it (edges
// clamped); only the levels some drawn ghost uses are read (FlareCounters.misc.z).
#extension GL_GOOGLE_include_directive : require
#include "flare_shared.h"
#include "flare_coverage.h"

layout(std140, set = 0, binding = 0) uniform HeaderBuf { FlareLensHeader header; };
layout(std140, set = 0, binding = 1) uniform FrameBuf { FlareFrame frame; };
layout(std430, set = 0, binding = 2) readonly buffer SplatBuf { uint splat[]; };
layout(std140, set = 0, binding = 3) uniform CounterBuf { FlareCounters counters; };
layout(location = 0) out vec4 outColour;

float sumAt(uint word) {
    return (float(splat[word + 1u]) + float(splat[word]) * (1.0 / 4294967296.0)) / FL_FLARE_SPLAT_SCALE;
}

void main() {
    uvec2 target = uvec2(frame.target.xy);
    uvec2 px = uvec2(gl_FragCoord.xy);
    uint k = header.counts.z;
    uint levels = counters.misc.z | 1u; // level 0 always (a frame with nothing drawn reads zeros)
    vec3 colour = vec3(0.0);
    for (uint l = 0u; l < FL_FLARE_SPLAT_LEVELS; ++l) {
        if ((levels & (1u << l)) == 0u) continue;
        uvec2 size = flareLevelSize(target, l);
        uint base = flareLevelBase(target, k, l), plane = size.x * size.y * FL_FLARE_SPLAT_WORDS;
        if (l == 0u) {
            uint word = base + (px.y * size.x + px.x) * FL_FLARE_SPLAT_WORDS;
            for (uint w = 0u; w < k; ++w, word += plane) colour += sumAt(word) * header.rgbWeight[w].rgb;
            continue;
        }
        // This pixel's centre in the level's pixels, and its four nearest level pixel centres.
        vec2 u = (vec2(px) + 0.5) / float(1u << l) - 0.5;
        vec2 f = fract(u);
        ivec2 i0 = ivec2(floor(u)), top = ivec2(size) - 1;
        uvec2 a = uvec2(clamp(i0, ivec2(0), top)), b = uvec2(clamp(i0 + 1, ivec2(0), top));
        uint w00 = base + (a.y * size.x + a.x) * FL_FLARE_SPLAT_WORDS, w10 = base + (a.y * size.x + b.x) * FL_FLARE_SPLAT_WORDS;
        uint w01 = base + (b.y * size.x + a.x) * FL_FLARE_SPLAT_WORDS, w11 = base + (b.y * size.x + b.x) * FL_FLARE_SPLAT_WORDS;
        for (uint w = 0u; w < k; ++w) {
            uint o = w * plane;
            float g = mix(mix(sumAt(w00 + o), sumAt(w10 + o), f.x), mix(sumAt(w01 + o), sumAt(w11 + o), f.x), f.y);
            colour += g * header.rgbWeight[w].rgb;
        }
    }
    outColour = vec4(colour * frame.sunScale.rgb, 0.0);
}
