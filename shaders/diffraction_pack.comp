#version 460
// The HDR frame into three complex FFT grids (one per channel, the frame at the origin, zero padding
// after it), and the kernel's core applied directly (diffraction_shared.h) into `core`.
#extension GL_GOOGLE_include_directive : require
#include "diffraction_shared.h"
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, rgba16f) uniform readonly image2D hdr;
layout(set = 0, binding = 1, std430) writeonly buffer GridR { vec2 gridR[]; };
layout(set = 0, binding = 2, std430) writeonly buffer GridG { vec2 gridG[]; };
layout(set = 0, binding = 3, std430) writeonly buffer GridB { vec2 gridB[]; };
layout(set = 0, binding = 4, std430) writeonly buffer Core { vec4 core[]; };
layout(set = 0, binding = 5, std430) readonly buffer CoreTaps { vec4 taps[]; };
layout(push_constant) uniform Push { GpuDiffractionPush pc; };

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 frame = ivec2(pc.size.xy), grid = ivec2(pc.size.zw);
    if (p.x >= grid.x || p.y >= grid.y) return;
    uint i = uint(p.y) * uint(grid.x) + uint(p.x);
    bool inside = p.x < frame.x && p.y < frame.y;
    vec3 c = inside ? diffractionFinite(imageLoad(hdr, p).rgb) : vec3(0.0);
    gridR[i] = vec2(c.r, 0.0);
    gridG[i] = vec2(c.g, 0.0);
    gridB[i] = vec2(c.b, 0.0);
    if (!inside) return;
    const int r = FL_DIFFRACTION_CORE_RADIUS;
    vec3 sum = vec3(0.0);
    for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
            ivec2 q = p - ivec2(dx, dy);
            if (q.x < 0 || q.y < 0 || q.x >= frame.x || q.y >= frame.y) continue;
            sum += taps[(dy + r) * (2 * r + 1) + dx + r].rgb * diffractionFinite(imageLoad(hdr, q).rgb);
        }
    core[uint(p.y) * uint(frame.x) + uint(p.x)] = vec4(sum, imageLoad(hdr, p).a);
}
