// The exact tracer: paraxial limit, ball lens, total internal reflection, asphere against sphere.
#include "optics/paraxial.h"
#include "optics/trace.h"
#include "test_lenses.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fl::optics {
namespace {

// Focal length and back focus from an exact ray parallel to the axis at height h.
void exactFocus(const Lens& lens, double h, double& efl, double& bfl) {
    const TraceContext ctx = makeTraceContext(lens, kDLineNm);
    TraceOptions opt;
    opt.toSensor = false;
    const TraceResult r = tracePath(ctx, directPath(lens), Ray{{0.0, h, -10.0}, {0.0, 0.0, 1.0}}, opt);
    ASSERT_TRUE(r.ok());
    const double slope = r.ray.direction.y / r.ray.direction.z;
    efl = -h / slope;
    bfl = r.ray.position.z - ctx.vertexZMm.back() - r.ray.position.y / slope;
}

TEST(Trace, ParaxialLimitAgreesWithParaxialAnalysis) {
    for (const char* file : {"nikon-28-75mm.lens", "leica-apo-summicron-m-35mm-f2-asph.lens", "dgauss-50mm.lens"}) {
        SCOPED_TRACE(file);
        const Lens lens = test::libraryLens(file);
        const ParaxialResult p = analyseParaxial(lens);
        double efl = 0.0, bfl = 0.0;
        exactFocus(lens, 1e-4, efl, bfl);
        EXPECT_NEAR(efl, p.eflMm, 1e-6 * p.eflMm);
        EXPECT_NEAR(bfl, p.bflMm, 1e-6 * p.eflMm);
        // A real marginal ray differs (spherical aberration), so the comparison can fail.
        double eflMarginal = 0.0, bflMarginal = 0.0;
        exactFocus(lens, 0.45 * p.entrancePupilDiameterMm, eflMarginal, bflMarginal);
        EXPECT_GT(std::abs(bflMarginal - p.bflMm), 1e-4);
    }
}

TEST(Trace, BallLens) {
    const double n = 1.5168, radius = 5.0, diameter = 2.0 * radius;
    Lens lens;
    lens.surfaces = {test::sphere(radius, diameter, Medium{n, 0.0}, radius * 0.99),
                     test::sphere(-radius, 20.0, Medium::air(), radius * 0.99)};
    const double efl = n * diameter / (4.0 * (n - 1.0)); // from the centre of the ball
    EXPECT_NEAR(analyseParaxial(lens).eflMm, efl, 1e-12 * efl);
    double exactEfl = 0.0, bfl = 0.0;
    exactFocus(lens, 1e-5, exactEfl, bfl);
    EXPECT_NEAR(exactEfl, efl, 1e-7 * efl);
    EXPECT_NEAR(bfl, efl - radius, 1e-6);
}

TEST(Trace, TotalInternalReflectionAtTheCriticalAngle) {
    const double n = 1.5;
    const double critical = std::asin(1.0 / n);
    glm::dvec3 out;
    const glm::dvec3 normal{0.0, 0.0, 1.0};
    auto dirAt = [](double angle) { return glm::dvec3(std::sin(angle), 0.0, std::cos(angle)); };
    EXPECT_FALSE(refract(dirAt(critical + 1e-6), normal, n, 1.0, out));
    ASSERT_TRUE(refract(dirAt(critical - 1e-6), normal, n, 1.0, out));
    EXPECT_GT(out.x, std::sin(88.0 * std::numbers::pi / 180.0)); // grazing exit
    ASSERT_TRUE(refract(dirAt(0.3), normal, n, 1.0, out));
    EXPECT_NEAR(out.x, n * std::sin(0.3), 1e-12); // Snell

    // Through the tracer: a ray inside a glass plate meets the back face beyond the critical angle.
    Lens plate;
    plate.surfaces = {test::sphere(0.0, 5.0, Medium{n, 0.0}, 50.0), test::sphere(0.0, 10.0, Medium::air(), 50.0)};
    plate.sensorDistanceMm = 10.0; // afocal: no paraxial focus
    const TraceContext ctx = makeTraceContext(plate, kDLineNm);
    const std::vector<PathStep> backFace = {{1, false}};
    TraceResult r = tracePath(ctx, backFace, Ray{{0.0, 0.0, 1.0}, dirAt(critical + 1e-4)});
    EXPECT_EQ(r.status, TraceStatus::TotalInternalReflection);
    r = tracePath(ctx, backFace, Ray{{0.0, 0.0, 1.0}, dirAt(critical - 1e-4)});
    EXPECT_EQ(r.status, TraceStatus::Ok);
}

TEST(Trace, AsphereWithZeroTermsEqualsSphere) {
    const Lens spherical = test::libraryLens("nikon-28-75mm.lens");
    Lens aspheric = spherical;
    for (Surface& s : aspheric.surfaces)
        if (s.kind == SurfaceKind::Spherical) s.kind = SurfaceKind::Asphere;
    const TraceContext a = makeTraceContext(spherical, 500.0), b = makeTraceContext(aspheric, 500.0);
    const double angle = 10.0 * std::numbers::pi / 180.0;
    for (double y = -10.0; y <= 10.0; y += 2.5) {
        const Ray ray{{0.0, y, -5.0}, {0.0, std::sin(angle), std::cos(angle)}};
        const TraceResult ra = tracePath(a, directPath(spherical), ray), rb = tracePath(b, directPath(aspheric), ray);
        ASSERT_EQ(ra.status, rb.status);
        if (!ra.ok()) continue;
        EXPECT_NEAR(ra.ray.position.y, rb.ray.position.y, 1e-9);
        EXPECT_NEAR(ra.ray.direction.y, rb.ray.direction.y, 1e-12);
        EXPECT_NEAR(ra.throughput, rb.throughput, 1e-12);
    }
}

TEST(Trace, NewtonFindsAParaboloid) {
    // Conic -1: sag c r^2 / 2 exactly; a ray parallel to the axis at height h meets it there.
    Surface s;
    s.kind = SurfaceKind::Asphere;
    s.radiusMm = 20.0;
    s.conic = -1.0;
    s.asphereCoefficients[1] = 1e-5; // plus a4 r^4
    s.semiApertureMm = 15.0;
    for (double h : {0.5, 5.0, 12.0}) {
        double t = 0.0;
        glm::dvec3 normal;
        bool converged = false;
        ASSERT_TRUE(intersectSurface(s, 0.0, Ray{{0.0, h, -3.0}, {0.0, 0.0, 1.0}}, t, normal, converged));
        const double sag = h * h / (2.0 * 20.0) + 1e-5 * h * h * h * h;
        EXPECT_NEAR(-3.0 + t, sag, 1e-10);
        // Normal against the numerical slope of the sag.
        const double slope = h / 20.0 + 4e-5 * h * h * h;
        EXPECT_NEAR(normal.y / normal.z, -slope, 1e-9);
        // A ray going backwards meets the same point.
        ASSERT_TRUE(intersectSurface(s, 0.0, Ray{{0.0, h, 30.0}, {0.0, 0.0, -1.0}}, t, normal, converged));
        EXPECT_NEAR(30.0 - t, sag, 1e-10);
    }
}

TEST(Trace, ClippingIsRecordedNotApplied) {
    Lens lens = test::libraryLens("nikon-28-75mm.lens");
    const TraceContext ctx = makeTraceContext(lens, 550.0);
    // A ray at 1.2 times the front clear aperture still reaches the sensor, marked beyond 1.
    const TraceResult r = tracePath(ctx, directPath(lens), Ray{{0.0, 0.0, -1.0}, {0.0, 0.0, 1.0}});
    ASSERT_TRUE(r.ok());
    EXPECT_LT(r.maxRelativeRadius, 1e-12);
    EXPECT_NEAR(r.ray.position.z, ctx.sensorZMm, 1e-9);
    const TraceResult wide = tracePath(ctx, directPath(lens), Ray{{0.0, 6.0, -1.0}, {0.0, 0.0, 1.0}});
    ASSERT_TRUE(wide.ok());
    EXPECT_GT(wide.maxStopRelative, 1.0); // outside the 3.3 mm entrance pupil: clipped by the stop
    EXPECT_FALSE(wide.passes());
}

TEST(Trace, PolygonAperture) {
    const ApertureShape hexagon{6, 0.0}; // corners on the 10 mm circle, the first on +x
    const double apothem = 10.0 * std::cos(std::numbers::pi / 6.0);
    EXPECT_NEAR(hexagon.relative(10.0, 0.0, 10.0), 1.0, 1e-12);     // a corner
    EXPECT_NEAR(hexagon.relative(0.0, apothem, 10.0), 1.0, 1e-12);  // middle of the top edge
    EXPECT_GT(hexagon.relative(0.0, 9.0, 10.0), 1.0);               // inside the circle, outside the hexagon
    EXPECT_NEAR(ApertureShape{}.relative(3.0, 4.0, 10.0), 0.5, 1e-15);
}

} // namespace
} // namespace fl::optics
