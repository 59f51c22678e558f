#include "viewer_camera.h"

#include <algorithm>
#include <cmath>

namespace fl::app {
namespace {

glm::dvec3 rotate(glm::dvec3 v, glm::dvec3 axis, double angle) {
    // Rodrigues' rotation formula.
    axis = glm::normalize(axis);
    return v * std::cos(angle) + glm::cross(axis, v) * std::sin(angle) + axis * glm::dot(axis, v) * (1.0 - std::cos(angle));
}

// Rotates `v` by yaw about `up` and pitch about the right axis, keeping it 1 degree from the poles.
glm::dvec3 yawPitch(glm::dvec3 v, glm::dvec3 up, double yaw, double pitch) {
    v = rotate(v, up, yaw);
    const double limit = std::acos(0.0) - glm::radians(1.0);
    const double current = std::asin(std::clamp(glm::dot(glm::normalize(v), up), -1.0, 1.0));
    pitch = std::clamp(current + pitch, -limit, limit) - current;
    const glm::dvec3 right = glm::cross(v, up);
    if (glm::length(right) < 1e-9)
        return v;
    return rotate(v, right, pitch);
}

} // namespace

void orbitCamera(render::Camera& camera, double yawRad, double pitchRad) {
    const glm::dvec3 target(camera.targetWorld), offset = glm::dvec3(camera.positionWorld) - target;
    // Dragging right turns the camera left about the target, so the scene seems to follow the cursor.
    const glm::dvec3 turned = yawPitch(offset, glm::dvec3(camera.upWorld), -yawRad, pitchRad);
    camera.positionWorld = glm::vec3(target + turned);
}

void lookAround(render::Camera& camera, double yawRad, double pitchRad) {
    const glm::dvec3 position(camera.positionWorld), forward = glm::dvec3(camera.targetWorld) - position;
    const glm::dvec3 turned = yawPitch(forward, glm::dvec3(camera.upWorld), -yawRad, -pitchRad);
    camera.targetWorld = glm::vec3(position + turned);
}

void flyCamera(render::Camera& camera, glm::dvec3 m) {
    const glm::dvec3 forward = glm::normalize(glm::dvec3(camera.targetWorld - camera.positionWorld));
    const glm::dvec3 right = glm::normalize(glm::cross(forward, glm::dvec3(camera.upWorld)));
    const glm::dvec3 up = glm::cross(right, forward);
    const glm::vec3 step(right * m.x + up * m.y + forward * m.z);
    camera.positionWorld += step;
    camera.targetWorld += step;
}

glm::vec3 directionThroughPixel(const render::Camera& camera, double xPx, double yPx, double width, double height) {
    const glm::dvec3 forward = glm::normalize(glm::dvec3(camera.targetWorld - camera.positionWorld));
    const glm::dvec3 right = glm::normalize(glm::cross(forward, glm::dvec3(camera.upWorld)));
    const glm::dvec3 up = glm::cross(right, forward);
    const double t = std::tan(glm::radians(double(camera.verticalFovDeg)) * 0.5);
    const double ndcX = 2.0 * xPx / width - 1.0, ndcY = 1.0 - 2.0 * yPx / height;
    return glm::vec3(glm::normalize(forward + right * (ndcX * t * width / height) + up * (ndcY * t)));
}

} // namespace fl::app
