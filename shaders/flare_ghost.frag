#version 460
// Keeps the light that stayed inside every clear aperture (max relative radius below 1, smooth edge) and
// passed the stop at every crossing (the aperture SDF at each crossing's coordinates, the worst one),
// weighted by the area scale and the Fresnel/coating product, in the wavelength's RGB weight times the sun.
#extension GL_GOOGLE_include_directive : require
#include "flare_shared.h"

layout(std430, set = 0, binding = 1) readonly buffer FrameBuf { FlareFrame frame; };
layout(set = 0, binding = 5) uniform sampler2D apertureSdf;
layout(push_constant) uniform Push { FlarePush push; };

layout(location = 0) in vec4 inStopA;
layout(location = 1) in vec4 inStopB;
layout(location = 2) in vec2 inWeight;
layout(location = 3) flat in vec3 inColour;
layout(location = 0) out vec4 outColour;

const float kApertureDomain = 1.25;
float aperture(vec2 c) { return texture(apertureSdf, c / (2.0 * kApertureDomain) + 0.5).r; }

vec3 logColourMap(float x) { // x in [0, 1]: blue, cyan, green, yellow, red
    vec3 c0 = vec3(0.1, 0.1, 0.9), c1 = vec3(0.0, 0.8, 0.9), c2 = vec3(0.1, 0.9, 0.1), c3 = vec3(1.0, 0.9, 0.0),
         c4 = vec3(1.0, 0.1, 0.0);
    float t = clamp(x, 0.0, 1.0) * 4.0;
    return t < 1.0 ? mix(c0, c1, t) : t < 2.0 ? mix(c1, c2, t - 1.0) : t < 3.0 ? mix(c2, c3, t - 2.0) : mix(c3, c4, t - 3.0);
}

void main() {
    if (inStopB.w < 0.999) discard; // a triangle touching a missed ray
    float reldist = inStopB.z;
    // Pixel coverage of the edge: a linear ramp one pixel (or the softness) wide, centred on the edge, so
    // that the energy inside a cut is kept on average (the reference bins hard edges).
    float wr = max(frame.ndcFromSensorMm.z, fwidth(reldist));
    float insideLens = clamp(0.5 - (reldist - 1.0) / wr, 0.0, 1.0);
    float sdf = max(aperture(inStopA.xy), max(aperture(inStopA.zw), aperture(inStopB.xy)));
    float wa = max(frame.ndcFromSensorMm.w, fwidth(sdf));
    float insideStop = clamp(0.5 - sdf / wa, 0.0, 1.0);
    uint view = frame.config.w;
    vec3 light = inColour * inWeight.x;
    if (view == FL_FLARE_VIEW_BEAUTY) {
        outColour = vec4(light * (insideLens * insideStop), 0.0);
        return;
    }
    // Debug views add up over the ghosts, each weighted by how bright it is before any aperture cut
    // (display white 1 -> full strength at 0.05), so bright ghosts show and faint giant ones fade out.
    float strength = clamp(dot(abs(light), vec3(0.2126, 0.7152, 0.0722)) * 20.0, 0.02, 1.0);
    vec3 c;
    if (view == FL_FLARE_VIEW_RELDIST) {
        vec3 green = vec3(0.1, 0.9, 0.2), orange = vec3(1.0, 0.45, 0.0);
        c = reldist < 1.0 ? mix(green, orange, reldist) : 0.3 * orange;
    } else if (view == FL_FLARE_VIEW_AREA) {
        float l = log(max(inWeight.y, 1e-8)) / log(10.0); // decades: 1e-3 .. 1e2
        c = logColourMap((l + 3.0) / 5.0) * (0.3 + 0.7 * insideLens * insideStop);
    } else if (view == FL_FLARE_VIEW_APERTURE) {
        c = vec3(0.5 + 0.5 * inStopB.xy, insideStop) * (0.3 + 0.7 * insideLens);
    } else {
        c = normalize(max(abs(inColour), vec3(1e-6)));
        strength = 0.25;
    }
    outColour = vec4(c * strength * 0.5, 0.0);
}
