// GLSL: the bindings flare_level_colour.comp and flare_resolve.frag share (kResolveBindingTypes in
// engine/flare/flare_renderer.cpp; each adds the level colour images 4..6 as it uses them) and a pixel's colour
// from the splat pass's sums.
#ifndef FLARELAB_FLARE_RESOLVE_COMMON_H
#define FLARELAB_FLARE_RESOLVE_COMMON_H

#include "flare_shared.h"
#include "flare_coverage.h"

layout(std140, set = 0, binding = 0) uniform HeaderBuf { FlareLensHeader header; };
layout(std140, set = 0, binding = 1) uniform FrameBuf { FlareFrame frame; };
// Read as pairs of words, a pixel's sum in one load: llvmpipe loads a storage buffer lane by lane (the draft's
// frame 23.4 -> 22.2 ms against two loads a sum).
layout(std430, set = 0, binding = 2) readonly buffer SplatBuf { uvec2 splatPairs[]; };
layout(std140, set = 0, binding = 3) uniform CounterBuf { FlareCounters counters; };

// The colour of the pixel whose wavelength-0 sum starts at `word`: each wavelength plane's sum (planes `plane`
// words apart) times its RGB weight.
vec3 flareSplatColour(uint word, uint plane) {
    vec3 colour = vec3(0.0);
    for (uint w = 0u; w < header.counts.z; ++w, word += plane) {
        uvec2 sum = splatPairs[word / 2u]; // word is even (FL_FLARE_SPLAT_WORDS)
        colour += flareSplatValue(sum.x, sum.y) * header.rgbWeight[w].rgb;
    }
    return colour;
}

#endif
