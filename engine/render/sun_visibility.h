#pragma once
// How much of the sun's disc the camera sees past the scene's geometry: rays from the camera toward
// points spread evenly over the disc (a Fibonacci spiral), tested against the scene's triangles on the CPU
// (Moller-Trumbore). Every flare part of the sun (the ray-traced ghosts, the starburst, the screen-space
// sprites) scales by this one fraction (render::SunSky::visibleFraction), so a sun half behind an edge dims
// them all alike, whatever the frame size. Only triangles whose bounding sphere reaches into the cone of
// the disc are tested ray by ray, so the cost is one sphere test per triangle plus the few near the sun.

#include "scene/scene.h"

#include <glm/vec3.hpp>

namespace fl::render {

// 1024 rays: the fraction of a disc cut by a straight edge is then within 0.006 of the exact segment area
// at every position and direction of the edge (docs/FLARE.md, "Sun visibility").
inline constexpr int kSunVisibilityRays = 1024;

// Fraction in [0, 1]; `samples` rays over the disc (a fixed pattern: deterministic).
double sunVisibleFraction(const scene::Scene& scene, const glm::vec3& cameraWorld, const glm::vec3& directionToSun,
                          double angularDiameterDeg, int samples = kSunVisibilityRays);

} // namespace fl::render
