#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared.h"
// The first scene's material: Lambert diffuse under the sun plus a dim sky ambient term.
// L = albedo / pi * E * cos(theta) for a sun of illuminance E (pre-exposed).
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(push_constant) uniform Push { MeshPush mesh; };
layout(location = 0) in vec3 inNormalWorld;
layout(location = 1) in vec3 inPositionWorld;
layout(location = 0) out vec4 outColor;
const float kPi = 3.14159265358979;
void main() {
    vec3 n = normalize(inNormalWorld);
    float cosTheta = max(dot(n, frame.sunDirectionWorld.xyz), 0.0);
    vec3 albedo = mesh.baseColor.rgb;
    vec3 direct = albedo / kPi * frame.sunIlluminance.rgb * cosTheta;
    // Uniform sky of the zenith radiance over the upper hemisphere: irradiance pi * L * (1 + n.y) / 2.
    vec3 ambient = albedo * frame.skyZenithRadiance.rgb * (0.5 + 0.5 * n.y);
    outColor = vec4(min(direct + ambient, vec3(60000.0)), 1.0);
}
