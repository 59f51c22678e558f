#version 460
// The flare drawn at a reduced resolution, added to the HDR target with bilinear upsampling.
layout(set = 0, binding = 0) uniform sampler2D flare;
layout(location = 0) in vec2 inUv;
layout(location = 0) out vec4 outColor;
void main() { outColor = vec4(textureLod(flare, inUv, 0.0).rgb, 0.0); }
