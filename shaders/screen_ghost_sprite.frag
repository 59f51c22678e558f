#version 460
// kind 0: the aperture (signed field, negative inside, on [-1.25, 1.25]^2 = the sprite) with a soft edge;
// kind 1: the starburst texture (intensity per steradian of a unit irradiance, times the colour);
// kind 2: a thin ring (halo) of radius params.z and width params.w in sprite units;
// kind 3: a disc of radius 1 / 1.25 of the sprite (a ghost bounded by a lens rim, not the iris), soft edge.
layout(set = 0, binding = 3) uniform sampler2D apertureField;
layout(set = 0, binding = 4) uniform sampler2D starburst;
layout(location = 0) in vec2 corner;
layout(location = 1) flat in vec4 color;
layout(location = 2) flat in vec4 params;
layout(location = 0) out vec4 outColor;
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
        outColor = vec4(texture(starburst, uv).rgb * color.rgb, 0.0);
        return;
    } else {
        float d = (length(corner) - params.z) / max(params.w, 1e-4);
        w = exp(-d * d);
    }
    outColor = vec4(color.rgb * w, 0.0);
}
