#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared.h"
// A sky gradient between zenith and horizon radiance, a darker ground below the horizon, and the sun disc.
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) uniform sampler2D environment; // equirectangular, nits (display.w = 1)
layout(location = 0) in vec2 inUv;
layout(location = 0) out vec4 outColor;

void main() {
    vec4 nearPoint = frame.worldFromClip * vec4(inUv * 2.0 - 1.0, 1.0, 1.0);
    vec3 dir = normalize(nearPoint.xyz / nearPoint.w - frame.cameraPositionWorld.xyz);
    float up = dir.y;
    vec3 sky = mix(frame.skyHorizonRadiance.rgb, frame.skyZenithRadiance.rgb, pow(clamp(up, 0.0, 1.0), 0.5));
    vec3 ground = frame.skyHorizonRadiance.rgb * 0.25;
    vec3 color = up >= 0.0 ? sky : ground;
    if (frame.display.w > 0.5) {
        const float kPi = 3.14159265358979;
        vec2 uv = vec2(atan(dir.x, -dir.z) / (2.0 * kPi) + 0.5, acos(clamp(dir.y, -1.0, 1.0)) / kPi);
        color = textureLod(environment, uv, 0.0).rgb * frame.display.x;
    }
    if (dot(dir, frame.sunDirectionWorld.xyz) >= frame.sunDirectionWorld.w)
        color = frame.sunDiscRadiance.rgb;
    // The background belongs to the beauty only: the term layers (direct_diffuse, ...) hold surfaces alone,
    // so that the layers add up to the beauty.
    if (int(frame.display.z) != FL_LAYER_BEAUTY)
        color = vec3(0.0);
    outColor = vec4(min(color, vec3(60000.0)), 1.0);
}
