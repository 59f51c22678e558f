#pragma once
// How much of the sun's disc the camera sees past the scene's geometry: rays from the camera toward
// points spread over the disc, tested against every triangle of the scene on the CPU (Moller-Trumbore).
// The lens flare of the sun scales with it, so a sun behind a building does not flare.

#include "scene/scene.h"

#include <glm/vec3.hpp>

namespace fl::render {

// Fraction in [0, 1]; `samples` rays over the disc (a fixed Fibonacci pattern: deterministic).
double sunVisibleFraction(const scene::Scene& scene, const glm::vec3& cameraWorld, const glm::vec3& directionToSun,
                          double angularDiameterDeg, int samples = 16);

} // namespace fl::render
