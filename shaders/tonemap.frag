#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared.h"
#include "tonemap_curves.h"
// Pre-exposed HDR -> display. The output image has an sRGB format, so the hardware encodes; we write linear.
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) uniform sampler2D hdr;
layout(location = 0) in vec2 inUv;
layout(location = 0) out vec4 outColor;

void main() {
    vec3 color = texelFetch(hdr, ivec2(gl_FragCoord.xy), 0).rgb;
    outColor = vec4(toneMap(color, int(frame.display.y)), 1.0);
}
