#version 460
// Adds the splat pass's sums (flare_splat.comp) to the target, one fragment per pixel: each wavelength's
// plane (fixed point) times its RGB weight, times the frame's sunScale (additive blending; fullscreen.vert).
#extension GL_GOOGLE_include_directive : require
#include "flare_shared.h"

layout(std430, set = 0, binding = 0) readonly buffer HeaderBuf { FlareLensHeader header; };
layout(std430, set = 0, binding = 1) readonly buffer FrameBuf { FlareFrame frame; };
layout(std430, set = 0, binding = 2) readonly buffer SplatBuf { uint splat[]; };
layout(location = 0) out vec4 outColour;

void main() {
    uvec2 px = uvec2(gl_FragCoord.xy);
    uint plane = uint(frame.target.x) * uint(frame.target.y) * FL_FLARE_SPLAT_WORDS;
    uint word = (px.y * uint(frame.target.x) + px.x) * FL_FLARE_SPLAT_WORDS;
    vec3 colour = vec3(0.0);
    for (uint k = 0u; k < header.counts.z; ++k, word += plane) {
        float g = (float(splat[word + 1u]) + float(splat[word]) * (1.0 / 4294967296.0)) / FL_FLARE_SPLAT_SCALE;
        colour += g * header.rgbWeight[k].rgb;
    }
    outColour = vec4(colour * frame.sunScale.rgb, 0.0);
}
