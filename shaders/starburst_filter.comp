#version 460
// The spiral filter: each texel averages the raw starburst at `taps` points along a short spiral arc through
// it (rotation by up to +-rotationRad and radial scale 1 +- scaleSpread together), which smears the
// wavelength-summed radial ringing into a smooth fall-off without blurring the spikes' direction much.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D raw;
layout(set = 0, binding = 1, rgba32f) uniform writeonly image2D outImage;
layout(push_constant) uniform Push { int m; int taps; float rotationRad; float scaleSpread; };
void main() {
    ivec2 t = ivec2(gl_GlobalInvocationID.xy);
    if (t.x >= m || t.y >= m) return;
    vec2 p = (vec2(t) + 0.5) / float(m) - 0.5;
    vec3 sum = vec3(0.0);
    for (int j = 0; j < taps; ++j) {
        float u = taps > 1 ? 2.0 * float(j) / float(taps - 1) - 1.0 : 0.0;
        float a = u * rotationRad;
        float s = 1.0 + u * scaleSpread;
        vec2 q = s * vec2(cos(a) * p.x - sin(a) * p.y, sin(a) * p.x + cos(a) * p.y);
        // Energy per solid angle: a sample at scale s stands for an area s^2 times larger.
        sum += textureLod(raw, q + 0.5, 0.0).rgb * s * s;
    }
    imageStore(outImage, t, vec4(sum / float(taps), 1.0));
}
