#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared.h"
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 8) readonly buffer Draws { GpuDraw draws[]; };
layout(push_constant) uniform Push { ScenePush push; };
layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec4 inTangent;
layout(location = 3) in vec2 inUv;
layout(location = 0) out vec3 outPositionWorld;
layout(location = 1) out vec3 outNormalWorld;
layout(location = 2) out vec4 outTangentWorld;
layout(location = 3) out vec2 outUv;
void main() {
    GpuDraw draw = draws[push.indices.x];
    vec4 world = draw.worldFromMesh * vec4(inPosition, 1.0);
    outPositionWorld = world.xyz;
    outNormalWorld = mat3(draw.normalWorldFromMesh) * inNormal;
    outTangentWorld = vec4(mat3(draw.worldFromMesh) * inTangent.xyz, inTangent.w);
    outUv = inUv;
    gl_Position = frame.clipFromWorld * world;
}
