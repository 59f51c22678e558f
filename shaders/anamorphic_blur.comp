#version 460
// The streak: a 1D blur along `direction` (texels per step), weights exp(-|x| / falloff) normalised to 1,
// so the blurred image holds the same energy as the highlights.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D src;
layout(set = 0, binding = 1, rgba32f) uniform writeonly image2D outImage;
layout(push_constant) uniform Push { ivec2 size; vec2 direction; int taps; float falloffSteps; };
void main() {
    ivec2 t = ivec2(gl_GlobalInvocationID.xy);
    if (t.x >= size.x || t.y >= size.y) return;
    vec2 uv = (vec2(t) + 0.5) / vec2(size);
    vec3 sum = vec3(0.0);
    float weights = 0.0;
    for (int k = -taps; k <= taps; ++k) {
        float w = exp(-abs(float(k)) / falloffSteps);
        sum += w * textureLod(src, uv + float(k) * direction / vec2(size), 0.0).rgb;
        weights += w;
    }
    imageStore(outImage, t, vec4(sum / weights, 1.0));
}
