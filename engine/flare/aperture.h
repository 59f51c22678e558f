#pragma once
// The aperture as the flare fragment shader sees it: a signed field over the stop plane in units of the
// stop's semi-aperture (0 on the edge, negative inside), on [-1.25, 1.25]^2 (kApertureDomain).
// Procedural: `blades` straight blades whose corners lie on the unit circle (the reference's ApertureShape:
// the field is max_k (p . n_k) / cos(pi / blades) - 1), or a circle for blades 0; corners rounded by a smooth
// maximum; curved blades by a bulge and a sine ripple along each edge. An image file (white = open) may
// replace it; it covers the stop's square [-1, 1]^2.

#include "flare_shared.h"

#include <string>
#include <vector>

namespace fl::flare {

inline constexpr double kApertureDomain = FL_FLARE_APERTURE_DOMAIN; // shared with the shaders

struct ApertureSettings {
    int blades = 0;              // 0: circular, else >= 3
    double rotationDeg = 0.0;    // first corner from +x (as optics::ApertureShape)
    double cornerRounding = 0.0; // 0 sharp .. 1 strongly rounded
    double bladeCurvature = 0.0; // outward bulge of each blade, in stop radii at the middle of an edge
    double rippleAmplitude = 0.0; // sine ripple along each edge, in stop radii
    double rippleCycles = 3.0;   // ripple periods along one edge
    double softness = 0.0;       // edge width in stop radii (a stand-in for diffraction); 0: one pixel
    std::string imagePath;       // PNG; replaces the procedural shape
    bool operator==(const ApertureSettings&) const = default;
};

// Throws UserError for a bad setting or image.
void validateAperture(const ApertureSettings& settings);
// size x size floats, row 0 at y = -kApertureDomain.
std::vector<float> apertureField(const ApertureSettings& settings, int size);
// The field at one point (procedural shapes), for tests.
double apertureFieldAt(const ApertureSettings& settings, double x, double y);

} // namespace fl::flare
