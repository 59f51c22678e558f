// Paraxial analysis against independent values: lensmaker's formula and Gullstrand's combination computed
// here, and the published figures of the library lenses (copied from the prescriptions' README).
#include "core/error.h"
#include "core/input_limits.h"
#include "optics/ghost_magnification.h"
#include "optics/paraxial.h"
#include "test_lenses.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fl::optics {
namespace {

using test::sphere;

struct ThickLens {
    double r1, r2, d, n;
    double power() const { return (n - 1.0) * (1.0 / r1 - 1.0 / r2 + (n - 1.0) * d / (n * r1 * r2)); }
    // Principal planes relative to the front and rear vertex (Hecht, Optics, 6.2).
    double frontPrincipal() const { return -(n - 1.0) * d / (n * r2 * power()); }
    double rearPrincipal() const { return -(n - 1.0) * d / (n * r1 * power()); }
};

TEST(Paraxial, ThickSingletMatchesLensmaker) {
    const ThickLens t{50.0, -200.0, 5.0, 1.5168};
    Lens lens;
    lens.surfaces = {test::stop(2.0, 8.0), sphere(t.r1, t.d, Medium{t.n, 0.0}, 12.0), sphere(t.r2, 90.0, Medium::air(), 12.0)};
    const ParaxialResult p = analyseParaxial(lens);
    const double f = 1.0 / t.power();
    EXPECT_NEAR(p.eflMm, f, 1e-9 * f);
    EXPECT_NEAR(p.bflMm, f + t.rearPrincipal(), 1e-9 * f);
    EXPECT_NEAR(p.frontPrincipalFromFirstVertexMm, 2.0 + t.frontPrincipal(), 1e-9 * f);
    // The stop is in front of everything: it is the entrance pupil.
    EXPECT_NEAR(p.entrancePupilDiameterMm, 16.0, 1e-12);
    EXPECT_NEAR(p.entrancePupilFromFirstVertexMm, 0.0, 1e-12);
    EXPECT_NEAR(p.fNumber, f / 16.0, 1e-9);
}

TEST(Paraxial, CementedDoubletMatchesGullstrand) {
    // Two thick lenses in contact, each by the lensmaker's formula, combined with Gullstrand's equation.
    const ThickLens a{61.07, -28.0, 6.0, 1.5168}, b{-28.0, -91.5, 2.5, 1.6727};
    const double e = b.frontPrincipal() - a.rearPrincipal(); // H'_a to H_b
    const double phi = a.power() + b.power() - e * a.power() * b.power();
    const double bfl = b.rearPrincipal() - e * a.power() / phi + 1.0 / phi;
    Lens lens;
    // The stop sits 3 mm behind the doublet, in air.
    lens.surfaces = {sphere(a.r1, a.d, Medium{a.n, 0.0}, 15.0), sphere(a.r2, b.d, Medium{b.n, 0.0}, 15.0),
                     sphere(b.r2, 3.0, Medium::air(), 15.0), test::stop(80.0, 14.0)};
    const ParaxialResult p = analyseParaxial(lens);
    EXPECT_NEAR(p.eflMm, 1.0 / phi, 1e-9 / phi);
    EXPECT_NEAR(p.bflMm, bfl - 3.0, 1e-8); // measured from the stop, the last surface
    // The stop behind the lens is the exit pupil; the entrance pupil is its image through the doublet.
    EXPECT_NEAR(p.exitPupilDiameterMm, 28.0, 1e-12);
}

TEST(Paraxial, AngenieuxBackFocusIsNotItsLastGap) {
    const Lens lens = test::libraryLens("angenieux.lens");
    const ParaxialResult p = analyseParaxial(lens);
    EXPECT_NEAR(p.eflMm, 106.5, 0.05);
    EXPECT_NEAR(p.bflMm, 54.3, 0.05);
    EXPECT_DOUBLE_EQ(lens.surfaces.back().thicknessMm, 40.0);
    EXPECT_NEAR(lens.sensorGapMm(), p.bflMm, 1e-12); // the sensor goes to the focus, not to 40 mm
    EXPECT_FALSE(lens.hasDispersionData());
}

TEST(Paraxial, NikonTable) {
    const Lens lens = test::libraryLens("nikon-28-75mm.lens");
    const ParaxialResult p = analyseParaxial(lens);
    EXPECT_NEAR(p.eflMm, 28.90, 0.005);
    EXPECT_NEAR(p.bflMm, 39.68, 0.005);
    EXPECT_EQ(lens.refractingSurfaceCount(), 27);
    EXPECT_EQ(lens.stopIndex(), 14);
    EXPECT_TRUE(lens.hasDispersionData());
}

struct Published {
    const char* file;
    int config;
    double eflMm;
};

// The library lenses and their published focal lengths.
constexpr Published kPublishedLenses[] = {
    {"dgauss-50mm.lens", 1, 50.36},
    {"nikon-af-s-50mm-f1.4g.lens", 1, 51.60},
    {"zeiss-planar-50mm-f1.4.lens", 1, 50.00},
    {"leica-apo-summicron-m-35mm-f2-asph.lens", 1, 34.99},
    {"canon-ef-200mm-f2.8l-ii.lens", 1, 195.2},
    {"nikon-af-fisheye-10.5mm-f2.8g.lens", 1, 10.56},
    {"nikon-af-s-24-70mm-f2.8g.lens", 1, 24.78},
    {"nikon-af-s-24-70mm-f2.8g-config2.lens", 1, 51.99},
    {"nikon-af-s-24-70mm-f2.8g-config3.lens", 1, 67.69},
    {"arri-zeiss-master-prime-100mm-t1.3.lens", 1, 99.79},
    {"sony-sonnar-fe-55mm-f1.8-za.lens", 1, 53.61},
};

TEST(Paraxial, LibraryLensesMatchPublishedFocalLengths) {
    for (const Published& l : kPublishedLenses) {
        SCOPED_TRACE(l.file);
        EXPECT_NEAR(analyseParaxial(test::libraryLens(l.file)).eflMm, l.eflMm, 1e-3 * l.eflMm);
    }
}

// How far the image moves per radian of the light's direction (optics/ghost_magnification.h), by exact rays a
// hair off the axis: for the direct path it is the focal length (x = f u at the focus), checked against the
// published focal lengths; every ghost's is finite and not negative.
TEST(Paraxial, ImageShiftOfTheDirectPathIsTheFocalLength) {
    for (const Published& l : kPublishedLenses) {
        SCOPED_TRACE(l.file);
        const Lens lens = test::libraryLens(l.file);
        EXPECT_NEAR(ghostImageShiftMmPerRad(lens, nullptr), l.eflMm, 1e-3 * l.eflMm);
        for (const Ghost& g : enumerateGhosts(lens)) {
            const double m = ghostImageShiftMmPerRad(lens, &g);
            EXPECT_TRUE(std::isfinite(m) && m >= 0.0) << ghostLabel(g);
        }
    }
}

// The lenses with extended aspheres against the numbers their patents state (0.1%).
// JP 2020-042221 Example 1 (Sigma 14-24mm, wide end): f = 14.50, total length TL = 141.1415, which with the
// table's gaps (119.6031 from the first vertex to the last) puts the image 21.5384 behind the last vertex.
// (The table's Bf row says 21.4678, 0.07 mm less and not consistent with its own TL: our paraxial focus
// agrees with TL, so TL is what the BFL is checked against.)
// JP 2026-105585 Example 1 (Zeiss Otus ML 50mm): f = 50.15, Bf = 18.69 (TL 104.64 agrees with the gaps).
TEST(Paraxial, ExtendedAsphereLensesMatchTheirPatents) {
    const ParaxialResult sigma = analyseParaxial(test::libraryLens("sigma-14-24mm-f2.8-dg-dn-art.lens"));
    EXPECT_NEAR(sigma.eflMm, 14.50, 1e-3 * 14.50);
    EXPECT_NEAR(sigma.totalTrackMm, 119.6031, 1e-9); // the table's gaps, as transcribed
    EXPECT_NEAR(sigma.bflMm, 141.1415 - sigma.totalTrackMm, 1e-3 * 21.5384);
    const ParaxialResult otus = analyseParaxial(test::libraryLens("zeiss-otus-ml-50mm-f1.4.lens"));
    EXPECT_NEAR(otus.eflMm, 50.15, 1e-3 * 50.15);
    EXPECT_NEAR(otus.bflMm, 18.69, 1e-3 * 18.69);
    EXPECT_NEAR(otus.totalTrackMm + 18.69, 104.64, 1e-9);
    // The rho^2-free aspheres leave the paraxial values to the base radii: the same EFL with the polynomial
    // terms removed (a check that the extended terms were not read as curvature).
    Lens bare = test::libraryLens("zeiss-otus-ml-50mm-f1.4.lens");
    for (Surface& s : bare.surfaces)
        if (s.isAspheric()) s.kind = s.radiusMm == 0.0 ? SurfaceKind::Flat : SurfaceKind::Spherical, s.extendedTermsMm.clear(),
                            s.normRadiusMm = 0.0, s.asphereCoefficients = {}, s.conic = 0.0;
    EXPECT_NEAR(analyseParaxial(bare).eflMm, otus.eflMm, 1e-9);
}

TEST(Paraxial, ZemaxConfigurationsFromTheOriginalFile) {
    const std::string zmx = fl::test::repoPath("lenses/source/zmx/nikon-af-s-24-70mm-f2.8g.zmx");
    const double efl[] = {24.78, 51.99, 67.69};
    for (int c = 1; c <= 3; ++c)
        EXPECT_NEAR(analyseParaxial(readLens(zmx, {c})).eflMm, efl[c - 1], 1e-3 * efl[c - 1]) << "config " << c;
}

TEST(Paraxial, UnitsAreConverted) {
    const double mm = analyseParaxial(readLens(test::testData("good-singlet.zmx"))).eflMm;
    const double cm = analyseParaxial(readLens(test::testData("good-singlet-cm.zmx"))).eflMm;
    EXPECT_NEAR(mm, cm, 1e-9 * mm);
    const ThickLens t{50.0, -200.0, 5.0, 1.5168};
    EXPECT_NEAR(mm, 1.0 / t.power(), 1e-9 * mm);
}

} // namespace
} // namespace fl::optics

