#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared.h"
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) readonly buffer Materials { GpuMaterial materials[]; };
layout(set = 0, binding = 8) readonly buffer Draws { GpuDraw draws[]; };
layout(push_constant) uniform Push { ScenePush push; };
layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec4 inTangent;
layout(location = 3) in vec2 inUv;
layout(location = 0) out vec3 outPositionWorld;
layout(location = 1) out vec3 outNormalWorld;
layout(location = 2) out vec4 outTangentWorld;
// The texture coordinates of the material's five slots (base, metallic-roughness, normal, occlusion, emissive),
// each the mesh's UV through the slot's KHR_texture_transform: affine, so transformed here and interpolated. The
// fragment shader's implicit level of detail then sees varyings alone, never a table read (a storage-buffer read
// leaves the lanes outside the execution mask zero, which gave quads at triangle edges wrong derivatives).
layout(location = 3) out vec4 outUvSlots01;
layout(location = 4) out vec4 outUvSlots23;
layout(location = 5) out vec2 outUvSlot4;
vec2 slotUv(GpuMaterial m, int slot, vec3 uv) {
    return vec2(dot(m.uvTransform[2 * slot].xyz, uv), dot(m.uvTransform[2 * slot + 1].xyz, uv));
}
void main() {
    GpuDraw draw = draws[push.indices.x];
    vec4 world = draw.worldFromMesh * vec4(inPosition, 1.0);
    outPositionWorld = world.xyz;
    outNormalWorld = mat3(draw.normalWorldFromMesh) * inNormal;
    outTangentWorld = vec4(mat3(draw.worldFromMesh) * inTangent.xyz, inTangent.w);
    GpuMaterial m = materials[push.indices.y];
    vec3 uv = vec3(inUv, 1.0);
    outUvSlots01 = vec4(slotUv(m, 0, uv), slotUv(m, 1, uv));
    outUvSlots23 = vec4(slotUv(m, 2, uv), slotUv(m, 3, uv));
    outUvSlot4 = slotUv(m, 4, uv);
    gl_Position = frame.clipFromWorld * world;
}
