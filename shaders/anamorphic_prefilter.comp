#version 460
// Highlights at reduced resolution: each texel is the box mean over its `down` x `down` HDR pixels of the
// part above the threshold (colour kept: L * max(Y - threshold, 0) / Y). A box mean keeps energy per area.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D hdr;
layout(set = 0, binding = 1, rgba32f) uniform writeonly image2D outImage;
layout(push_constant) uniform Push { ivec2 size; int down; float threshold; };
void main() {
    ivec2 t = ivec2(gl_GlobalInvocationID.xy);
    if (t.x >= size.x || t.y >= size.y) return;
    ivec2 full = textureSize(hdr, 0);
    vec3 sum = vec3(0.0);
    for (int j = 0; j < down; ++j)
        for (int i = 0; i < down; ++i) {
            ivec2 p = min(t * down + ivec2(i, j), full - 1);
            vec3 c = max(texelFetch(hdr, p, 0).rgb, vec3(0.0));
            float y = dot(c, vec3(0.2126, 0.7152, 0.0722));
            sum += y > threshold ? c * ((y - threshold) / y) : vec3(0.0);
        }
    imageStore(outImage, t, vec4(sum / float(down * down), 1.0));
}
