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
    vec4 display;                // x: exposure, y: tone mapper, z: debug layer (FL_LAYER_*),
                                 // w: 1 = the environment map is the background
    mat4 shadowClipFromWorld;    // the sun's shadow map projection
    vec4 lighting;               // x: light count, y: falloff (FL_FALLOFF_*), z: clamped epsilon (m), w: the shadow-casting
                                 // light's index + 1 (0: no shadows)
    vec4 ambient;                // x: environment scale (exposure), y: prefiltered mip count, z: multiscatter on,
                                 // w: ambient on
};
FL_CHECK_SIZE(FrameConstants, 3 * 64 + 9 * 16);

#define FL_FALLOFF_PHYSICAL 0
#define FL_FALLOFF_CLAMPED 1

// What the scene pass writes (FrameConstants.display.z): everything, or one term alone, so each term can be
// compared with its Cycles pass.
#define FL_LAYER_BEAUTY 0
#define FL_LAYER_DIRECT_DIFFUSE 1
#define FL_LAYER_DIRECT_SPECULAR 2
#define FL_LAYER_EMISSION 3
#define FL_LAYER_AMBIENT 4

#define FL_LIGHT_DIRECTIONAL 0
#define FL_LIGHT_POINT 1
#define FL_LIGHT_SPOT 2

// One punctual light, pre-exposed on the CPU in double precision.
struct GpuLight {
    vec4 positionType;           // xyz world position, w: FL_LIGHT_*
    vec4 directionRange;         // xyz: unit direction the light shines, w: range in m (0: none)
    vec4 intensity;              // rgb: colour * intensity (cd or lux) * exposure, w: IES layer (-1: none)
    vec4 cone;                   // x: spot scale, y: spot offset (KHR_lights_punctual); z, w: unused (the light
                                 // that casts the sun's shadow is FrameConstants::lighting.w)
    vec4 axisXWorld;             // xyz: the light node's +X (IES horizontal angle 0)
};
FL_CHECK_SIZE(GpuLight, 5 * 16);

// Within the limits of every Vulkan 1.3 device we target (lavapipe: 128 sampled images, 32 samplers per stage).
#define FL_MAX_TEXTURES 64
#define FL_MAX_SAMPLERS 16
#define FL_ALPHA_OPAQUE 0
#define FL_ALPHA_MASK 1
#define FL_ALPHA_BLEND 2

// A glTF metallic-roughness material. Texture index -1: none. Texture transforms as two rows of a 2x3
// affine matrix (KHR_texture_transform).
struct GpuMaterial {
    vec4 baseColorFactor;
    vec4 emissive;               // rgb: emissive factor * strength (nits), w: unused
    vec4 params;                 // x: metallic, y: roughness, z: dielectric f0, w: alpha cutoff
    vec4 params2;                // x: alpha mode, y: normal scale, z: occlusion strength, w: double sided
    vec4 textures;               // image index per slot: x base colour, y metallic-roughness, z normal, w occlusion
    vec4 textures2;              // x: emissive image
    vec4 samplers;               // sampler index per slot, as textures
    vec4 samplers2;              // x: emissive sampler
    vec4 uvTransform[10];        // slot s: rows 2s and 2s+1 (base, mr, normal, occlusion, emissive)
};
FL_CHECK_SIZE(GpuMaterial, 18 * 16);
// The scene shader reads its materials and lights from uniform buffers of these many entries where the scene
// has no more (36 KB and 20 KB: within the 64 KB a uniform buffer binds on lavapipe and NVIDIA), from the
// storage buffers otherwise (pbr.frag's kUniformTables).
#define FL_UNIFORM_MATERIALS 128
#define FL_UNIFORM_LIGHTS 256

// Per drawn primitive, in a storage buffer indexed by ScenePush.indices.x.
struct GpuDraw {
    mat4 worldFromMesh;
    mat4 normalWorldFromMesh;
};
FL_CHECK_SIZE(GpuDraw, 2 * 64);

struct ScenePush {
    uvec4 indices;               // x: draw index, y: material index
};
FL_CHECK_SIZE(ScenePush, 16);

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

// One overlay vertex: pixel position (top-left origin) and a straight-alpha display colour.
struct OverlayVertex {
    vec4 positionPx;             // xy, zw unused
    vec4 color;
};
FL_CHECK_SIZE(OverlayVertex, 32);

#ifdef __cplusplus
} // namespace fl::gpu
#endif
#endif
