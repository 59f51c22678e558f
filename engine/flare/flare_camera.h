#pragma once
// Where the scene's camera and the lens meet. The camera's forward is the lens axis and view space is lens
// space (x right, y up, z backward = toward the sensor), so the sun's light direction in lens space is minus
// the view-space direction toward the sun. The frame shows the full sensor width; its height is the width
// times the frame's aspect (a 1280x720 frame is a 16:9 crop of a 36x24 sensor: 36 x 20.25 mm), so the
// vertical field of view follows from the paraxial EFL: 2 atan(frame height / (2 EFL)).
// Energy: a scene pixel holds pre-exposed radiance L * exposure, and a lens of working f-number N turns
// radiance into sensor irradiance E = pi L / (4 N^2); a ghost of irradiance ratio g under a sun of
// illuminance E_sun therefore shows as the radiance g E_sun 4 N^2 / pi (docs/FLARE.md).

#include "flare/flare_renderer.h"
#include "render/renderer.h"

namespace fl::flare {

struct LensCamera {
    double eflMm = 0.0;
    double workingFNumber = 0.0;
    double frameWidthMm = 0.0, frameHeightMm = 0.0;
    double verticalFovDeg = 0.0;
};
// Throws UserError when the lens has no paraxial power.
LensCamera lensCamera(const optics::Lens& lens, uint32_t frameWidth, uint32_t frameHeight);

// 4 N^2 / pi: the radiance that gives a unit sensor irradiance.
double radiancePerIrradiance(double workingFNumber);

// The view-space direction toward the sun and the lens-space light direction for the settings.
glm::dvec3 lightDirectionLens(const render::FrameSettings& settings);
// The flare draws a light only when the cosine of its angle to the lens axis exceeds this (the renderer's
// grazing-incidence cut, about 88.85 degrees); a sun further off (behind the camera) draws no ghosts.
inline constexpr double kFlareMinLightCosine = 0.02;
// The world direction toward a sun at angles (x, y) from the camera's axis (the reference's convention:
// toward (tan x, tan y, -1) in view space). Up to 180 degrees: past 90 the sun is behind the camera,
// along (sin x cos y, cos x sin y, -cos x cos y); undefined for x and y both +-90.
glm::vec3 sunWorldFromAngles(const render::Camera& camera, double sunXDeg, double sunYDeg);

// The light direction turned by `deg` further off the axis in its own plane (a dragged sun, a capture's
// next frame); on the axis it turns toward +x.
glm::dvec3 tiltLightDirection(const glm::dvec3& light, double deg);

// The flare pass input of a frame: light direction, sun scale in pre-exposed radiance, frame coverage.
FlareFrameInput flareFrameInput(const LensCamera& camera, const render::FrameSettings& settings);

} // namespace fl::flare
