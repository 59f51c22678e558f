#pragma once
// The lens cross-section panel of the viewer: the lens to scale in the meridional plane of the light
// (element profiles over their clear apertures, element edges, the stop, the sensor), and a fan of rays of
// one path (a ghost's or the direct one) traced exactly on the CPU (optics/trace.h) for the current light
// direction. A ray that leaves a clear aperture (or the stop's opening) is drawn dimmed from the point where
// it first does, and that point is marked: the ghost's shape is the set of rays that stay inside.
// The geometry is laid out in panel pixels first (layoutLensPanel) so tests can check it without a window.

#include "overlay/overlay.h"

#include "optics/ghosts.h"
#include "optics/lens.h"
#include "optics/trace.h"

#include <glm/glm.hpp>

#include <optional>
#include <vector>

namespace fl::overlay {

struct PanelRect {
    float x = 0, y = 0, w = 0, h = 0; // pixels, top-left corner
};

struct LensPanelSettings {
    glm::dvec3 lightDirectionLens{0.0, 0.0, 1.0}; // unit, toward the sensor (flare::lightDirectionLens)
    std::optional<optics::Ghost> ghost;            // nullopt: the direct path
    int rays = 13;                                 // across the entrance pupil's diameter
    double pupilFraction = 1.0;                    // rays span this fraction of the entrance pupil
    optics::ApertureShape aperture;                // the stop's opening (blades)
    double wavelengthNm = optics::kDLineNm;
};

struct LensPanelRay {
    std::vector<glm::vec2> pointsPx; // start, every surface met, then the sensor
    int leavesAt = -1;               // index into pointsPx of the first point outside an aperture (-1: none)
    bool traced = true;              // false: missed a surface or total internal reflection (drawn to the end)
};

struct LensPanel {
    PanelRect rect;
    double pxPerMm = 1.0;            // the same on both axes: the lens to scale
    double zMinMm = 0.0, yCentreMm = 0.0;
    glm::dvec2 meridianXY{0.0, 1.0}; // the panel's vertical axis in lens x, y (the light's meridian)
    std::vector<std::vector<glm::vec2>> surfaces; // profiles and element edges, pixels
    std::vector<std::vector<glm::vec2>> stop;     // the stop's two blades
    std::vector<glm::vec2> sensor, axis;
    std::vector<LensPanelRay> rays;
    // Lens (z, meridional height) in mm to panel pixels (y grows downward).
    glm::vec2 toPx(double zMm, double heightMm) const {
        return {rect.x + float((zMm - zMinMm) * pxPerMm), rect.y + 0.5f * rect.h - float((heightMm - yCentreMm) * pxPerMm)};
    }
};

// Lays the lens out to fit `rect` (a margin kept) from 10% of the total track in front of the first vertex
// to just past the sensor, and traces the fan. Throws UserError for a lens without power (paraxial pupil).
LensPanel layoutLensPanel(const optics::Lens& lens, const LensPanelSettings& settings, PanelRect rect);
// Draws the panel: a dark background, the lens, the rays (`highlight` colour; dimmed after leaving an
// aperture, with a red mark there) and `title` in its top-left corner.
void drawLensPanel(OverlayBuilder& ov, const LensPanel& panel, const std::string& title, glm::vec4 rayColor);

} // namespace fl::overlay
