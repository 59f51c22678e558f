#include "scene/mesh_geometry.h"

#include <cmath>

#include <glm/geometric.hpp>

namespace fl::scene {
namespace {

// Any unit vector perpendicular to n (Duff et al. 2017, "Building an Orthonormal Basis, Revisited").
glm::vec3 perpendicular(const glm::vec3& n) {
    float sign = std::copysign(1.0f, n.z);
    float a = -1.0f / (sign + n.z);
    float b = n.x * n.y * a;
    return {1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x};
}

glm::vec3 normalizedOr(const glm::vec3& v, const glm::vec3& fallback) {
    float len = glm::length(v);
    return len > 1e-20f ? v / len : fallback;
}

} // namespace

void generateFlatNormals(std::vector<Vertex>& vertices, std::vector<uint32_t>& indices) {
    std::vector<Vertex> out;
    out.reserve(indices.size());
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        Vertex a = vertices[indices[t]], b = vertices[indices[t + 1]], c = vertices[indices[t + 2]];
        glm::vec3 n = normalizedOr(glm::cross(b.position - a.position, c.position - a.position), {0, 0, 1});
        a.normal = b.normal = c.normal = n;
        out.push_back(a);
        out.push_back(b);
        out.push_back(c);
    }
    vertices = std::move(out);
    indices.resize(vertices.size());
    for (size_t i = 0; i < indices.size(); ++i) indices[i] = uint32_t(i);
}

void generateSmoothNormals(std::vector<Vertex>& vertices, const std::vector<uint32_t>& indices) {
    std::vector<glm::vec3> sum(vertices.size(), glm::vec3(0.0f));
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        const glm::vec3 &a = vertices[indices[t]].position, &b = vertices[indices[t + 1]].position,
                        &c = vertices[indices[t + 2]].position;
        glm::vec3 n = glm::cross(b - a, c - a); // length = twice the area
        for (int k = 0; k < 3; ++k) sum[indices[t + k]] += n;
    }
    for (size_t i = 0; i < vertices.size(); ++i) vertices[i].normal = normalizedOr(sum[i], {0, 0, 1});
}

void generateTangents(std::vector<Vertex>& vertices, const std::vector<uint32_t>& indices) {
    std::vector<glm::vec3> tan(vertices.size(), glm::vec3(0.0f)), bitan(vertices.size(), glm::vec3(0.0f));
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        const Vertex &a = vertices[indices[t]], &b = vertices[indices[t + 1]], &c = vertices[indices[t + 2]];
        glm::vec3 e1 = b.position - a.position, e2 = c.position - a.position;
        glm::vec2 d1 = b.uv0 - a.uv0, d2 = c.uv0 - a.uv0;
        float det = d1.x * d2.y - d2.x * d1.y;
        if (std::abs(det) < 1e-20f) continue; // degenerate UVs
        float r = 1.0f / det;
        glm::vec3 sdir = (e1 * d2.y - e2 * d1.y) * r; // d position / du
        glm::vec3 tdir = (e2 * d1.x - e1 * d2.x) * r; // d position / dv
        for (int k = 0; k < 3; ++k) {
            tan[indices[t + k]] += sdir;
            bitan[indices[t + k]] += tdir;
        }
    }
    for (size_t i = 0; i < vertices.size(); ++i) {
        const glm::vec3& n = vertices[i].normal;
        glm::vec3 t = normalizedOr(tan[i] - n * glm::dot(n, tan[i]), perpendicular(n));
        // glTF: bitangent = cross(normal, tangent.xyz) * w.
        float w = glm::dot(glm::cross(n, t), bitan[i]) < 0.0f ? -1.0f : 1.0f;
        vertices[i].tangent = glm::vec4(t, w);
    }
}

} // namespace fl::scene
