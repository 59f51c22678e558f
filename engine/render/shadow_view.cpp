#include "render/shadow_view.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace fl::render {

glm::mat4 shadowClipFromWorld(const scene::Bounds& sceneBounds, const glm::vec3& towardLightWorld) {
    const glm::vec3 c = sceneBounds.center();
    const float r = std::max(0.5f * glm::length(sceneBounds.max - sceneBounds.min), 0.01f);
    const glm::vec3 dir = glm::normalize(towardLightWorld);
    const glm::vec3 up = std::abs(dir.y) > 0.99f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    const glm::mat4 view = glm::lookAtRH(c + dir * (2.0f * r), c, up);
    const glm::mat4 proj = glm::orthoRH_ZO(-r, r, -r, r, 0.0f, 4.0f * r);
    return proj * view;
}

} // namespace fl::render
