#version 460
// The convolved frame back into the HDR target: the core (direct) plus the tails (the FFT grid's real
// part). A float FFT leaves values of about 1e-7 of the frame's largest around zero: negatives clamp to 0.
#extension GL_GOOGLE_include_directive : require
#include "diffraction_shared.h"
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, rgba16f) uniform writeonly image2D hdr;
layout(set = 0, binding = 1, std430) readonly buffer GridR { vec2 gridR[]; };
layout(set = 0, binding = 2, std430) readonly buffer GridG { vec2 gridG[]; };
layout(set = 0, binding = 3, std430) readonly buffer GridB { vec2 gridB[]; };
layout(set = 0, binding = 4, std430) readonly buffer Core { vec4 core[]; };
layout(push_constant) uniform Push { GpuDiffractionPush pc; };

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 frame = ivec2(pc.size.xy);
    if (p.x >= frame.x || p.y >= frame.y) return;
    uint i = uint(p.y) * pc.size.z + uint(p.x);
    vec4 c = core[uint(p.y) * uint(frame.x) + uint(p.x)];
    vec3 v = max(c.rgb + vec3(gridR[i].x, gridG[i].x, gridB[i].x), vec3(0.0));
    imageStore(hdr, p, vec4(min(v, vec3(65504.0)), c.a));
}
