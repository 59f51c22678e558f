#pragma once
// The bright lights a frame's flare family draws (starburst, screen-space ghosts): the sun and the scene's
// point, spot and directional lights, each projected into the frame on the CPU (double precision), with the
// pre-exposed irradiance it delivers to the lens. Shared per-frame input of StarburstPass and ScreenGhostPass.
//
// Frame geometry: the scene camera is the lens's camera (flare/flare_camera.h): NDC x = tan(angle_x) /
// tanHalfFovX, so a direction's image lies at NDC * (frame size in mm / 2) on the (photograph-oriented) frame.

#include "render/renderer.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

#include <vector>

namespace fl::flare_family {

struct FlareSource {
    glm::dvec3 irradianceRgb{0.0};  // pre-exposed irradiance at the lens (lux * exposure) per channel
    glm::dvec2 ndc{0.0};            // Vulkan NDC (y down) of the light's image
    double depth = 0.0;             // reverse-Z depth of the light (0 for lights at infinity)
    bool inFront = false;           // in front of the camera (w > 0); false: nothing can be drawn
    bool onScreen = false;          // inside the frame
    bool isSun = false;
    bool visibilityKnown = false;   // the irradiance already holds the visible fraction: not probed
};

struct FlareFamilyFrame {
    std::vector<FlareSource> sources; // at most kMaxFlareSources are drawn (the brightest)
    double tanHalfFovX = 1.0, tanHalfFovY = 1.0;
    double frameWidthMm = 36.0, frameHeightMm = 24.0; // the sensor area the frame covers
    double workingFNumber = 4.0;
    bool offscreenLights = false;     // lights outside the frame still flare (visibility then assumed)
    bool sunDiscInFrame = false;      // the sky draws the sun's disc (its pixels carry the sun's energy)
};

inline constexpr int kMaxFlareSources = 64;

// One source from a world position (point/spot: w = 1) or a direction toward a light at infinity (w = 0).
FlareSource projectSource(const glm::dmat4& clipFromWorld, const glm::dvec4& positionOrDirection,
                          const glm::dvec3& irradianceRgb);

// The sun (settings.sun, unless its illuminance is 0) and every scene light except settings.sunLight:
// point/spot irradiance = colour * candela toward the camera (spot cone of KHR_lights_punctual; IES ignored)
// / d^2 * exposure; directional = colour * lux * exposure. Sorted by brightness, brightest first.
FlareFamilyFrame flareFamilyFrame(const render::FrameSettings& settings, const std::vector<scene::Light>& lights,
                                  VkExtent2D extent, double frameWidthMm, double frameHeightMm,
                                  double workingFNumber);

inline double maxChannel(const glm::dvec3& v) { return glm::max(v.x, glm::max(v.y, v.z)); }

} // namespace fl::flare_family
