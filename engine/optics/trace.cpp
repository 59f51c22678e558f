#include "optics/trace.h"

#include "optics/coating.h"

#include <cmath>
#include <numbers>

namespace fl::optics {
namespace {

constexpr int kNewtonMaxIterations = 40;
constexpr double kNewtonToleranceMm = 1e-12;
constexpr double kResidualToleranceMm = 1e-9; // |z - sag| at a converged point
constexpr int kBacktrackHalvings = 30;

glm::dvec3 sagNormal(const Surface& s, const glm::dvec3& p) {
    const double r = std::hypot(p.x, p.y);
    if (r == 0.0) return {0.0, 0.0, 1.0};
    const double slope = surfaceSagSlope(s, r);
    return glm::normalize(glm::dvec3(-slope * p.x / r, -slope * p.y / r, 1.0));
}

// The sphere of radius R whose vertex is at the local origin: the root on the cap nearest the vertex
// (pbrt's rule: the closer root for rays going forward into a convex-forward surface, and so on).
bool intersectSphere(double radius, const glm::dvec3& p, const glm::dvec3& d, double& t) {
    const glm::dvec3 oc = p - glm::dvec3(0.0, 0.0, radius);
    const double b = glm::dot(oc, d);
    const double c = glm::dot(oc, oc) - radius * radius;
    const double disc = b * b - c;
    if (disc < 0.0) return false;
    const double q = -b - std::copysign(std::sqrt(disc), b); // stable roots q and c / q
    double t0 = q, t1 = q != 0.0 ? c / q : 0.0;
    if (t0 > t1) std::swap(t0, t1);
    const bool closer = (d.z > 0.0) != (radius < 0.0);
    t = closer ? t0 : t1;
    return true;
}

} // namespace

double ApertureShape::relative(double x, double y, double semiApertureMm) const {
    if (blades < 3) return std::hypot(x, y) / semiApertureMm;
    const double apothem = semiApertureMm * std::cos(std::numbers::pi / blades);
    const double rot = rotationDeg * std::numbers::pi / 180.0;
    double worst = -INFINITY;
    for (int k = 0; k < blades; ++k) {
        // Edge normal halfway between corners k and k+1.
        const double a = rot + (2.0 * k + 1.0) * std::numbers::pi / blades;
        worst = std::max(worst, x * std::cos(a) + y * std::sin(a));
    }
    return std::max(0.0, worst) / apothem;
}

bool intersectSurface(const Surface& s, double zVertexMm, const Ray& ray, double& t, glm::dvec3& normal,
                      bool& converged) {
    converged = true;
    const glm::dvec3 p = ray.position - glm::dvec3(0.0, 0.0, zVertexMm);
    const glm::dvec3& d = ray.direction;
    if (s.kind == SurfaceKind::Flat || s.kind == SurfaceKind::Stop) {
        if (d.z == 0.0) return false;
        t = -p.z / d.z;
        normal = {0.0, 0.0, 1.0};
        return true;
    }
    if (s.kind == SurfaceKind::Spherical) {
        if (!intersectSphere(s.radiusMm, p, d, t)) return false;
        const glm::dvec3 hit = p + t * d;
        normal = glm::normalize(glm::dvec3(0.0, 0.0, s.radiusMm) - hit) * std::copysign(1.0, s.radiusMm);
        return true;
    }
    // Aspheres: Newton on f(t) = z(t) - sag(r(t)), started on the base sphere (or the vertex plane for a
    // flat base). An odd asphere's rho^1 term puts a kink (a cone's tip) in f where the ray crosses the axis,
    // so the derivative there is the one-sided one in the ray's direction and every step is backtracked
    // (halved) while it does not reduce |f|: Newton cannot then cycle across the kink.
    if (s.radiusMm == 0.0 || !intersectSphere(s.radiusMm, p, d, t)) {
        if (d.z == 0.0) return false;
        t = -p.z / d.z;
    }
    auto evaluate = [&](double tAt, double& f, double& df) {
        const glm::dvec3 q = p + tAt * d;
        const double r = std::hypot(q.x, q.y);
        const double sag = surfaceSagMm(s, r);
        if (!std::isfinite(sag)) return false;
        f = q.z - sag;
        const double drdt = r > 0.0 ? (q.x * d.x + q.y * d.y) / r : std::hypot(d.x, d.y);
        df = d.z - surfaceSagSlope(s, r) * drdt;
        return std::isfinite(df) && df != 0.0;
    };
    double f = 0.0, df = 0.0;
    if (!evaluate(t, f, df)) return false;
    for (int i = 0; i < kNewtonMaxIterations; ++i) {
        double step = f / df;
        double fNext = 0.0, dfNext = 0.0;
        // A step out of the conic's domain is a miss (the ray passes beside the surface), as for a sphere.
        if (!evaluate(t - step, fNext, dfNext)) return false;
        // (No backtracking once |f| is down to the tolerance: there rounding, not the kink, moves it.)
        bool ok = true;
        for (int h = 0; h < kBacktrackHalvings && std::abs(fNext) > std::abs(f) && std::abs(f) > kResidualToleranceMm; ++h) {
            step *= 0.5;
            ok = evaluate(t - step, fNext, dfNext);
            if (!ok) break;
        }
        if (!ok) return false;
        t -= step, f = fNext, df = dfNext;
        if (std::abs(step) < kNewtonToleranceMm && std::abs(f) < kResidualToleranceMm) {
            normal = sagNormal(s, p + t * d);
            return true;
        }
    }
    converged = false;
    return false;
}

bool refract(const glm::dvec3& d, const glm::dvec3& nIn, double n1, double n2, glm::dvec3& out) {
    glm::dvec3 n = nIn;
    double cosI = -glm::dot(n, d);
    if (cosI < 0.0) n = -n, cosI = -cosI;
    const double eta = n1 / n2;
    const double sin2T = eta * eta * (1.0 - cosI * cosI);
    if (sin2T > 1.0) return false;
    const double cosT = std::sqrt(1.0 - sin2T);
    out = glm::normalize(eta * d + (eta * cosI - cosT) * n);
    return true;
}

glm::dvec3 reflect(const glm::dvec3& d, const glm::dvec3& n) { return d - 2.0 * glm::dot(d, n) * n; }

TraceContext makeTraceContext(const Lens& lens, double wavelengthNm, const ApertureShape& aperture) {
    TraceContext ctx;
    ctx.lens = &lens;
    ctx.wavelengthNm = wavelengthNm;
    ctx.vertexZMm = lens.vertexZMm();
    for (size_t i = 0; i < lens.surfaces.size(); ++i) {
        ctx.iorBefore.push_back(lens.mediumBefore(static_cast<int>(i)).iorAt(wavelengthNm));
        ctx.iorAfter.push_back(lens.surfaces[i].mediumAfter.iorAt(wavelengthNm));
    }
    ctx.sensorZMm = ctx.vertexZMm.back() + lens.sensorGapMm();
    ctx.aperture = aperture;
    return ctx;
}

TraceResult tracePath(const TraceContext& ctx, const std::vector<PathStep>& path, Ray ray, const TraceOptions& options) {
    const Lens& lens = *ctx.lens;
    TraceResult result;
    for (size_t k = 0; k < path.size(); ++k) {
        const PathStep& step = path[k];
        const Surface& s = lens.surfaces[static_cast<size_t>(step.surface)];
        double t = 0.0;
        glm::dvec3 normal;
        bool converged = true;
        if (!intersectSurface(s, ctx.vertexZMm[static_cast<size_t>(step.surface)], ray, t, normal, converged)) {
            result.status = converged ? TraceStatus::Missed : TraceStatus::NoConvergence;
            result.failedStep = static_cast<int>(k);
            result.ray = ray;
            return result;
        }
        ray.position += t * ray.direction;
        if (options.points) options.points->push_back(ray.position);
        if (s.isStop()) {
            result.maxStopRelative = std::max(result.maxStopRelative, ctx.aperture.relative(ray.position.x, ray.position.y, s.semiApertureMm));
            ++result.stopCrossings;
            continue;
        }
        result.maxRelativeRadius = std::max(result.maxRelativeRadius, std::hypot(ray.position.x, ray.position.y) / s.semiApertureMm);
        const bool forward = ray.direction.z > 0.0;
        const double n1 = forward ? ctx.iorBefore[static_cast<size_t>(step.surface)] : ctx.iorAfter[static_cast<size_t>(step.surface)];
        const double n2 = forward ? ctx.iorAfter[static_cast<size_t>(step.surface)] : ctx.iorBefore[static_cast<size_t>(step.surface)];
        const double cosI = std::abs(glm::dot(normal, ray.direction));
        if (step.reflect) {
            if (options.throughput) result.throughput *= surfaceReflectance(lens, step.surface, !forward, cosI, ctx.wavelengthNm);
            ray.direction = glm::normalize(reflect(ray.direction, normal));
        } else {
            if (n1 == n2 && s.coating.kind == CoatingKind::None) continue;
            glm::dvec3 out;
            if (!refract(ray.direction, normal, n1, n2, out)) {
                result.status = TraceStatus::TotalInternalReflection;
                result.failedStep = static_cast<int>(k);
                result.ray = ray;
                return result;
            }
            if (options.throughput) result.throughput *= 1.0 - surfaceReflectance(lens, step.surface, !forward, cosI, ctx.wavelengthNm);
            ray.direction = out;
        }
    }
    if (options.toSensor) {
        if (ray.direction.z <= 0.0) {
            result.status = TraceStatus::Missed;
            result.failedStep = static_cast<int>(path.size());
            result.ray = ray;
            return result;
        }
        ray.position += ((ctx.sensorZMm - ray.position.z) / ray.direction.z) * ray.direction;
        if (options.points) options.points->push_back(ray.position);
    }
    result.ray = ray;
    return result;
}

} // namespace fl::optics
