#pragma once
// The sun's shadow map view: an orthographic projection along the light over the scene's bounding
// sphere. No Vulkan here, so the matrix can be tested on the CPU.

#include "scene/scene.h"

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace fl::render {

// Clip from world for a light whose direction toward the light is `towardLightWorld` (any length >
// 0). The view's up vector is chosen from that same direction, so a light straight up or down gives
// a finite matrix (lookAt with up parallel to the view direction divides by zero).
glm::mat4 shadowClipFromWorld(const scene::Bounds& sceneBounds, const glm::vec3& towardLightWorld);

} // namespace fl::render
