#version 460
#extension GL_GOOGLE_include_directive : require
// Visibility probe of one light (instance = source index): a FL_VIS_PROBE_PX square around its image at
// the light's own depth. Depth-tested against the scene (reverse Z: GREATER_OR_EQUAL), counted by an
// occlusion query per light; a light behind geometry passes no sample, one outside the frame is clipped.
#include "screen_ghost_shared.h"
layout(set = 0, binding = 0, std430) readonly buffer Sources { GpuFlareSource sources[]; };
layout(push_constant) uniform Push { vec4 pixelNdc; }; // xy: one pixel in NDC
void main() {
    GpuFlareSource s = sources[gl_InstanceIndex];
    vec2 corner = vec2((gl_VertexIndex == 1 || gl_VertexIndex == 2 || gl_VertexIndex == 4) ? 1.0 : -1.0,
                       (gl_VertexIndex == 2 || gl_VertexIndex == 4 || gl_VertexIndex == 5) ? 1.0 : -1.0);
    vec2 p = s.ndcDepth.xy + corner * 0.5 * FL_VIS_PROBE_PX * pixelNdc.xy;
    // A source that is not probed (behind the camera) is moved off the viewport.
    gl_Position = s.ndcDepth.w > 0.5 ? vec4(p, s.ndcDepth.z, 1.0) : vec4(4.0, 4.0, 0.0, 1.0);
}
