#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared.h"
// Depth-only pass from the sun.
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) readonly buffer Draws { GpuDraw draws[]; };
layout(push_constant) uniform Push { ScenePush push; };
layout(location = 0) in vec3 inPosition;
void main() { gl_Position = frame.shadowClipFromWorld * (draws[push.indices.x].worldFromMesh * vec4(inPosition, 1.0)); }
