#include "render/sun_visibility.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

namespace fl::render {
namespace {

bool hits(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const glm::dvec3 e1 = b - a, e2 = c - a, p = glm::cross(d, e2);
    const double det = glm::dot(e1, p);
    if (std::abs(det) < 1e-14)
        return false;
    const double inv = 1.0 / det;
    const glm::dvec3 t = o - a;
    const double u = glm::dot(t, p) * inv;
    if (u < 0.0 || u > 1.0)
        return false;
    const glm::dvec3 q = glm::cross(t, e1);
    const double v = glm::dot(d, q) * inv;
    if (v < 0.0 || u + v > 1.0)
        return false;
    return glm::dot(e2, q) * inv > 1e-4;
}

} // namespace

double sunVisibleFraction(const scene::Scene& s, const glm::vec3& cameraWorld, const glm::vec3& directionToSun,
                          double angularDiameterDeg, int samples) {
    if (samples <= 0 || s.indices.empty())
        return 1.0;
    const glm::dvec3 axis = glm::normalize(glm::dvec3(directionToSun));
    const glm::dvec3 helper = std::abs(axis.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
    const glm::dvec3 u = glm::normalize(glm::cross(helper, axis)), v = glm::cross(axis, u);
    const double radius = std::tan(0.5 * angularDiameterDeg * M_PI / 180.0);
    std::vector<glm::dvec3> rays;
    for (int i = 0; i < samples; ++i) {
        const double r = radius * std::sqrt((i + 0.5) / samples), phi = i * 2.399963229728653;
        rays.push_back(glm::normalize(axis + r * (std::cos(phi) * u + std::sin(phi) * v)));
    }
    std::vector<bool> blocked(rays.size(), false);
    size_t blockedCount = 0;
    const glm::dvec3 o(cameraWorld);
    // A triangle can block a ray only if its bounding sphere reaches into the disc's cone (half angle
    // atan(radius), with a small margin for the rounding of the sphere test).
    const double coneHalfRad = std::atan(radius) + 1e-6;
    for (const scene::MeshInstance& inst : s.instances) {
        const glm::dmat4 m(inst.worldFromMesh);
        const scene::Mesh& mesh = s.meshes[inst.mesh];
        for (uint32_t p = 0; p < mesh.primitiveCount; ++p) {
            const scene::Primitive& prim = s.primitives[mesh.firstPrimitive + p];
            for (uint32_t k = 0; k + 2 < prim.indexCount; k += 3) {
                glm::dvec3 tri[3];
                for (int j = 0; j < 3; ++j) {
                    const glm::vec3& pos = s.vertices[prim.firstVertex + s.indices[prim.firstIndex + k + j]].position;
                    tri[j] = glm::dvec3(m * glm::dvec4(glm::dvec3(pos), 1.0));
                }
                const glm::dvec3 centre = (tri[0] + tri[1] + tri[2]) / 3.0;
                const double sphere = std::sqrt(std::max({glm::dot(tri[0] - centre, tri[0] - centre),
                                                          glm::dot(tri[1] - centre, tri[1] - centre),
                                                          glm::dot(tri[2] - centre, tri[2] - centre)}));
                const glm::dvec3 toCentre = centre - o;
                const double distance = glm::length(toCentre);
                if (distance > sphere) {
                    const double offAxisRad = std::acos(std::clamp(glm::dot(toCentre, axis) / distance, -1.0, 1.0));
                    if (offAxisRad - std::asin(sphere / distance) > coneHalfRad)
                        continue;
                }
                for (size_t r = 0; r < rays.size(); ++r)
                    if (!blocked[r] && hits(o, rays[r], tri[0], tri[1], tri[2])) {
                        blocked[r] = true;
                        ++blockedCount;
                    }
                if (blockedCount == rays.size())
                    return 0.0;
            }
        }
    }
    int open = 0;
    for (bool b : blocked)
        open += !b;
    return double(open) / double(rays.size());
}

} // namespace fl::render
