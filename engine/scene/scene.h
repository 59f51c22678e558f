#pragma once
// The CPU scene: plain structs, laid out for upload. One vertex array and one index array for the whole
// scene (indices relative to each primitive's firstVertex: vkCmdDrawIndexed(indexCount, 1, firstIndex,
// firstVertex, 0)); materials, textures, images and samplers indexed as in the file; lights and cameras
// one per node that uses them, with world transforms. Transforms are named target-from-source.

#include "scene/ies.h"

#include <cstdint>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace fl::scene {

// Vertex buffer layout: locations 0..3 = position (R32G32B32), normal (R32G32B32), tangent
// (R32G32B32A32, w = bitangent sign), uv0 (R32G32); stride 48, offsets 0, 12, 24, 40.
struct Vertex {
    glm::vec3 position;
    glm::vec3 normal;
    glm::vec4 tangent;
    glm::vec2 uv0;
};
static_assert(sizeof(Vertex) == 48, "vertex stride");

struct Bounds {
    glm::vec3 min{1e30f}, max{-1e30f};
    bool empty() const { return min.x > max.x; }
    void add(const glm::vec3& p);
    void add(const Bounds& b);
    glm::vec3 center() const { return 0.5f * (min + max); }
    Bounds transformed(const glm::mat4& targetFromSource) const;
};

struct Primitive {
    uint32_t firstIndex = 0, indexCount = 0;   // into Scene::indices
    uint32_t firstVertex = 0, vertexCount = 0; // into Scene::vertices
    int32_t material = -1;                     // -1: the glTF default material
    Bounds boundsMesh;                         // in the mesh's space
    bool generatedNormals = false, generatedTangents = false;
};

struct Mesh {
    std::string name;
    uint32_t firstPrimitive = 0, primitiveCount = 0; // into Scene::primitives
};

struct Node {
    std::string name;
    int32_t parent = -1;
    std::vector<int32_t> children;
    glm::mat4 parentFromNode{1.0f};
    glm::mat4 worldFromNode{1.0f};
    int32_t mesh = -1, camera = -1, light = -1; // file indices (camera, KHR light)
    bool inScene = false;                       // reached from the displayed scene's roots
};

// One drawn mesh: worldFromMesh for positions, normalWorldFromMesh = inverse transpose for normals;
// mirrored (negative determinant) flips the front face.
struct MeshInstance {
    uint32_t node = 0, mesh = 0;
    glm::mat4 worldFromMesh{1.0f};
    glm::mat4 normalWorldFromMesh{1.0f};
    bool mirrored = false;
};

enum class AlphaMode : uint32_t { Opaque = 0, Mask = 1, Blend = 2 };

// KHR_texture_transform: uv' = T(offset) * R(rotation) * S(scale) * uv, on the texCoord set named.
struct TextureTransform {
    glm::vec2 offset{0.0f}, scale{1.0f};
    float rotationRad = 0.0f;
    glm::mat3 matrix() const; // 2D homogeneous, column-major as glm and GLSL
};

struct TextureSlot {
    int32_t texture = -1;      // into Scene::textures, -1 none
    uint32_t texCoord = 0;     // only set 0 is loaded (a warning says when another is named)
    TextureTransform transform;
};

struct Material {
    std::string name;
    glm::vec4 baseColorFactor{1.0f};
    float metallicFactor = 1.0f, roughnessFactor = 1.0f;
    glm::vec3 emissiveFactor{0.0f};  // nits per unit, times emissiveStrength
    float emissiveStrength = 1.0f;   // KHR_materials_emissive_strength
    float ior = 1.5f;                // KHR_materials_ior
    float normalScale = 1.0f, occlusionStrength = 1.0f;
    AlphaMode alphaMode = AlphaMode::Opaque;
    float alphaCutoff = 0.5f;
    bool doubleSided = false;
    TextureSlot baseColor, metallicRoughness, normal, occlusion, emissive;
    // Dielectric reflectance at normal incidence: ((ior - 1) / (ior + 1))^2, 0.04 for 1.5.
    float f0() const { return ((ior - 1.0f) / (ior + 1.0f)) * ((ior - 1.0f) / (ior + 1.0f)); }
};

