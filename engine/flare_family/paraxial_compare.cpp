#include "flare_family/paraxial_compare.h"

#include "flare/flare_lens.h"
#include "flare_family/traced_ghost.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fl::flare_family {

ImageMoments imageMoments(const std::vector<float>& rgba, int w, int h, double pw, double ph) {
    double s = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const float* p = &rgba[(size_t(j) * w + i) * 4];
            const double v = (double(p[0]) + p[1] + p[2]) / 3.0;
            const double x = (i + 0.5) * pw - 0.5 * w * pw, y = 0.5 * h * ph - (j + 0.5) * ph;
            s += v, sx += v * x, sy += v * y, sxx += v * (x * x + y * y);
        }
    ImageMoments m;
    m.energyMm2 = s * pw * ph;
    if (s <= 0.0) return m;
    m.centroidMm = {sx / s, sy / s};
    m.extentMm = std::sqrt(std::max(0.0, sxx / s - glm::dot(m.centroidMm, m.centroidMm)));
    return m;
}

namespace {
struct ApertureMoments {
    double area = 0.0, meanR2 = 0.0; // in stop radii
};
ApertureMoments apertureMoments(const flare::ApertureSettings& a) {
    const int n = 512;
    const std::vector<float> field = flare::apertureField(a, n);
    const double texel = 2.0 * flare::kApertureDomain / n;
    const double edge = std::max(a.softness, texel);
    double s = 0.0, sr2 = 0.0;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const double t = std::clamp(0.5 - field[size_t(j) * n + i] / edge, 0.0, 1.0);
            const double x = -flare::kApertureDomain + (i + 0.5) * texel, y = -flare::kApertureDomain + (j + 0.5) * texel;
            s += t, sr2 += t * (x * x + y * y);
        }
    return {s * texel * texel, s > 0.0 ? sr2 / s : 0.0};
}
} // namespace

ImageMoments paraxialMoments(const ParaxialGhostSet& set, const ParaxialGhost& g, const glm::dvec2& slope,
                             const flare::ApertureSettings& aperture) {
    const ApertureMoments am = apertureMoments(aperture);
    ImageMoments m;
    if (!g.valid) return m;
    double e = 0.0, r2 = 0.0;
    glm::dvec2 c(0.0);
    std::vector<glm::dvec2> centres;
    std::vector<double> energies, rms2;
    for (size_t k = 0; k < g.ratio.size(); ++k) {
        const double w = (set.weights[k].x + set.weights[k].y + set.weights[k].z) / 3.0;
        const double rMm = std::abs(g.scale[k]) * set.stopRadiusMm;
        // A ghost bounded by a lens rim is a disc (area pi, mean r^2 1/2 in its radii), else the iris's shape.
        const bool iris = g.stopLimited[k];
        const double area = iris ? am.area : std::numbers::pi, meanR2 = iris ? am.meanR2 : 0.5;
        const double ek = w * g.ratio[k] * rMm * rMm * area;
        // Photograph orientation: minus the sensor position.
        const glm::dvec2 ck = -g.centerRatio[k] * set.directImagePerSlopeMm * slope;
        centres.push_back(ck), energies.push_back(ek), rms2.push_back(rMm * rMm * meanR2);
        e += ek, c += ek * ck;
    }
    m.energyMm2 = e;
    if (e == 0.0) return m;
    c /= e;
    for (size_t k = 0; k < centres.size(); ++k) r2 += energies[k] * (rms2[k] + glm::dot(centres[k] - c, centres[k] - c));
    m.centroidMm = c;
    m.extentMm = std::sqrt(std::max(0.0, r2 / e));
    return m;
}

std::vector<ParaxialComparison> compareParaxialWithTraced(const optics::Lens& lensAsWritten,
                                                          const std::vector<double>& angles,
                                                          const ParaxialCompareSettings& settings) {
    const optics::Lens lens = flare::lensAtFNumber(lensAsWritten, settings.fNumber);
    const ParaxialGhostSet all = paraxialGhosts(lens, settings.wavelengths, settings.ghosts);
    std::vector<ParaxialGhost> chosen;
    for (const ParaxialGhost& g : all.ghosts)
        if (g.valid) chosen.push_back(g);
    if (settings.ghosts.empty()) {
        // The brightest by paraxial energy (beam area at the entrance times R T).
        std::vector<std::pair<double, size_t>> order;
        for (size_t i = 0; i < chosen.size(); ++i)
            order.push_back({paraxialMoments(all, chosen[i], {0, 0}, settings.aperture).energyMm2, i});
        std::sort(order.begin(), order.end(), [](auto& a, auto& b) { return a.first > b.first; });
        std::vector<ParaxialGhost> top;
        for (size_t i = 0; i < order.size() && int(i) < settings.top; ++i) top.push_back(chosen[order[i].second]);
        chosen = top;
    }
    optics::ApertureShape shape;
    shape.blades = settings.aperture.blades;
    shape.rotationDeg = settings.aperture.rotationDeg;
    std::vector<ParaxialComparison> out;
    for (double angle : angles) {
        const glm::dvec3 light = flare::lightFromSunAngles(angle, 0.0);
        const glm::dvec2 slope(light.x / light.z, light.y / light.z);
        for (const ParaxialGhost& g : chosen) {
            // The paraxial entrance pupil at the d line's bin (the middle wavelength).
            const size_t mid = g.pupilRadiusMm.size() / 2;
            const TracedGhost traced =
                traceGhostMoments(lens, g.ghost, all.wavelengthsNm, all.weights, light, shape, settings.grid,
                                  settings.pilotGrid, g.pupilShiftPerSlopeMm[mid] * slope, g.pupilRadiusMm[mid]);
            ParaxialComparison c;
            c.ghost = g.ghost;
            c.sunAngleDeg = angle;
            c.traced = traced.passing;
            c.paraxial = paraxialMoments(all, g, slope, settings.aperture);
            c.centroidErrorMm = glm::length(c.paraxial.centroidMm - c.traced.centroidMm);
            c.centroidErrorRel = c.traced.extentMm > 0.0 ? c.centroidErrorMm / c.traced.extentMm : 0.0;
            c.extentError = c.traced.extentMm > 0.0 ? c.paraxial.extentMm / c.traced.extentMm - 1.0 : 0.0;
            c.energyError = c.traced.energyMm2 > 0.0 ? c.paraxial.energyMm2 / c.traced.energyMm2 - 1.0 : 0.0;
            for (double h : g.maxRelativeHeight) c.maxRelativeHeight = std::max(c.maxRelativeHeight, h);
            c.clippedFraction = traced.clippedFraction;
            c.clipped = traced.clippedFraction > settings.maxClippedFraction;
            c.outsidePupilFraction = traced.outsidePupilFraction;
            c.otherBranch = traced.outsidePupilFraction > settings.maxClippedFraction;
            for (double v : g.marginalIncidenceRad) c.marginalIncidenceRad = std::max(c.marginalIncidenceRad, v);
            for (bool iris : g.stopLimited) c.irisLimited = c.irisLimited && iris;
            out.push_back(c);
        }
    }
    return out;
}

} // namespace fl::flare_family
