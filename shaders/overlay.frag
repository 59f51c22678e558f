#version 460
// The target has an sRGB format (the hardware encodes), and overlay colours are given as display values:
// decode them to linear so that what is written equals what was asked for.
layout(location = 0) in vec4 inColor;
layout(location = 0) out vec4 outColor;
vec3 srgbToLinear(vec3 c) {
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
}
void main() { outColor = vec4(srgbToLinear(inColor.rgb), inColor.a); }