enum class Filter : uint32_t { Nearest = 0, Linear = 1 };
enum class Wrap : uint32_t { Repeat = 0, ClampToEdge = 1, MirroredRepeat = 2 };
struct Sampler {
    Filter magFilter = Filter::Linear, minFilter = Filter::Linear;
    Filter mipmapFilter = Filter::Linear;
    bool mipmaps = true;                    // false for minFilter NEAREST / LINEAR without mipmap
    Wrap wrapS = Wrap::Repeat, wrapT = Wrap::Repeat;
};

struct Image {
    std::string name;
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> rgba8; // width * height * 4, rows top first
    bool srgb = false;          // used as base colour or emissive: upload as R8G8B8A8_SRGB
};

struct Texture {
    int32_t image = -1;   // -1: the file gave none (sample white)
    int32_t sampler = -1; // -1: default Sampler{}
};

enum class CameraType : uint32_t { Perspective = 0, Orthographic = 1 };
struct Camera {
    std::string name;
    CameraType type = CameraType::Perspective;
    float yfovRad = 0.8f;
    float aspectRatio = 0.0f;  // 0: use the viewport's
    float znear = 0.1f;
    float zfar = 0.0f;         // 0: infinite (perspective only)
    float xmag = 1.0f, ymag = 1.0f;
    int32_t node = -1;
    glm::mat4 worldFromCamera{1.0f}; // the camera looks along -Z, +Y up
};

enum class LightType : uint32_t { Directional = 0, Point = 1, Spot = 2 };
struct Light {
    std::string name;
    LightType type = LightType::Point;
    glm::vec3 colorLinear{1.0f};     // file colour times the colour-temperature colour (Y = 1)
    float intensity = 1.0f;          // directional: lux; point and spot: candela on the axis
    float rangeMeters = 0.0f;        // 0: no range window
    float innerConeRad = 0.0f, outerConeRad = 0.7853982f;
    glm::vec3 positionWorld{0.0f};
    glm::vec3 directionWorld{0.0f, 0.0f, -1.0f}; // where the light shines: -Z of its node, unit
    float kelvin = 0.0f;             // 0: none
    int32_t ies = -1;                // into Scene::iesProfiles; then candela = table * iesScale
    float iesScale = 1.0f;
    int32_t node = -1;
    bool markedSun = false;          // named "sun" or extras flarelab_sun: true
};

struct Scene {
    std::string path;
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;
    std::vector<Primitive> primitives;
    std::vector<Mesh> meshes;
    std::vector<Node> nodes;
    std::vector<MeshInstance> instances;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<Sampler> samplers;
    std::vector<Image> images;
    std::vector<Camera> cameras;       // one per camera node of the scene, in node order
    std::vector<Light> lights;         // one per light node of the scene, in node order
    std::vector<IesProfile> iesProfiles;
    Bounds bounds;                     // world bounds of all instances
    int32_t activeCamera = -1;         // -1: none, frame `bounds` with an orbit camera
    bool hasSuggestedEv100 = false;    // scenes[i].extras.flarelab_ev100: the exposure the scene is lit for
    float suggestedEv100 = 15.0f;
    std::vector<std::string> warnings; // for the app to print
};

struct LoadOptions {
    int cameraIndex = -1;   // -1: the first camera; otherwise an index into Scene::cameras
    bool loadImages = true; // false: images keep their size 0 (faster for tests of geometry)
};

// .gltf or .glb. Throws UserError "file: where: what" for anything wrong with the file.
Scene loadGltf(const std::string& path, const LoadOptions& options = {});

} // namespace fl::scene
