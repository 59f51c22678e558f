#include "flare/flare_camera.h"

#include "optics/paraxial.h"

#include <cmath>
#include <numbers>

namespace fl::flare {

LensCamera lensCamera(const optics::Lens& lens, uint32_t width, uint32_t height) {
    const optics::ParaxialResult p = optics::analyseParaxial(lens);
    LensCamera c;
    c.eflMm = p.eflMm;
    c.workingFNumber = p.workingFNumber > 0.0 ? p.workingFNumber : p.fNumber;
    c.frameWidthMm = lens.sensorWidthMm;
    c.frameHeightMm = lens.sensorWidthMm * double(height) / double(width);
    c.verticalFovDeg = 2.0 * std::atan(0.5 * c.frameHeightMm / std::abs(p.eflMm)) * 180.0 / std::numbers::pi;
    return c;
}

double radiancePerIrradiance(double n) { return 4.0 * n * n / std::numbers::pi; }

glm::dvec3 lightDirectionLens(const render::FrameSettings& s) {
    const glm::dmat3 viewFromWorld3 = glm::dmat3(glm::mat3(render::viewFromWorld(s.camera)));
    const glm::dvec3 toSun = viewFromWorld3 * glm::dvec3(s.sun.directionToSunWorld);
    return -glm::normalize(toSun);
}

glm::vec3 sunWorldFromAngles(const render::Camera& camera, double x, double y) {
    const double r = std::numbers::pi / 180.0;
    // (tan x, tan y, -1) times cos x cos y: the same direction below 90 degrees, and defined past 90 (behind
    // the camera) where the tangents are not: x = 120, y = 0 lies 120 degrees off the axis toward +x.
    const double cx = std::cos(x * r), sx = std::sin(x * r), cy = std::cos(y * r), sy = std::sin(y * r);
    const glm::dvec3 toSunView = glm::normalize(glm::dvec3(sx * cy, cx * sy, -cx * cy));
    const glm::dmat3 worldFromView = glm::transpose(glm::dmat3(glm::mat3(render::viewFromWorld(camera))));
    return glm::vec3(glm::normalize(worldFromView * toSunView));
}

glm::dvec3 tiltLightDirection(const glm::dvec3& light, double deg) {
    const glm::dvec3 l = glm::normalize(light);
    glm::dvec3 away(l.x, l.y, 0.0); // the off-axis direction of the light in the entrance plane
    away = glm::length(away) > 1e-12 ? glm::normalize(away) : glm::dvec3(1.0, 0.0, 0.0);
    const double a = glm::radians(deg);
    // Rotation in the plane of the axis and `away`: the component along the axis and the one off it.
    const double along = l.z, off = glm::dot(l, away);
    return glm::normalize(away * (off * std::cos(a) + along * std::sin(a)) +
                          glm::dvec3(0.0, 0.0, along * std::cos(a) - off * std::sin(a)));
}

FlareFrameInput flareFrameInput(const LensCamera& camera, const render::FrameSettings& s) {
    FlareFrameInput in;
    in.lightDirection = lightDirectionLens(s);
    in.sunScale = glm::dvec3(s.sun.colorLinear) * (s.sun.illuminanceLux * s.sun.visibleFraction * s.exposure *
                                                  radiancePerIrradiance(camera.workingFNumber));
    in.frameWidthMm = camera.frameWidthMm;
    in.frameHeightMm = camera.frameHeightMm;
    in.sunDiameterDeg = s.sun.angularDiameterDeg;
    return in;
}

} // namespace fl::flare
