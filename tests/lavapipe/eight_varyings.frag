#version 460
#define N 8 // 7 or 12 run clean
layout(location = 0) in vec4 o[N];
void main() { vec4 s = vec4(0.0); for (int i = 0; i < N; ++i) s += o[i]; gl_FragDepth = clamp(s.x * 0.01 + s.y * 0.01 + 0.5, 0.0, 1.0); }
