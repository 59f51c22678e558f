#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared.h"
// Vertex pulling from a storage buffer: no vertex input state anywhere.
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) readonly buffer Vertices { MeshVertex vertices[]; };
layout(push_constant) uniform Push { MeshPush mesh; };
layout(location = 0) out vec3 outNormalWorld;
layout(location = 1) out vec3 outPositionWorld;
void main() {
    MeshVertex v = vertices[gl_VertexIndex];
    vec4 world = mesh.worldFromObject * vec4(v.position.xyz, 1.0);
    outPositionWorld = world.xyz;
    outNormalWorld = mat3(mesh.worldFromObject) * v.normal.xyz;
    gl_Position = frame.clipFromWorld * world;
}
