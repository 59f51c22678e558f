#include "optics/ghost_magnification.h"

#include "optics/paraxial.h"
#include "optics/trace.h"

#include <cmath>

namespace fl::optics {
namespace {

struct Landing {
    bool ok = false;
    double sensorXMm = 0.0, stopXMm = 0.0;
};

// A ray in the x-z plane from x0 on a plane 1 mm before the first vertex at angle u: where it meets the
// stop (first crossing) and the sensor.
Landing land(const TraceContext& ctx, const std::vector<PathStep>& path, size_t stopStep, double x0Mm, double u) {
    Ray ray;
    ray.position = {x0Mm, 0.0, -1.0};
    ray.direction = glm::normalize(glm::dvec3(std::tan(u), 0.0, 1.0));
    std::vector<glm::dvec3> points;
    TraceOptions options;
    options.throughput = false;
    options.points = &points;
    const TraceResult r = tracePath(ctx, path, ray, options);
    Landing l;
    if (!r.ok() || points.size() != path.size() + 1) return l;
    l.ok = true;
    l.sensorXMm = r.ray.position.x;
    l.stopXMm = points[stopStep].x;
    return l;
}

} // namespace

double ghostImageShiftMmPerRad(const Lens& lens, const Ghost* ghost, double wavelengthNm) {
    const std::vector<PathStep> path = ghost ? ghostPath(lens, *ghost) : directPath(lens);
    const int stop = apertureStopIndex(lens, wavelengthNm);
    size_t stopStep = 0;
    while (stopStep < path.size() && path[stopStep].surface != stop) ++stopStep;
    const TraceContext ctx = makeTraceContext(lens, wavelengthNm);
    // A hair off the axis: heights of 1e-4 of the front clear aperture, angles of 1e-5 rad; central
    // differences cancel the constant bend of an axicon term and keep the result linear.
    const double h = 1e-4 * lens.surfaces.front().semiApertureMm, e = 1e-5;
    const Landing yp = land(ctx, path, stopStep, h, 0.0), ym = land(ctx, path, stopStep, -h, 0.0);
    const Landing up = land(ctx, path, stopStep, 0.0, e), um = land(ctx, path, stopStep, 0.0, -e);
    if (!yp.ok || !ym.ok || !up.ok || !um.ok) return 0.0;
    const double a = (yp.sensorXMm - ym.sensorXMm) / (2.0 * h), as = (yp.stopXMm - ym.stopXMm) / (2.0 * h);
    const double b = (up.sensorXMm - um.sensorXMm) / (2.0 * e), bs = (up.stopXMm - um.stopXMm) / (2.0 * e);
    const double m = std::abs(as) > 1e-9 ? b - a * bs / as : b;
    return std::isfinite(m) ? std::abs(m) : 0.0;
}

} // namespace fl::optics
