#version 460
// The convolved frame back into the HDR target: the core (direct) plus the near tails (the full-resolution
// grid's real part) plus the far tails (the coarse grid's real part, bilinearly upsampled: a coarse value is
// the light landing in its s x s block, 1 / s^2 of it a pixel). A float FFT leaves values of about 1e-7 of the
// frame's largest around zero: negatives clamp to 0.
#extension GL_GOOGLE_include_directive : require
#include "diffraction_shared.h"
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, rgba16f) uniform writeonly image2D hdr;
layout(set = 0, binding = 1, std430) readonly buffer GridR { vec2 gridR[]; };
layout(set = 0, binding = 2, std430) readonly buffer GridG { vec2 gridG[]; };
layout(set = 0, binding = 3, std430) readonly buffer GridB { vec2 gridB[]; };
layout(set = 0, binding = 4, std430) readonly buffer Core { vec4 core[]; };
layout(set = 0, binding = 5, std430) readonly buffer FarR { vec2 farR[]; };
layout(set = 0, binding = 6, std430) readonly buffer FarG { vec2 farG[]; };
layout(set = 0, binding = 7, std430) readonly buffer FarB { vec2 farB[]; };
layout(push_constant) uniform Push { GpuDiffractionPush pc; };

// The coarse grid at integer (x, y), wrapped: the grid is periodic, and its last column holds the light
// landing just left of the frame.
vec3 farAt(int x, int y) {
    ivec2 g = ivec2(pc.far.zw);
    x = (x + g.x) % g.x;
    y = (y + g.y) % g.y;
    uint i = uint(y) * uint(g.x) + uint(x);
    return vec3(farR[i].x, farG[i].x, farB[i].x);
}

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 frame = ivec2(pc.size.xy);
    if (p.x >= frame.x || p.y >= frame.y) return;
    uint i = uint(p.y) * pc.size.z + uint(p.x);
    vec4 c = core[uint(p.y) * uint(frame.x) + uint(p.x)];
    vec3 v = c.rgb + vec3(gridR[i].x, gridG[i].x, gridB[i].x);
    if (pc.far.z > 0u) {
        const float s = float(FL_DIFFRACTION_FAR_SCALE);
        vec2 u = (vec2(p) + 0.5) / s - 0.5; // the pixel's centre in block units (block centres at integers)
        ivec2 b = ivec2(floor(u));
        vec2 f = u - vec2(b);
        vec3 far = mix(mix(farAt(b.x, b.y), farAt(b.x + 1, b.y), f.x),
                       mix(farAt(b.x, b.y + 1), farAt(b.x + 1, b.y + 1), f.x), f.y);
        v += far / (s * s);
    }
    v = max(v, vec3(0.0));
    imageStore(hdr, p, vec4(min(v, vec3(65504.0)), c.a));
}
