#version 460
// Test shader: one triangle with corners given in push constants (clip space), flat colour.
layout(push_constant) uniform Push { vec4 corners[3]; vec4 color; } push;
void main() { gl_Position = vec4(push.corners[gl_VertexIndex].xy, 0.0, 1.0); }
