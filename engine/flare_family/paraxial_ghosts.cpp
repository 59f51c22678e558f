#include "flare_family/paraxial_ghosts.h"

#include "flare/flare_lens.h"
#include "optics/coating.h"
#include "optics/paraxial.h"
#include "optics/spectrum.h"

#include <algorithm>
#include <cmath>

namespace fl::flare_family {

namespace {

using optics::paraxialCurvature;

struct Ray {
    double y = 0.0, u = 0.0;
};

struct PathResult {
    Ray sensor;
    std::vector<double> heights;     // y at each clear aperture met (stop crossings included), in path order
    std::vector<double> semis;       // that aperture's semi-aperture
    std::vector<bool> isStop;
    double maxIncidence = 0.0;       // largest |u + y c| (paraxial angle of incidence) over the steps
    double transmission = 1.0;       // product of T (and R at the two reflections)
};

// Traces one paraxial ray along `path` from z = 0 (first vertex, in air) to the sensor.
PathResult trace(const optics::Lens& lens, const std::vector<optics::PathStep>& path, Ray r, double lambdaNm,
                 bool energy) {
    PathResult out;
    const std::vector<double> z = lens.vertexZMm();
    double zNow = 0.0;
    bool forward = true;
    double n = 1.0; // medium the ray is in
    for (const optics::PathStep& step : path) {
        const optics::Surface& s = lens.surfaces[size_t(step.surface)];
        r.y += r.u * (z[size_t(step.surface)] - zNow);
        zNow = z[size_t(step.surface)];
        if (s.semiApertureMm > 0.0) {
            out.heights.push_back(r.y);
            out.semis.push_back(s.semiApertureMm);
            out.isStop.push_back(s.isStop());
        }
        if (s.isStop()) continue;
        const double c = paraxialCurvature(s);
        out.maxIncidence = std::max(out.maxIncidence, std::abs(r.u + r.y * c));
        if (step.reflect) {
            r.u = -r.u - 2.0 * c * r.y;
            if (energy) out.transmission *= optics::surfaceReflectance(lens, step.surface, !forward, 1.0, lambdaNm);
            forward = !forward;
            continue;
        }
        const double n2 = forward ? s.mediumAfter.iorAt(lambdaNm) : lens.mediumBefore(step.surface).iorAt(lambdaNm);
        if (energy)
            out.transmission *= 1.0 - optics::surfaceReflectance(lens, step.surface, !forward, 1.0, lambdaNm);
        r.u = (n * r.u - r.y * c * (n2 - n)) / n2;
        n = n2;
    }
    r.y += r.u * (z.back() + lens.sensorGapMm() - zNow);
    out.sensor = r;
    return out;
}

} // namespace

ParaxialGhostSet paraxialGhosts(const optics::Lens& lens, int wavelengths, const std::vector<optics::Ghost>& list) {
    ParaxialGhostSet set;
    const optics::SpectralSamples spectrum =
        flare::ghostSpectralSamples(lens, flare::chooseWavelengthCount(lens, wavelengths));
    set.wavelengthsNm = spectrum.wavelengthsNm;
    set.weights = spectrum.rgbWeights;
    const int stop = lens.stopIndex();
    set.stopRadiusMm = stop >= 0 ? lens.surfaces[size_t(stop)].semiApertureMm : lens.surfaces[0].semiApertureMm;
    const std::vector<optics::PathStep> direct = optics::directPath(lens);
    {
        const PathResult a = trace(lens, direct, {1.0, 0.0}, optics::kDLineNm, false);
        const PathResult b = trace(lens, direct, {0.0, 1.0}, optics::kDLineNm, false);
        double as = 1.0, bs = 0.0;
        for (size_t i = 0; i < a.heights.size(); ++i)
            if (a.isStop[i]) as = a.heights[i], bs = b.heights[i];
        set.directImagePerSlopeMm = b.sensor.y - a.sensor.y * bs / as;
    }
    const std::vector<optics::Ghost> ghosts = list.empty() ? optics::enumerateGhosts(lens) : list;
    for (const optics::Ghost& g : ghosts) {
        ParaxialGhost pg;
        pg.ghost = g;
        pg.valid = true;
        const std::vector<optics::PathStep> path = optics::ghostPath(lens, g);
        for (size_t k = 0; k < set.wavelengthsNm.size(); ++k) {
            const double lambda = set.wavelengthsNm[k];
            const PathResult a = trace(lens, path, {1.0, 0.0}, lambda, true);
            const PathResult b = trace(lens, path, {0.0, 1.0}, lambda, false);
            // The ghost path's aperture stop: the clear aperture (or stop crossing) that limits the axial
            // beam, i.e. the largest |A_i| / semi-aperture_i (Born and Wolf 4.8; usually the iris).
            size_t lim = 0;
            for (size_t i = 1; i < a.heights.size(); ++i)
                if (std::abs(a.heights[i]) / a.semis[i] > std::abs(a.heights[lim]) / a.semis[lim]) lim = i;
            const double As = a.heights.empty() ? 1.0 : a.heights[lim];
            const double Bs = b.heights.empty() ? 0.0 : b.heights[lim];
            const double semi = a.heights.empty() ? set.stopRadiusMm : a.semis[lim];
            const double Ag = a.sensor.y, Bg = b.sensor.y;
            if (std::abs(As) < 1e-9 || std::abs(Ag) < 1e-9 || !std::isfinite(Ag) || !std::isfinite(Bg)) {
                pg.valid = false;
                break;
            }
            const double centre = Bg - Ag * Bs / As;
            pg.centerRatio.push_back(centre / set.directImagePerSlopeMm);
            pg.scale.push_back(Ag / As * semi / set.stopRadiusMm);
            pg.stopLimited.push_back(a.heights.empty() || a.isStop[lim]);
            // The entrance pupil (at the first vertex): the beam of slope t enters within semi / |A_s| of
            // -B_s t / A_s.
            pg.pupilRadiusMm.push_back(semi / std::abs(As));
            pg.pupilShiftPerSlopeMm.push_back(-Bs / As);
            pg.ratio.push_back(a.transmission / (Ag * Ag));
            // The next most restrictive aperture, relative to the limiting one (on axis <= 1 by construction;
            // near 1 the ghost is vignetted as soon as the light leaves the axis).
            double next = 0.0;
            for (size_t i = 0; i < a.heights.size(); ++i)
                if (i != lim) next = std::max(next, std::abs(a.heights[i]) / a.semis[i] * semi / std::abs(As));
            pg.maxRelativeHeight.push_back(next);
            // The marginal ray (entrance height semi / |A_s|, parallel): its largest angle of incidence.
            pg.marginalIncidenceRad.push_back(a.maxIncidence * semi / std::abs(As));
            pg.peakRgb += set.weights[k] * pg.ratio.back();
        }
        set.ghosts.push_back(pg);
    }
    return set;
}

} // namespace fl::flare_family
