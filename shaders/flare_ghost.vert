#version 460
// Ghost raster pass: each ghost's grid drawn as one mesh per wavelength (the instance), its vertices pulled
// from the trace and area passes. Sensor mm -> NDC by FlareFrame.ndcFromSensorMm (photograph orientation).
#extension GL_GOOGLE_include_directive : require
#include "flare_shared.h"

layout(std430, set = 0, binding = 0) readonly buffer HeaderBuf { FlareLensHeader header; };
layout(std430, set = 0, binding = 1) readonly buffer FrameBuf { FlareFrame frame; };
layout(std430, set = 0, binding = 2) readonly buffer PlanBuf { FlareGhostPlan plans[]; };
layout(std430, set = 0, binding = 3) readonly buffer VertexBuf { FlareVertex vertices[]; };
layout(std430, set = 0, binding = 4) readonly buffer AreaBuf { FlareAreaOut areas[]; };
layout(push_constant) uniform Push { FlarePush push; };

layout(location = 0) out vec4 outStopA;
layout(location = 1) out vec4 outStopB;       // xy: crossing 3, z: reldist, w: valid
layout(location = 2) out vec2 outWeight;      // x: area scale * throughput, y: area scale
layout(location = 3) flat out vec3 outColour; // the wavelength's RGB weight times the sun

void main() {
    FlareGhostPlan plan = plans[push.args.x];
    uint n = plan.grid.x;
    uint v = plan.grid.y + uint(gl_InstanceIndex) * n * n + uint(gl_VertexIndex);
    FlareVertex fv = vertices[v];
    vec4 area = areas[v].value;
    gl_Position = vec4(area.zw * frame.ndcFromSensorMm.xy, 0.0, 1.0);
    outStopA = fv.stopA;
    outStopB = vec4(fv.stopB.xy, fv.sensor.z, fv.sensor.w);
    outWeight = vec2(area.x * fv.stopB.z, area.x);
    outColour = header.rgbWeight[gl_InstanceIndex].rgb * frame.sunScale.rgb;
}
