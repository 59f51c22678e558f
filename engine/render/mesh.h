#pragma once
// Meshes on the GPU for the scene passes: a non-indexed triangle list pulled from a storage buffer.

#include "gpu/resources.h"
#include "shared.h"

#include <vector>

namespace fl::render {

struct GpuMesh {
    gpu::Buffer vertices;
    uint32_t vertexCount = 0;
    glm::mat4 worldFromObject{1.0f};
    glm::vec3 baseColorLinear{0.8f};
    float roughness = 0.5f;
    float metallic = 0.0f;
};

std::vector<gpu::MeshVertex> makeUvSphere(float radius, uint32_t rings, uint32_t segments);
std::vector<gpu::MeshVertex> makeQuadXZ(float halfSize); // facing +y

GpuMesh uploadMesh(const gpu::Context& ctx, const std::vector<gpu::MeshVertex>& vertices);
void destroyMesh(const gpu::Context& ctx, GpuMesh& mesh);

} // namespace fl::render
