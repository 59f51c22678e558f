// Extended (even powers of rho = r / R) and extended odd (every power) aspheres: sag and slope against
// closed forms and against each other's equivalent forms, the tracer's intersection against a bisection in
// double precision (near the axis too, where an odd rho^1 term makes a cone's tip), the paraxial power of
// the rho^2 term, and the rho^1 term left out of it.
#include "core/error.h"
#include "optics/paraxial.h"
#include "optics/trace.h"
#include "test_lenses.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fl::optics {
namespace {

Surface extended(SurfaceKind kind, double radiusMm, double conic, double normMm, std::vector<double> terms) {
    Surface s;
    s.kind = kind;
    s.radiusMm = radiusMm;
    s.conic = conic;
    s.normRadiusMm = normMm;
    s.extendedTermsMm = std::move(terms);
    s.semiApertureMm = 12.0;
    s.mediumAfter = Medium{1.5168, 64.17};
    s.thicknessMm = 5.0;
    return s;
}

// The sag written out term by term with pow (not the library's Horner form).
double directSag(const Surface& s, double r) {
    const double c = s.curvature();
    double z = c * r * r / (1.0 + std::sqrt(1.0 - (1.0 + s.conic) * c * c * r * r));
    const double p = s.kind == SurfaceKind::OddAsphere ? 1.0 : 2.0;
    for (size_t i = 0; i < s.extendedTermsMm.size(); ++i)
        z += s.extendedTermsMm[i] * std::pow(r / s.normRadiusMm, p * double(i + 1));
    return z;
}

const std::vector<double> kTwentyTerms = {0.0,    0.0125, -3.1e-3, 4.8e-3, -1.12e-3, 2.1e-4, -3.5e-5,
                                          4.25e-6, 0.0,   0.0,     1.5e-7, -2e-8,    0.0,    3e-9,
                                          0.0,    -1e-9,  0.0,     0.0,    0.0,      6.5e-11};

TEST(ExtendedAsphere, SagAgainstClosedForms) {
    // A flat base with a single rho^2 term is the paraboloid of curvature 2 A / R^2 (conic -1).
    Surface paraboloid;
    paraboloid.kind = SurfaceKind::Asphere;
    paraboloid.radiusMm = 1.0 / (2.0 * 0.04 / (8.0 * 8.0));
    paraboloid.conic = -1.0;
    const Surface even = extended(SurfaceKind::ExtendedAsphere, 0.0, 0.0, 8.0, {0.04});
    const Surface odd = extended(SurfaceKind::OddAsphere, 0.0, 0.0, 8.0, {0.0, 0.04});
    // A lone rho^1 term: the cone z = A r / R.
    const Surface cone = extended(SurfaceKind::OddAsphere, 0.0, 0.0, 8.0, {0.3});
    for (double r : {0.0, 0.25, 1.0, 3.0, 7.5, 11.0}) {
        SCOPED_TRACE(r);
        EXPECT_NEAR(surfaceSagMm(even, r), surfaceSagMm(paraboloid, r), 1e-14);
        EXPECT_NEAR(surfaceSagMm(odd, r), surfaceSagMm(paraboloid, r), 1e-14);
        EXPECT_NEAR(surfaceSagMm(even, r), 0.04 * r * r / 64.0, 1e-15);
        EXPECT_NEAR(surfaceSagMm(cone, r), 0.3 * r / 8.0, 1e-15);
        EXPECT_NEAR(surfaceSagSlope(cone, r), 0.3 / 8.0, 1e-15);
        EXPECT_NEAR(surfaceSagSlope(even, r), 2.0 * 0.04 * r / 64.0, 1e-15);
    }
    // Twenty terms on a conic base, against the term-by-term sum.
    const Surface s20 = extended(SurfaceKind::OddAsphere, 50.0, -0.75, 10.0, kTwentyTerms);
    const Surface e20 = extended(SurfaceKind::ExtendedAsphere, -40.0, 0.4, 9.0, kTwentyTerms);
    for (double r : {0.0, 0.5, 2.0, 6.0, 10.0, 12.0}) {
        SCOPED_TRACE(r);
        EXPECT_NEAR(surfaceSagMm(s20, r), directSag(s20, r), 1e-13);
        EXPECT_NEAR(surfaceSagMm(e20, r), directSag(e20, r), 1e-11);
    }
    // An extended asphere with R is the even asphere with a_i = A_i / R^(2i); an odd asphere with even
    // powers only is the extended asphere of those terms.
    Surface evenAsphere;
    evenAsphere.kind = SurfaceKind::Asphere;
    evenAsphere.radiusMm = -40.0;
    evenAsphere.conic = 0.4;
    const Surface e8 = extended(SurfaceKind::ExtendedAsphere, -40.0, 0.4, 9.0,
                                {1e-3, 2e-3, -4e-4, 5e-5, 0.0, -2e-6, 0.0, 1e-7});
    for (int i = 0; i < 8; ++i) evenAsphere.asphereCoefficients[size_t(i)] = e8.extendedTermsMm[size_t(i)] / std::pow(9.0, 2.0 * (i + 1));
    std::vector<double> oddTerms;
    for (double a : e8.extendedTermsMm) oddTerms.insert(oddTerms.end(), {0.0, a});
    const Surface o8 = extended(SurfaceKind::OddAsphere, -40.0, 0.4, 9.0, oddTerms);
    for (double r : {0.3, 4.0, 8.5, 11.0}) {
        EXPECT_NEAR(surfaceSagMm(e8, r), surfaceSagMm(evenAsphere, r), 1e-12);
        EXPECT_NEAR(surfaceSagMm(o8, r), surfaceSagMm(evenAsphere, r), 1e-12);
        EXPECT_NEAR(surfaceSagSlope(o8, r), surfaceSagSlope(evenAsphere, r), 1e-12);
    }
}

TEST(ExtendedAsphere, SlopeIsTheDerivativeOfTheSag) {
    for (SurfaceKind kind : {SurfaceKind::OddAsphere, SurfaceKind::ExtendedAsphere}) {
        const Surface s = extended(kind, 50.0, -0.75, 10.0, kTwentyTerms);
        for (double r : {0.1, 1.0, 4.0, 9.0, 12.0}) {
            const double h = 1e-5;
            const double numeric = (surfaceSagMm(s, r + h) - surfaceSagMm(s, r - h)) / (2.0 * h);
            EXPECT_NEAR(surfaceSagSlope(s, r), numeric, 1e-8) << r;
        }
    }
}

// Root of z(t) - sag(r(t)) by bisection in double precision, on [t0, t1] where the sign changes.
double bisect(const Surface& s, const Ray& ray, double t0, double t1) {
    auto f = [&](double t) {
        const glm::dvec3 q = ray.position + t * ray.direction;
        return q.z - surfaceSagMm(s, std::hypot(q.x, q.y));
    };
    double f0 = f(t0);
    EXPECT_LT(f0 * f(t1), 0.0);
    for (int i = 0; i < 200 && t1 - t0 > 1e-15; ++i) {
        const double tm = 0.5 * (t0 + t1), fm = f(tm);
        if ((fm < 0.0) == (f0 < 0.0)) t0 = tm, f0 = fm;
        else t1 = tm;
    }
    return 0.5 * (t0 + t1);
}

TEST(ExtendedAsphere, IntersectionAgainstBisection) {
    const Surface surfaces[] = {
        extended(SurfaceKind::OddAsphere, 50.0, -0.75, 10.0, kTwentyTerms),
        extended(SurfaceKind::ExtendedAsphere, -40.0, 0.4, 9.0, kTwentyTerms),
        extended(SurfaceKind::OddAsphere, 0.0, 0.0, 10.0, {0.05, 0.02, -0.004}), // flat base, a cone's tip
        extended(SurfaceKind::OddAsphere, 30.0, 0.0, 10.0, {-0.08, 0.0, 0.003}), // a concave tip on a sphere
    };
    int checked = 0;
    for (const Surface& s : surfaces) {
        for (double angleDeg : {0.0, 3.0, 20.0, 40.0})
            for (double y : {-9.0, -2.0, -1e-7, 0.0, 1e-9, 0.7, 5.0, 10.5})
                for (int dir : {1, -1}) {
                    const double a = angleDeg * std::numbers::pi / 180.0;
                    const glm::dvec3 d{0.0, std::sin(a), dir * std::cos(a)};
                    // Start 5 mm before the vertex plane (or after, going back) and aim at height y there.
                    const double z0 = dir > 0 ? -5.0 : 5.0;
                    const Ray ray{{0.3 * y, y - 5.0 * std::tan(a), z0}, d};
                    double t = 0.0;
                    glm::dvec3 normal;
                    bool converged = false;
                    SCOPED_TRACE(testing::Message() << "surface " << (&s - surfaces) << " angle " << angleDeg << " y "
                                                    << y << " dir " << dir);
                    ASSERT_TRUE(intersectSurface(s, 0.0, ray, t, normal, converged));
                    // Bracket: from the start (5 mm before the vertex plane) to 5 mm past it, where every one of
                    // these surfaces has been crossed once (their sags stay within -2..4 mm there).
                    const double tRef = bisect(s, ray, 0.0, 10.0 / std::cos(a));
                    EXPECT_NEAR(t, tRef, 1e-9);
                    // The normal against the slope of the sag at the hit point.
                    const glm::dvec3 q = ray.position + t * ray.direction;
                    const double r = std::hypot(q.x, q.y);
                    if (r > 1e-6) {
                        const double slope = surfaceSagSlope(s, r);
                        EXPECT_NEAR(normal.y / normal.z, -slope * q.y / r, 1e-9);
                    }
                    ++checked;
                }
    }
    EXPECT_EQ(checked, 4 * 4 * 8 * 2);
}

TEST(ExtendedAsphere, ParaxialPowerOfTheRhoSquaredTerm) {
    // A singlet whose front is a flat extended asphere A rho^2 has the EFL of the sphere c = 2 A / R^2.
    const double A = 0.09, R = 6.0, c = 2.0 * A / (R * R);
    Lens asphere, sphere;
    asphere.surfaces = {test::stop(2.0, 5.0), extended(SurfaceKind::ExtendedAsphere, 0.0, 0.0, R, {A, 1e-4}),
                        test::sphere(-200.0, 90.0, Medium::air(), 12.0)};
    sphere.surfaces = {test::stop(2.0, 5.0), test::sphere(1.0 / c, 5.0, Medium{1.5168, 64.17}, 12.0),
                       test::sphere(-200.0, 90.0, Medium::air(), 12.0)};
    EXPECT_NEAR(analyseParaxial(asphere).eflMm, analyseParaxial(sphere).eflMm, 1e-9);
    // Odd form: the rho^2 term is the second.
    Lens odd = asphere;
    odd.surfaces[1] = extended(SurfaceKind::OddAsphere, 0.0, 0.0, R, {0.0, A, 2e-4});
    EXPECT_NEAR(analyseParaxial(odd).eflMm, analyseParaxial(sphere).eflMm, 1e-9);
    EXPECT_FALSE(hasAxiconTerm(odd.surfaces[1]));
    // A rho^1 term (a cone) has no paraxial power: the paraxial values leave it out.
    Lens axicon = odd;
    axicon.surfaces[1].extendedTermsMm[0] = 0.01;
    EXPECT_TRUE(hasAxiconTerm(axicon.surfaces[1]));
    EXPECT_EQ(analyseParaxial(axicon).eflMm, analyseParaxial(odd).eflMm);
    // The exact tracer sees the cone: a ray at small height is bent by about (n - 1) A / R toward the axis.
    const TraceContext ctxA = makeTraceContext(axicon, kDLineNm), ctxO = makeTraceContext(odd, kDLineNm);
    TraceOptions opt;
    opt.toSensor = false;
    const Ray ray{{0.0, 1e-3, -1.0}, {0.0, 0.0, 1.0}};
    const TraceResult ra = tracePath(ctxA, directPath(axicon), ray, opt), ro = tracePath(ctxO, directPath(odd), ray, opt);
    ASSERT_TRUE(ra.ok() && ro.ok());
    EXPECT_LT(ra.ray.direction.y, ro.ray.direction.y - 1e-4);
}

TEST(ExtendedAsphere, ValidationRefusesBadTerms) {
    Lens lens;
    lens.surfaces = {extended(SurfaceKind::OddAsphere, 50.0, 0.0, 0.0, {1e-3}),
                     test::sphere(-200.0, 90.0, Medium::air(), 12.0)};
    EXPECT_THROW(validateLens(lens, "x"), UserError);
    lens.surfaces[0].normRadiusMm = 10.0;
    EXPECT_NO_THROW(validateLens(lens, "x"));
    lens.surfaces[0].extendedTermsMm.assign(kMaxExtendedTerms + 1, 1e-6);
    EXPECT_THROW(validateLens(lens, "x"), UserError);
    lens.surfaces[0].extendedTermsMm = {NAN};
    EXPECT_THROW(validateLens(lens, "x"), UserError);
}

} // namespace
} // namespace fl::optics
