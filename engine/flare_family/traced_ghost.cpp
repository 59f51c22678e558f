#include "flare_family/traced_ghost.h"

#include "flare/flare_lens.h"

#include <algorithm>
#include <cmath>

namespace fl::flare_family {

namespace {

struct Accumulator {
    double s = 0.0, sx = 0.0, sy = 0.0, sr2 = 0.0;
    void add(double w, double x, double y) { s += w, sx += w * x, sy += w * y, sr2 += w * (x * x + y * y); }
    ImageMoments moments(double cellAreaMm2) const {
        ImageMoments m;
        m.energyMm2 = s * cellAreaMm2;
        if (s <= 0.0) return m;
        m.centroidMm = {sx / s, sy / s};
        m.extentMm = std::sqrt(std::max(0.0, sr2 / s - glm::dot(m.centroidMm, m.centroidMm)));
        return m;
    }
};

struct Box {
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    bool empty() const { return !(x0 <= x1); }
};

// A ray passes the stop when every crossing lies inside its opening. Rays that end before the sensor
// (missed surface, TIR) are judged by the crossings they reached: they are lost to the lens, not to the stop.
bool throughStop(const optics::TraceResult& r, const optics::Lens& lens, const optics::Ghost& g) {
    const int expected = optics::crossesStopThrice(lens, g) ? 3 : (lens.stopIndex() >= 0 ? 1 : 0);
    if (r.maxStopRelative > 1.0) return false;
    return r.ok() ? true : r.stopCrossings == expected;
}

} // namespace

TracedGhost traceGhostMoments(const optics::Lens& lens, const optics::Ghost& ghost,
                              const std::vector<double>& wavelengthsNm, const std::vector<glm::dvec3>& weights,
                              const glm::dvec3& light, const optics::ApertureShape& aperture, int grid,
                              int pilotGrid, glm::dvec2 pupilCentreMm, double pupilRadiusMm) {
    const std::vector<optics::PathStep> path = optics::ghostPath(lens, ghost);
    std::vector<optics::TraceContext> contexts;
    for (double lambda : wavelengthsNm) contexts.push_back(optics::makeTraceContext(lens, lambda, aperture));
    const double z0 = flare::entrancePlaneZMm(lens);
    const glm::dvec3 d = glm::normalize(light);
    // The front clear aperture seen along the light, on the entrance plane.
    const double half = lens.surfaces.front().semiApertureMm * 1.02 + 0.01;
    const double cx = z0 * d.x / d.z, cy = z0 * d.y / d.z;
    Box box;
    {
        const double cell = 2.0 * half / pilotGrid;
        for (const optics::TraceContext& ctx : {contexts.front(), contexts.back()})
            for (int j = 0; j < pilotGrid; ++j)
                for (int i = 0; i < pilotGrid; ++i) {
                    const double x = cx - half + (i + 0.5) * cell, y = cy - half + (j + 0.5) * cell;
                    const optics::TraceResult r = optics::tracePath(ctx, path, {{x, y, z0}, d});
                    if (!throughStop(r, lens, ghost)) continue;
                    box.x0 = std::min(box.x0, x), box.x1 = std::max(box.x1, x);
                    box.y0 = std::min(box.y0, y), box.y1 = std::max(box.y1, y);
                }
        if (box.empty()) return {};
        box.x0 -= 1.5 * cell, box.y0 -= 1.5 * cell, box.x1 += 1.5 * cell, box.y1 += 1.5 * cell;
    }
    TracedGhost out;
    Accumulator stopOnly, passing;
    double through = 0.0, removed = 0.0; // rays through the stop, and those a clear aperture removes
    double outside = 0.0;                // energy of passing rays entering outside 1.5 pupil radii
    const double cw = (box.x1 - box.x0) / grid, ch = (box.y1 - box.y0) / grid;
    for (size_t k = 0; k < contexts.size(); ++k) {
        const double w = (weights[k].x + weights[k].y + weights[k].z) / 3.0;
        for (int j = 0; j < grid; ++j)
            for (int i = 0; i < grid; ++i) {
                const double x = box.x0 + (i + 0.5) * cw, y = box.y0 + (j + 0.5) * ch;
                const optics::TraceResult r = optics::tracePath(contexts[k], path, {{x, y, z0}, d});
                ++out.rays;
                if (!throughStop(r, lens, ghost)) continue;
                through += w;
                if (!r.ok()) {
                    removed += w; // TIR or a missed surface: the bundle is cut there
                    continue;
                }
                // Photograph orientation: minus the sensor position.
                const double px = -r.ray.position.x, py = -r.ray.position.y;
                stopOnly.add(w * r.throughput, px, py);
                if (r.maxRelativeRadius <= 1.0) {
                    passing.add(w * r.throughput, px, py);
                    // Entrance point at the first vertex (z = 0) along the light.
                    const glm::dvec2 atVertex(x - z0 * d.x / d.z, y - z0 * d.y / d.z);
                    if (pupilRadiusMm > 0.0 && glm::length(atVertex - pupilCentreMm) > 1.5 * pupilRadiusMm)
                        outside += w * r.throughput;
                } else
                    removed += w;
            }
    }
    // Energy per ray: its cell of the entrance plane projected across the beam.
    const double cellMm2 = cw * ch * d.z;
    out.stopOnly = stopOnly.moments(cellMm2);
    out.passing = passing.moments(cellMm2);
    // Geometric share (spectrum-weighted ray count, throughput aside) of the rays through the stop that are lost.
    out.clippedFraction = through > 0.0 ? removed / through : 0.0;
    out.outsidePupilFraction = passing.s > 0.0 ? outside / passing.s : 0.0;
    return out;
}

} // namespace fl::flare_family
