#include "render/camera.h"

#include <glm/gtc/matrix_transform.hpp>

namespace fl::render {

glm::mat4 viewFromWorld(const Camera& c) { return glm::lookAtRH(c.positionWorld, c.targetWorld, c.upWorld); }

glm::mat4 clipFromView(const Camera& c, float aspect) {
    // Reverse-Z infinite projection: z_clip = near, w_clip = -z_view, so depth = near / -z_view.
    float f = 1.0f / std::tan(glm::radians(c.verticalFovDeg) * 0.5f);
    glm::mat4 m(0.0f);
    m[0][0] = f / aspect;
    m[1][1] = -f; // Vulkan clip space has y pointing down
    m[2][3] = -1.0f;
    m[3][2] = c.nearMeters;
    return m;
}

glm::mat4 clipFromWorld(const Camera& c, float aspect) { return clipFromView(c, aspect) * viewFromWorld(c); }

} // namespace fl::render
