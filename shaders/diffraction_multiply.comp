#version 460
// The frame's spectrum times the kernel's (per channel): a convolution, by the convolution theorem.
#extension GL_GOOGLE_include_directive : require
#include "diffraction_shared.h"
layout(local_size_x = 256) in;
layout(set = 0, binding = 0, std430) buffer GridR { vec2 gridR[]; };
layout(set = 0, binding = 1, std430) buffer GridG { vec2 gridG[]; };
layout(set = 0, binding = 2, std430) buffer GridB { vec2 gridB[]; };
layout(set = 0, binding = 3, std430) readonly buffer KernelR { vec2 kernelR[]; };
layout(set = 0, binding = 4, std430) readonly buffer KernelG { vec2 kernelG[]; };
layout(set = 0, binding = 5, std430) readonly buffer KernelB { vec2 kernelB[]; };
layout(push_constant) uniform Push { GpuDiffractionPush pc; };

vec2 mul(vec2 a, vec2 b) { return vec2(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x); }

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.size.z * pc.size.w) return;
    gridR[i] = mul(gridR[i], kernelR[i]);
    gridG[i] = mul(gridG[i], kernelG[i]);
    gridB[i] = mul(gridB[i], kernelB[i]);
}
