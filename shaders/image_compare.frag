#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared.h"
#include "image_compare_shared.h"
#include "tonemap_curves.h"
// The frame against a reference image, drawn over the tone-mapped frame (engine/render/image_compare.h).
// Both images are pre-exposed linear HDR and go through the frame's tone mapper, except in the difference
// mode, which shows the relative error per pixel in false colour: max over channels of
// |frame - reference| / max(reference, floor), black where they are equal, white above the scale.
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) uniform sampler2D hdr;
layout(set = 0, binding = 2) uniform sampler2D reference;
layout(push_constant) uniform Push { ComparePush pc; };
layout(location = 0) in vec2 inUv;
layout(location = 0) out vec4 outColor;

// Nearest texel at uv in [0, 1]^2: the same size as the frame gives the exact texel.
vec3 fetch(sampler2D image, vec2 uv) {
    ivec2 size = textureSize(image, 0);
    return texelFetch(image, clamp(ivec2(floor(uv * vec2(size))), ivec2(0), size - 1), 0).rgb;
}

// Black, blue, cyan, green, yellow, red over [0, 1]; white above.
vec3 falseColor(float t) {
    const vec3 stops[6] = vec3[](vec3(0.0), vec3(0.0, 0.2, 1.0), vec3(0.0, 0.9, 1.0), vec3(0.1, 1.0, 0.1),
                                 vec3(1.0, 1.0, 0.0), vec3(1.0, 0.0, 0.0));
    if (t > 1.0)
        return vec3(1.0);
    float s = clamp(t, 0.0, 1.0) * 5.0;
    int i = min(int(s), 4);
    return mix(stops[i], stops[i + 1], s - float(i));
}

vec3 srgbToLinear(vec3 c) {
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
}

void main() {
    vec2 px = gl_FragCoord.xy;
    vec2 size = pc.frameSize.xy;
    int mapper = int(frame.display.y);
    int mode = int(pc.params.x);
    vec4 legend = pc.legendRect;
    if (legend.z > 0.0 && px.x >= legend.x && px.x < legend.x + legend.z && px.y >= legend.y &&
        px.y < legend.y + legend.w) {
        // The colour bar: 0 at its left edge to 1.1 x the scale at its right (the white "above" part).
        outColor = vec4(srgbToLinear(falseColor(1.1 * (px.x - legend.x) / legend.z)), 1.0);
        return;
    }
    vec2 uv = px / size;
    vec3 color = vec3(0.0);
    if (mode == FL_COMPARE_SIDE_BY_SIDE) {
        // Each image at half size, the frame on the left, the reference on the right, centred vertically.
        bool right = px.x >= 0.5 * size.x;
        vec2 local = (px - vec2(right ? 0.5 * size.x : 0.0, 0.25 * size.y)) / (0.5 * size);
        if (all(greaterThanEqual(local, vec2(0.0))) && all(lessThan(local, vec2(1.0))))
            color = toneMap(right ? fetch(reference, local) : fetch(hdr, local), mapper);
    } else if (mode == FL_COMPARE_WIPE) {
        color = toneMap(px.x < pc.params.y ? fetch(hdr, uv) : fetch(reference, uv), mapper);
    } else if (mode == FL_COMPARE_DIFFERENCE) {
        vec3 a = fetch(hdr, uv), b = fetch(reference, uv);
        vec3 relative = abs(a - b) / max(abs(b), vec3(pc.params.w));
        float e = max(relative.r, max(relative.g, relative.b));
        color = e > 0.0 ? srgbToLinear(falseColor(e / pc.params.z)) : vec3(0.0);
    } else {
        color = toneMap(fetch(hdr, uv), mapper);
    }
    outColor = vec4(color, 1.0);
}
