#pragma once
// A pinhole camera for the scene passes: world from camera by position/target/up, reverse-Z infinite
// perspective, Vulkan clip space (y down, depth 1 at the near plane, 0 at infinity).

#include <glm/glm.hpp>

namespace fl::render {

struct Camera {
    glm::vec3 positionWorld{0.0f, 1.0f, 5.0f};
    glm::vec3 targetWorld{0.0f, 1.0f, 0.0f};
    glm::vec3 upWorld{0.0f, 1.0f, 0.0f};
    float verticalFovDeg = 45.0f;
    float nearMeters = 0.05f;
};

glm::mat4 viewFromWorld(const Camera& camera);
glm::mat4 clipFromView(const Camera& camera, float aspect);
glm::mat4 clipFromWorld(const Camera& camera, float aspect);

} // namespace fl::render
