#pragma once
// Exact sequential ray tracing in double precision. A ray follows a list of PathSteps (ghosts.h): at each
// step it meets that surface (the cap nearest the vertex, for rays going either way), then refracts
// (Snell) or reflects. Rays that leave a clear aperture are not stopped, only marked: maxRelativeRadius
// is the largest r / semiAperture over the surfaces met (the stop excluded), and maxStopRelative the
// largest aperture-shape value over every crossing of the stop (1 = on the edge). A ray ends only when it
// misses a surface, meets total internal reflection on a refracting step, or the asphere Newton iteration
// does not converge. Coordinates: mm, z along the axis toward the sensor, first vertex at z = 0.

#include "optics/ghosts.h"
#include "optics/lens.h"

#include <glm/glm.hpp>

#include <vector>

namespace fl::optics {

struct Ray {
    glm::dvec3 position{0.0};
    glm::dvec3 direction{0.0, 0.0, 1.0}; // unit length
};

enum class TraceStatus { Ok, Missed, TotalInternalReflection, NoConvergence };

// The opening of the stop: circular (blades = 0) or a regular polygon of `blades` straight blades whose
// corners lie on the stop's semi-aperture circle, the first corner at rotationDeg from +x.
// relative(x, y) is 1 on the edge: r / R for the circle, max_k (p . n_k) / (R cos(pi / blades)) else.
struct ApertureShape {
    int blades = 0;
    double rotationDeg = 0.0;
    double relative(double xMm, double yMm, double semiApertureMm) const;
};

// Per-wavelength data of a lens, computed once for many rays.
struct TraceContext {
    const Lens* lens = nullptr;
    double wavelengthNm = kDLineNm;
    std::vector<double> vertexZMm;
    std::vector<double> iorBefore, iorAfter; // at wavelengthNm
    double sensorZMm = 0.0;
    ApertureShape aperture;
};
TraceContext makeTraceContext(const Lens& lens, double wavelengthNm, const ApertureShape& aperture = {});

struct TraceOptions {
    bool throughput = true;                // multiply Fresnel/coating R and T along the path
    std::vector<glm::dvec3>* points = nullptr; // when set: every intersection point, then the sensor point
    bool toSensor = true;                   // finish by propagating to the sensor plane
};

struct TraceResult {
    TraceStatus status = TraceStatus::Ok;
    int failedStep = -1;
    Ray ray;                       // at the sensor plane (or at the last surface when !toSensor)
    double maxRelativeRadius = 0.0;
    double maxStopRelative = 0.0;
    int stopCrossings = 0;
    double throughput = 1.0;       // product of T (refraction) and R (reflection), unpolarised
    bool ok() const { return status == TraceStatus::Ok; }
    bool passes() const { return ok() && maxRelativeRadius <= 1.0 && maxStopRelative <= 1.0; }
};

TraceResult tracePath(const TraceContext& ctx, const std::vector<PathStep>& path, Ray ray, const TraceOptions& options = {});

// Low-level pieces, exposed for tests.
// Distance t along the ray to surface i (vertex at zVertex); false when it misses or does not converge.
bool intersectSurface(const Surface& s, double zVertexMm, const Ray& ray, double& t, glm::dvec3& normal,
                      bool& converged);
// Refracts unit direction d at unit normal n from index n1 to n2; false on total internal reflection.
bool refract(const glm::dvec3& d, const glm::dvec3& n, double n1, double n2, glm::dvec3& out);
glm::dvec3 reflect(const glm::dvec3& d, const glm::dvec3& n);

} // namespace fl::optics
