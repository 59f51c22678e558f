#pragma once
// Camera controls of the viewer: orbit about the target (left drag), fly (WASD, Q/E down and up, right drag
// turns the view), and the sun dragged across the sky (Shift + left drag or middle drag: the sun goes to the
// direction under the cursor). Pure functions of the camera and the input, so they are easy to reason about.

#include "render/camera.h"

#include <glm/glm.hpp>

namespace fl::app {

// Turns the camera's position about its target: dx, dy in radians (yaw about world up, pitch), pitch kept
// 1 degree away from the poles.
void orbitCamera(render::Camera& camera, double yawRad, double pitchRad);
// Turns the view direction about the camera's position (yaw, pitch in radians), keeping the distance to the target.
void lookAround(render::Camera& camera, double yawRad, double pitchRad);
// Moves position and target along the camera's forward, right and up by (right, up, forward) in metres.
void flyCamera(render::Camera& camera, glm::dvec3 rightUpForwardMeters);
// The world direction through a pixel (x right, y down, pixels) of a frame of `width` x `height`.
glm::vec3 directionThroughPixel(const render::Camera& camera, double xPx, double yPx, double width, double height);

} // namespace fl::app