namespace fl::optics {
namespace {

std::string validationError(const Lens& lens) {
    try {
        validateLens(lens, "t.lens");
    } catch (const UserError& e) {
        return e.what();
    }
    return "no error";
}

// Lenses that form no image were accepted (only |C| < 1e-15 was refused). The thick-lens power formula
// (Hecht, Optics, 6.2) gives the rear radius that makes a singlet afocal; 1e-6 mm off it the EFL is about
// 10^10 mm, far beyond 10^4 times the lens's size, while C stays near 1e-10.
TEST(LensValidation, NearlyAfocalDivergingAndNegativeBackFocusAreRefused) {
    const double r1 = 100.0, d = 5.0, n = 1.5;
    // power 0: 1/r1 - 1/r2 + (n-1) d / (n r1 r2) = 0  =>  r2 = r1 - (n-1) d / n
    const double r2 = r1 - (n - 1.0) * d / n + 1e-6;
    const ThickLens t{r1, r2, d, n};
    ASSERT_GT(std::abs(1.0 / t.power()), 1e9);
    Lens afocal;
    afocal.surfaces = {sphere(r1, d, Medium{n, 0.0}, 10.0), sphere(r2, 50.0, Medium::air(), 10.0)};
    EXPECT_NE(validationError(afocal).find("t.lens: lens '' is nearly afocal"), std::string::npos)
        << validationError(afocal);
    // A biconcave singlet diverges: no real image.
    Lens diverging;
    diverging.surfaces = {sphere(-50.0, 3.0, Medium{n, 0.0}, 10.0), sphere(50.0, 20.0, Medium::air(), 10.0)};
    ASSERT_LT(ThickLens({-50.0, 50.0, 3.0, n}).power(), 0.0);
    EXPECT_NE(validationError(diverging).find("the lens diverges"), std::string::npos) << validationError(diverging);
    // A thick ball-like lens focuses inside its own glass: r1 10, r2 -10, d 40, n 1.5 gives f = 30 mm and a
    // back focus f (1 - (n-1) d / (n r1)) = -10 mm (Hecht 6.2): nowhere to put a sensor.
    const ThickLens ball{10.0, -10.0, 40.0, n};
    const double bfl = (1.0 / ball.power()) * (1.0 - (n - 1.0) * 40.0 / (n * 10.0));
    ASSERT_NEAR(bfl, -10.0, 1e-9);
    Lens inside;
    inside.surfaces = {sphere(10.0, 40.0, Medium{n, 0.0}, 3.0), sphere(-10.0, 1.0, Medium::air(), 3.0)};
    EXPECT_NE(validationError(inside).find("the paraxial focus lies 10.000000 mm in front of the last surface"),
              std::string::npos)
        << validationError(inside);
    // The same lens with an explicit sensor distance is the user's choice and passes; so does a plain singlet.
    inside.sensorDistanceMm = 1.0;
    EXPECT_EQ(validationError(inside), "no error");
    Lens singlet;
    singlet.surfaces = {sphere(50.0, 5.0, Medium{n, 0.0}, 10.0), sphere(-200.0, 50.0, Medium::air(), 10.0)};
    EXPECT_EQ(validationError(singlet), "no error");
}

// More surfaces than the documented maximum are refused at the line of the first one too many.
TEST(LensValidation, SurfaceCountLimit) {
    std::string text = "flarelab-lens 1\n";
    for (uint64_t i = 0; i <= limits::kMaxLensSurfaces; ++i)
        text += "surface flat\n thickness_mm 1\n semi_aperture_mm 5\n medium air\n";
    TextFile file{"many.lens", {}};
    for (size_t start = 0, nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1)
        file.lines.push_back(text.substr(start, nl - start));
    try {
        parseLensNative(file);
        FAIL() << "accepted";
    } catch (const UserError& e) {
        EXPECT_EQ(std::string(e.what()), "many.lens:" + std::to_string(2 + 4 * limits::kMaxLensSurfaces) +
                                             ": the number of surfaces is 129, more than the maximum 128 (see the "
                                             "README, file formats)");
    }
}

} // namespace
} // namespace fl::optics
