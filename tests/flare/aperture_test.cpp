// The procedural aperture against the reference's aperture shape, and its settings checks (no GPU).
#include "flare/aperture.h"
#include "optics/trace.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fl::test {
namespace {

TEST(FlareAperture, PolygonMatchesReferenceShape) {
    for (int blades : {0, 5, 6, 9}) {
        flare::ApertureSettings s;
        s.blades = blades;
        s.rotationDeg = 17.0;
        const optics::ApertureShape shape{blades, 17.0};
        for (double x = -1.2; x <= 1.2; x += 0.07)
            for (double y = -1.2; y <= 1.2; y += 0.07)
                EXPECT_NEAR(flare::apertureFieldAt(s, x, y), shape.relative(x, y, 1.0) - 1.0, 1e-9) << blades;
    }
}

TEST(FlareAperture, RoundingCurvatureRippleChangeTheEdge) {
    flare::ApertureSettings sharp;
    sharp.blades = 6;
    flare::ApertureSettings round = sharp;
    round.cornerRounding = 1.0;
    // A corner at angle 0 (on the unit circle): rounding pulls the edge inside.
    EXPECT_GT(flare::apertureFieldAt(round, 0.95, 0.0), flare::apertureFieldAt(sharp, 0.95, 0.0));
    flare::ApertureSettings bulge = sharp;
    bulge.bladeCurvature = 0.1;
    const double a = M_PI / 6; // middle of the first edge
    EXPECT_LT(flare::apertureFieldAt(bulge, std::cos(a) * 0.9, std::sin(a) * 0.9),
              flare::apertureFieldAt(sharp, std::cos(a) * 0.9, std::sin(a) * 0.9));
    flare::ApertureSettings ripple = sharp;
    ripple.rippleAmplitude = 0.05;
    EXPECT_NE(flare::apertureFieldAt(ripple, 0.5, 0.6), flare::apertureFieldAt(sharp, 0.5, 0.6));
}

TEST(FlareAperture, BadSettingsAreRejected) {
    flare::ApertureSettings s;
    s.blades = 2;
    EXPECT_ANY_THROW(flare::validateAperture(s));
    s.blades = 6;
    s.cornerRounding = 2.0;
    EXPECT_ANY_THROW(flare::validateAperture(s));
    s.cornerRounding = 0.0;
    s.imagePath = "/nonexistent/aperture.png";
    EXPECT_ANY_THROW(flare::apertureField(s, 16));
}

} // namespace
} // namespace fl::test
