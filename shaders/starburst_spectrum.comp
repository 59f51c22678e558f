#version 460
// The starburst texture from the aperture's power spectrum |F|^2 (VkFFT output, unshifted, n x n complex):
// texel t at angle theta = (t - M/2 + 0.5) * texelRad from the source; at wavelength lambda_k spectrum bin
// b = theta / binRad_k with binRad_k = scale * lambda_k / (1.25 D) (Fraunhofer: angle = lambda * spatial
// frequency; the FFT grid spans 2.5 pupil radii). Intensity per steradian of a unit irradiance:
// sum_k weight_k |F(b)|^2 / (norm * binRad_k^2), norm = n^2 sum |t|^2 (Parseval), so each wavelength's
// pattern integrates to 1 over solid angle. 2 x 2 samples per texel.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, std430) readonly buffer Spectrum { vec2 F[]; };
layout(set = 0, binding = 1, std430) readonly buffer Wavelengths { vec4 lambdas[]; }; // rgb weight, w: binRad
layout(set = 0, binding = 2, rgba32f) uniform writeonly image2D outImage;
layout(push_constant) uniform Push {
    int n; int m; int count; float texelRad;
    float invNorm; float pad0, pad1, pad2;
};
float power(ivec2 b) {
    if (abs(b.x) >= n / 2 || abs(b.y) >= n / 2) return 0.0;
    ivec2 i = (b + n) % n;
    vec2 f = F[i.y * n + i.x];
    return dot(f, f);
}
float powerAt(vec2 b) {
    vec2 f = floor(b);
    // Past the spectrum's half (all four taps zero) or not a number: 0, before the float -> int conversion,
    // which is undefined out of int's range and would let a wrapped index past power()'s bound.
    if (!all(lessThan(abs(f), vec2(float(n / 2 + 1))))) return 0.0;
    vec2 t = b - f;
    ivec2 i = ivec2(f);
    return mix(mix(power(i), power(i + ivec2(1, 0)), t.x), mix(power(i + ivec2(0, 1)), power(i + ivec2(1, 1)), t.x), t.y);
}
void main() {
    ivec2 t = ivec2(gl_GlobalInvocationID.xy);
    if (t.x >= m || t.y >= m) return;
    vec3 sum = vec3(0.0);
    for (int s = 0; s < 4; ++s) {
        vec2 theta = (vec2(t) - 0.5 * float(m) + vec2(0.25 + 0.5 * float(s & 1), 0.25 + 0.5 * float(s >> 1))) * texelRad;
        for (int k = 0; k < count; ++k) {
            float binRad = lambdas[k].w;
            sum += lambdas[k].rgb * powerAt(theta / binRad) * invNorm / (binRad * binRad);
        }
    }
    imageStore(outImage, t, vec4(0.25 * sum, 1.0));
}
