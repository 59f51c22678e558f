#version 460
#extension GL_GOOGLE_include_directive : require
// kind 0: the aperture (signed field, negative inside, on [-1.25, 1.25]^2 = the sprite) with a soft edge;
// kind 1: the starburst (intensity per steradian of a unit irradiance, times the colour): the FFT texture near
//         the source, blended into the analytic far field of the aperture's edges (starburst.h) farther out;
// kind 2: a thin ring (halo) of radius params.z and width params.w in sprite units;
// kind 3: a disc of radius 1 / 1.25 of the sprite (a ghost bounded by a lens rim, not the iris), soft edge.
#include "screen_ghost_shared.h"
layout(set = 0, binding = 3) uniform sampler2D apertureField;
layout(set = 0, binding = 4) uniform sampler2D starburst;
layout(location = 0) in vec2 corner;
layout(location = 1) flat in vec4 color;
layout(location = 2) flat in vec4 params;
layout(location = 3) flat in vec4 farField;
layout(location = 0) out vec4 outColor;
// The starburst's boundary table (bound as apertureField, RG32F): B + 1 texels at phi = 2 pi i / B, r: the
// cumulative boundary length C(phi), g: its integral CC(phi); the last texel holds C(2 pi), CC(2 pi). Any phi:
// whole turns m add m C(2 pi) to C and m CC(2 pi) + C(2 pi) (pi m (m - 1) + m phi0) to CC.
vec2 boundaryCumulative(float phi, int b, vec2 total) {
    const float twoPi = 6.28318530718;
    float turns = floor(phi / twoPi);
    float phi0 = phi - turns * twoPi;
    float u = phi0 / twoPi * float(b);
    int i = min(int(u), b - 1);
    vec2 v = mix(texelFetch(apertureField, ivec2(i, 0), 0).rg, texelFetch(apertureField, ivec2(i + 1, 0), 0).rg, u - float(i));
    return vec2(v.x + turns * total.x,
                v.y + turns * total.y + total.x * (3.14159265359 * turns * (turns - 1.0) + turns * phi0));
}

// c(phi) averaged over the spiral's rotation (a box of half width r) convolved with the pixel's angular width
// (a box of half width p): sampled at pixel centres, a kernel convolved with the pixel's own box sums to its
// integral, so a spike keeps its energy whatever its width or its alignment with the pixel grid.
float boundaryDensity(float phi, float r, float p) {
    int b = textureSize(apertureField, 0).x - 1;
    vec2 total = texelFetch(apertureField, ivec2(b, 0), 0).rg;
    if (r < 1e-6)
        return (boundaryCumulative(phi + p, b, total).x - boundaryCumulative(phi - p, b, total).x) / (2.0 * p);
    return (boundaryCumulative(phi + r + p, b, total).y - boundaryCumulative(phi + r - p, b, total).y -
            boundaryCumulative(phi - r + p, b, total).y + boundaryCumulative(phi - r - p, b, total).y) / (4.0 * r * p);
}

vec3 starburstValue() {
    float texFrac = params.y;
    float rTex = length(corner) / texFrac; // in texture half angles
    vec3 tex = rTex < 1.0 ? texture(starburst, 0.5 + 0.5 * corner / texFrac).rgb : vec3(0.0);
    float wFar = smoothstep(FL_STARBURST_BLEND_START, FL_STARBURST_BLEND_END, rTex);
    if (wFar <= 0.0) return tex;
    // Far field of the edges: I = coefficient * c(phi) / theta^3 (starburst.h).
    float theta = atan(length(corner) * params.z); // the sprite spans tan(angle) in the frame
    float c = boundaryDensity(atan(corner.y, corner.x), farField.w, 0.5 * params.w / theta);
    return mix(tex, farField.rgb * (c / (theta * theta * theta)), wFar);
}

void main() {
    vec2 uv = corner * 0.5 + 0.5;
    float w = 1.0;
    int kind = int(params.x + 0.5);
    if (kind == 0) {
        float field = texture(apertureField, uv).r;
        w = clamp(0.5 - field / max(params.y, 1e-4), 0.0, 1.0);
    } else if (kind == 3) {
        float field = length(corner) * 1.25 - 1.0;
        w = clamp(0.5 - field / max(params.y, 1e-4), 0.0, 1.0);
    } else if (kind == 1) {
        outColor = vec4(starburstValue() * color.rgb, 0.0);
        return;
    } else {
        float d = (length(corner) - params.z) / max(params.w, 1e-4);
        w = exp(-d * d);
    }
    outColor = vec4(color.rgb * w, 0.0);
}
