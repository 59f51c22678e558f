#pragma once
// Image-based ambient light on the CPU, ready for upload: the GGX-prefiltered radiance of an equirectangular
// environment as a mip chain (split-sum, Karis 2013: mip k holds roughness k / (levels - 1)), its diffuse
// irradiance as 9 spherical-harmonic coefficients (Ramamoorthi and Hanrahan 2001), and the procedural sky
// baked into an environment when no map is given.
// Direction convention (shared with shaders/pbr.frag): u = atan2(x, -z) / 2pi + 0.5, v = acos(y) / pi.

#include "scene/environment.h"

#include <array>

#include <glm/vec3.hpp>

namespace fl::scene {

glm::vec3 equirectDirection(double u, double v);

struct PrefilteredLevel {
    uint32_t width = 0, height = 0;
    float roughness = 0.0f;
    std::vector<float> rgba; // RGBA32F, rows top first
};

struct PrefilteredEnvironment {
    std::vector<PrefilteredLevel> levels;
};

PrefilteredEnvironment prefilterGgx(const EnvironmentMap& env, uint32_t baseWidth = 256, uint32_t levelCount = 6,
                                    uint32_t samplesPerTexel = 64);

// Coefficients k_i of E(n) = k0 + k1 y + k2 z + k3 x + k4 xy + k5 yz + k6 (3z^2 - 1) + k7 xz + k8 (x^2 - y^2):
// the irradiance (lux per unit radiance of the map) of a surface with normal n.
std::array<glm::vec3, 9> irradianceSh9(const EnvironmentMap& env);

// The sky of shaders/sky.frag (without the sun disc): mix(horizon, zenith, sqrt(y)) above the horizon,
// horizon / 4 below, in nits.
EnvironmentMap makeSkyEnvironment(const glm::vec3& zenithNits, const glm::vec3& horizonNits, uint32_t width = 256);

EnvironmentMap makeUniformEnvironment(const glm::vec3& radiance, uint32_t width = 64);

} // namespace fl::scene
