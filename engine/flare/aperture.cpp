#include "flare/aperture.h"

#include "capture/image_io.h"
#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fl::flare {

void validateAperture(const ApertureSettings& s) {
    if (s.blades != 0 && (s.blades < 3 || s.blades > 64)) throwUserError("--aperture-blades must be 0 (circular) or 3..64");
    if (!std::isfinite(s.rotationDeg)) throwUserError("--aperture-rotation must be finite");
    if (!(s.cornerRounding >= 0.0 && s.cornerRounding <= 1.0)) throwUserError("--aperture-rounding must be 0..1");
    if (!(std::abs(s.bladeCurvature) <= 0.5)) throwUserError("--aperture-curvature must be -0.5..0.5");
    if (!(std::abs(s.rippleAmplitude) <= 0.2)) throwUserError("--aperture-ripple must be -0.2..0.2");
    if (!(s.rippleCycles >= 0.0 && s.rippleCycles <= 64.0)) throwUserError("aperture ripple cycles must be 0..64");
    if (!(s.softness >= 0.0 && s.softness <= 0.5)) throwUserError("--aperture-softness must be 0..0.5");
}

double apertureFieldAt(const ApertureSettings& s, double x, double y) {
    if (s.blades < 3) return std::hypot(x, y) - 1.0;
    const double pi = std::numbers::pi;
    const double apothem = std::cos(pi / s.blades);
    const double halfEdge = std::sin(pi / s.blades);
    const double rot = s.rotationDeg * pi / 180.0;
    // Per blade: distance past its edge line, in units of the apothem (the reference's measure), with the
    // bulge and ripple moving the edge along its normal.
    const double sharpness = s.cornerRounding > 0.0 ? 4.0 / (0.02 + 0.3 * s.cornerRounding) : 0.0;
    double worst = -INFINITY, sumExp = 0.0;
    std::vector<double> e(static_cast<size_t>(s.blades));
    for (int k = 0; k < s.blades; ++k) {
        const double a = rot + (2.0 * k + 1.0) * pi / s.blades;
        const double along = (-x * std::sin(a) + y * std::cos(a)) / halfEdge; // -1..1 between the corners
        const double t = std::clamp(along, -1.0, 1.0);
        const double offset = s.bladeCurvature * (1.0 - t * t) + s.rippleAmplitude * std::sin(pi * s.rippleCycles * t);
        e[size_t(k)] = ((x * std::cos(a) + y * std::sin(a)) - offset) / apothem - 1.0;
        worst = std::max(worst, e[size_t(k)]);
    }
    if (sharpness <= 0.0) return worst;
    for (double v : e) sumExp += std::exp(sharpness * (v - worst));
    return worst + std::log(sumExp) / sharpness; // smooth maximum: rounded corners
}

std::vector<float> apertureField(const ApertureSettings& s, int size) {
    validateAperture(s);
    std::vector<float> field(size_t(size) * size_t(size));
    const double texel = 2.0 * kApertureDomain / size;
    if (!s.imagePath.empty()) {
        const PngImage png = readPng(s.imagePath);
        if (png.width < 2 || png.height < 2) throwUserError(s.imagePath + ": the aperture image is too small");
        for (int j = 0; j < size; ++j)
            for (int i = 0; i < size; ++i) {
                const double x = -kApertureDomain + (i + 0.5) * texel, y = -kApertureDomain + (j + 0.5) * texel;
                double open = 0.0;
                if (std::abs(x) <= 1.0 && std::abs(y) <= 1.0) {
                    // Image row 0 at the top (+y).
                    const int px = std::clamp(int((x + 1.0) * 0.5 * png.width), 0, png.width - 1);
                    const int py = std::clamp(int((1.0 - y) * 0.5 * png.height), 0, png.height - 1);
                    const uint8_t* p = &png.rgba8[(size_t(py) * size_t(png.width) + size_t(px)) * 4];
                    open = (0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]) / 255.0;
                }
                field[size_t(j) * size_t(size) + size_t(i)] = float((0.5 - open) * 2.0 * texel);
            }
        return field;
    }
    for (int j = 0; j < size; ++j)
        for (int i = 0; i < size; ++i) {
            const double x = -kApertureDomain + (i + 0.5) * texel, y = -kApertureDomain + (j + 0.5) * texel;
            field[size_t(j) * size_t(size) + size_t(i)] = float(apertureFieldAt(s, x, y));
        }
    return field;
}

} // namespace fl::flare
