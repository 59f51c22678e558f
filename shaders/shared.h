// GPU structs shared by C++ and GLSL: one definition, sizes checked on the C++ side.
// Only vec4/mat4/uint4-sized members, so std140/std430 and C++ agree without padding rules.
#ifndef FLARELAB_SHARED_H
#define FLARELAB_SHARED_H

#ifdef __cplusplus
#include <glm/glm.hpp>
#include <cstdint>
namespace fl::gpu {
using vec4 = glm::vec4;
using mat4 = glm::mat4;
using uvec4 = glm::uvec4;
#define FL_CHECK_SIZE(T, bytes) static_assert(sizeof(T) == (bytes), #T " size differs from the GLSL layout")
#else
#define FL_CHECK_SIZE(T, bytes)
#endif

// Tone mappers (FrameConstants.display.y).
#define FL_TONEMAP_PBR_NEUTRAL 0
#define FL_TONEMAP_ACES_FIT 1
#define FL_TONEMAP_CLAMP 2

// Per-frame constants of the scene passes. All radiometric values are pre-exposed (multiplied by the camera
// exposure on the CPU in double precision), so the FP16 target holds values near 1 for a well-exposed frame.
struct FrameConstants {
    mat4 clipFromWorld;
    mat4 worldFromClip;
    vec4 cameraPositionWorld;    // xyz
    vec4 sunDirectionWorld;      // xyz: unit vector toward the sun; w: cos(sun angular radius)
    vec4 sunIlluminance;         // rgb: pre-exposed illuminance (lux * exposure) per channel
    vec4 sunDiscRadiance;        // rgb: pre-exposed disc radiance (nits * exposure)
    vec4 skyZenithRadiance;      // rgb: pre-exposed
    vec4 skyHorizonRadiance;     // rgb: pre-exposed
    vec4 display;                // x: exposure (for reference), y: tone mapper, z: output is sRGB-encoded by format
};
FL_CHECK_SIZE(FrameConstants, 2 * 64 + 7 * 16);

// Per-draw constants of a mesh (push constants).
struct MeshPush {
    mat4 worldFromObject;
    vec4 baseColor;              // rgb: albedo (linear)
    vec4 params;                 // x: roughness, y: metallic
};
FL_CHECK_SIZE(MeshPush, 64 + 2 * 16);

struct MeshVertex {
    vec4 position;               // xyz, w unused
    vec4 normal;                 // xyz
};
FL_CHECK_SIZE(MeshVertex, 32);

#ifdef __cplusplus
} // namespace fl::gpu
#endif
#endif
