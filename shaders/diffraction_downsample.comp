#version 460
// The HDR frame's s x s block sums (s = FL_DIFFRACTION_FAR_SCALE) into the coarse level's three complex grids
// (the blocks at the origin, zero padding after them): what the far tails spread.
#extension GL_GOOGLE_include_directive : require
#include "diffraction_shared.h"
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, rgba16f) uniform readonly image2D hdr;
layout(set = 0, binding = 1, std430) writeonly buffer GridR { vec2 gridR[]; };
layout(set = 0, binding = 2, std430) writeonly buffer GridG { vec2 gridG[]; };
layout(set = 0, binding = 3, std430) writeonly buffer GridB { vec2 gridB[]; };
layout(push_constant) uniform Push { GpuDiffractionPush pc; };


void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 frame = ivec2(pc.size.xy), blocks = ivec2(pc.far.xy), grid = ivec2(pc.far.zw);
    if (p.x >= grid.x || p.y >= grid.y) return;
    vec3 sum = vec3(0.0);
    if (p.x < blocks.x && p.y < blocks.y) {
        const int s = FL_DIFFRACTION_FAR_SCALE;
        for (int y = 0; y < s; ++y)
            for (int x = 0; x < s; ++x) {
                ivec2 q = p * s + ivec2(x, y);
                if (q.x < frame.x && q.y < frame.y) sum += diffractionFinite(imageLoad(hdr, q).rgb);
            }
    }
    uint i = uint(p.y) * uint(grid.x) + uint(p.x);
    gridR[i] = vec2(sum.r, 0.0);
    gridG[i] = vec2(sum.g, 0.0);
    gridB[i] = vec2(sum.b, 0.0);
}
