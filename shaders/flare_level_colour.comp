#version 460
// The coarse splat levels' colour, once per level pixel, before flare_resolve.frag interpolates them: each
// wavelength plane's sum (flare_splat.comp) times its RGB weight, into one RGBA32F image per level 1..3. The
// resolve then reads 4 texels a level instead of 4 x 2 words of every wavelength plane; llvmpipe runs each
// storage-buffer load lane by lane, and the resolve read 78 of them a pixel with every level in use.
// One workgroup layer (z) per coarse level; a level no drawn ghost uses (FlareCounters.misc.z) is left as it is
// (the resolve does not read it).
#extension GL_GOOGLE_include_directive : require
#include "flare_resolve_common.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba32f, set = 0, binding = 4) uniform writeonly image2D level1;
layout(rgba32f, set = 0, binding = 5) uniform writeonly image2D level2;
layout(rgba32f, set = 0, binding = 6) uniform writeonly image2D level3;

void main() {
    uint l = gl_WorkGroupID.z + 1u;
    if ((counters.misc.z & (1u << l)) == 0u) return;
    uvec2 target = uvec2(frame.targetPx), size = flareLevelSize(target, l), px = gl_GlobalInvocationID.xy;
    if (any(greaterThanEqual(px, size))) return;
    uint word = flareLevelBase(target, header.counts.z, l) + (px.y * size.x + px.x) * FL_FLARE_SPLAT_WORDS;
    vec4 texel = vec4(flareSplatColour(word, size.x * size.y * FL_FLARE_SPLAT_WORDS), 0.0);
    if (l == 1u) imageStore(level1, ivec2(px), texel);
    else if (l == 2u) imageStore(level2, ivec2(px), texel);
    else imageStore(level3, ivec2(px), texel);
}
