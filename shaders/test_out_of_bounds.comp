#version 460
// Test shader (tests/gpu/gpu_assisted_test.cpp): reads data[push.index] into result[0], so that a test can
// read one element past the buffer's end and expect GPU-assisted validation to say so.
layout(local_size_x = 1) in;
layout(std430, set = 0, binding = 0) readonly buffer Data { uint data[]; };
layout(std430, set = 0, binding = 1) buffer Result { uint result[]; };
layout(push_constant) uniform Push { uint index; } push;
void main() { result[0] = data[push.index]; }
