// Hand-computed values of the KHR_lights_punctual formulas.
#include "scene/light_units.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace fl::scene;

TEST(LightUnits, RangeWindow) {
    EXPECT_DOUBLE_EQ(rangeAttenuation(2.0, 0.0), 0.25);     // no range: 1/d^2
    // d = 5, range = 10: (1 - 0.5^4) / 25 = 0.9375 / 25 = 0.0375
    EXPECT_NEAR(rangeAttenuation(5.0, 10.0), 0.0375, 1e-12);
    // d = 9, range = 10: (1 - 0.6561) / 81 = 0.0042457
    EXPECT_NEAR(rangeAttenuation(9.0, 10.0), 0.3439 / 81.0, 1e-12);
    EXPECT_EQ(rangeAttenuation(10.0, 10.0), 0.0);
    EXPECT_EQ(rangeAttenuation(12.0, 10.0), 0.0);
    EXPECT_NEAR(rangeAttenuation(0.5, 10.0), (1.0 - 0.00000625) / 0.25, 1e-12);
}

TEST(LightUnits, SpotCone) {
    const double pi = 3.14159265358979323846;
    double inner = pi / 8, outer = pi / 4;
    // cos(pi/8) = 0.9238795, cos(pi/4) = 0.7071068: scale = 1 / 0.2167727 = 4.6131, offset = -3.2620
    SpotScaleOffset so = spotScaleOffset(inner, outer);
    EXPECT_NEAR(so.scale, 4.613126, 1e-5);
    EXPECT_NEAR(so.offset, -3.261972, 1e-5);
    EXPECT_DOUBLE_EQ(spotAttenuation(1.0, inner, outer), 1.0);
    EXPECT_DOUBLE_EQ(spotAttenuation(std::cos(inner), inner, outer), 1.0);
    EXPECT_NEAR(spotAttenuation(std::cos(outer), inner, outer), 0.0, 1e-12);
    EXPECT_EQ(spotAttenuation(std::cos(pi / 3), inner, outer), 0.0);
    // Half way in cosine: 0.8154931 -> t = 0.5, attenuation 0.25
    EXPECT_NEAR(spotAttenuation(0.5 * (0.9238795325 + 0.7071067812), inner, outer), 0.25, 1e-9);
    // Defaults inner 0, outer pi/4 at 30 degrees: t = (0.8660254 - 0.7071068) / 0.2928932 = 0.5425821
    EXPECT_NEAR(spotAttenuation(std::cos(pi / 6), 0.0, pi / 4), 0.5425821 * 0.5425821, 1e-6);
    // Equal angles: the 0.001 guard gives a hard edge.
    EXPECT_NEAR(spotScaleOffset(0.3, 0.3).scale, 1000.0, 1e-9);
}

TEST(LightUnits, ClampedFalloffAndSunDisc) {
    EXPECT_NEAR(clampedAttenuation(1.0, 0.01), 1.0 / 1.0201, 1e-12);
    // Sun: 100000 lux over a 0.53 degree disc: solid angle 2 pi (1 - cos(0.265 deg)) = 6.7204071e-5 sr
    double rad = 0.53 * 3.14159265358979323846 / 180.0;
    EXPECT_NEAR(discRadianceNits(100000.0, rad), 100000.0 / 6.7204071e-5, 1e4);
}
