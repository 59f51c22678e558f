#version 460
// Pseudo-random triangles over and beyond the target, some beyond the depth range.
float h(uint x) { x ^= x >> 16; x *= 0x7feb352du; x ^= x >> 15; x *= 0x846ca68bu; x ^= x >> 16; return float(x) / 4294967295.0; }
void main() {
    uint t = gl_VertexIndex / 3u;
    vec2 c = vec2(h(t * 7u), h(t * 7u + 1u)) * 2.4 - 1.2;
    vec2 p = c + (vec2(h(gl_VertexIndex * 3u + 11u), h(gl_VertexIndex * 3u + 12u)) - 0.5) * (h(t) < 0.1 ? 3.0 : 0.2);
    gl_Position = vec4(p, h(gl_VertexIndex + 99u) * 1.4 - 0.2, 1.0);
}
