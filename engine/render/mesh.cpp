#include "render/mesh.h"

#include <cmath>

namespace fl::render {

std::vector<gpu::MeshVertex> makeUvSphere(float radius, uint32_t rings, uint32_t segments) {
    auto point = [&](uint32_t ring, uint32_t seg) {
        float theta = float(M_PI) * float(ring) / float(rings);
        float phi = 2.0f * float(M_PI) * float(seg) / float(segments);
        glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
        return gpu::MeshVertex{glm::vec4(n * radius, 1.0f), glm::vec4(n, 0.0f)};
    };
    std::vector<gpu::MeshVertex> v;
    for (uint32_t r = 0; r < rings; ++r)
        for (uint32_t s = 0; s < segments; ++s) {
            gpu::MeshVertex a = point(r, s), b = point(r + 1, s), c = point(r + 1, s + 1), d = point(r, s + 1);
            v.insert(v.end(), {a, b, c, a, c, d});
        }
    return v;
}

std::vector<gpu::MeshVertex> makeQuadXZ(float h) {
    glm::vec4 n(0, 1, 0, 0);
    gpu::MeshVertex a{{-h, 0, -h, 1}, n}, b{{-h, 0, h, 1}, n}, c{{h, 0, h, 1}, n}, d{{h, 0, -h, 1}, n};
    return {a, b, c, a, c, d};
}

GpuMesh uploadMesh(const gpu::Context& ctx, const std::vector<gpu::MeshVertex>& vertices) {
    GpuMesh mesh;
    mesh.vertices = gpu::createDeviceBufferWithData(ctx, vertices.data(), vertices.size() * sizeof(gpu::MeshVertex),
                                                    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    mesh.vertexCount = uint32_t(vertices.size());
    return mesh;
}

void destroyMesh(const gpu::Context& ctx, GpuMesh& mesh) { gpu::destroyBuffer(ctx, mesh.vertices); }

} // namespace fl::render
