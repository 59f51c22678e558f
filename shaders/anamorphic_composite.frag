#version 460
// Adds the streak (reduced resolution, bilinear) to the HDR target: fraction * tint of the highlights' energy.
layout(set = 0, binding = 0) uniform sampler2D streak;
layout(push_constant) uniform Push { vec4 scale; }; // rgb: fraction * tint
layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 outColor;
void main() { outColor = vec4(textureLod(streak, uv, 0.0).rgb * scale.rgb, 0.0); }
