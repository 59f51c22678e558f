#version 460
// Overlay triangles in pixel coordinates, pulled from a storage buffer.
#extension GL_GOOGLE_include_directive : require
#include "shared.h"
layout(set = 0, binding = 0) readonly buffer Vertices { OverlayVertex vertices[]; };
layout(push_constant) uniform Push { vec2 viewportPx; } push;
layout(location = 0) out vec4 outColor;
void main() {
    OverlayVertex v = vertices[gl_VertexIndex];
    outColor = v.color;
    gl_Position = vec4(v.positionPx.xy / push.viewportPx * 2.0 - 1.0, 0.0, 1.0);
}
