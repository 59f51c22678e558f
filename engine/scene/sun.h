#pragma once
// The sun: the light marked as the sun (named "sun" or extras flarelab_sun: true), otherwise the
// brightest directional light. What the sky, the shadow map and the lens-flare work consume.

#include "scene/scene.h"

#include <glm/vec3.hpp>

namespace fl::scene {

struct SunInfo {
    glm::vec3 directionToSun{0.0f, 1.0f, 0.0f}; // world, unit: opposite to the light's direction
    float illuminanceLux = 0.0f;                // at normal incidence; the colour carries no extra scale
    glm::vec3 colorLinear{1.0f};                // linear Rec.709
    float angularDiameterDeg = 0.53f;
    float radianceNits = 0.0f;                  // disc luminance E / (2 pi (1 - cos(half angle)))
    int32_t light = -1;                         // into Scene::lights
    bool present = false;
};

// The disc radiance is for the white part: multiply by colorLinear for the disc colour.
SunInfo findSun(const Scene& scene, float angularDiameterDeg = 0.53f);

} // namespace fl::scene
