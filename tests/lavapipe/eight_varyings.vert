#version 460
#define N 8 // 7 or 12 run clean
layout(location = 0) out vec4 o[N];
void main() {
    uint c = gl_VertexIndex % 3u;
    vec2 p = c == 0u ? vec2(-1.0, -1.0) : c == 1u ? vec2(3.0, -1.0) : vec2(-1.0, 3.0);
    for (int i = 0; i < N; ++i) o[i] = vec4(p, float(i), 1.0);
    gl_Position = vec4(p, 0.5, 1.0);
}
