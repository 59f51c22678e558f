// References: CIE 1931 2-degree Planckian-locus chromaticities as tabulated in the colour-science
// literature (Wyszecki & Stiles; CIE 15:2004): 2000 K (0.5267, 0.4133), 10000 K (0.2807, 0.2884);
// CIE illuminant A is by definition a blackbody at 2856 K with c2 = 1.435e-2 m K, xy (0.44757, 0.40745);
// D65 (0.3127, 0.3290) has a correlated colour temperature of 6504 K and sits Duv = +0.0032 above the
// locus, so a 6504 K blackbody lies about 0.005 below it in y.
#include "scene/color_temperature.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>

using namespace fl::scene;

namespace {
glm::dvec2 uv1960(glm::dvec2 xy) {
    double d = -2.0 * xy.x + 12.0 * xy.y + 3.0;
    return {4.0 * xy.x / d, 6.0 * xy.y / d};
}
} // namespace

TEST(ColorTemperature, PlanckianLocus2000And10000K) {
    BlackbodyColor c2000 = blackbodyColor(2000.0);
    EXPECT_NEAR(c2000.xy.x, 0.5267, 0.003);
    EXPECT_NEAR(c2000.xy.y, 0.4133, 0.003);
    BlackbodyColor c10000 = blackbodyColor(10000.0);
    EXPECT_NEAR(c10000.xy.x, 0.2807, 0.003);
    EXPECT_NEAR(c10000.xy.y, 0.2884, 0.003);
}

TEST(ColorTemperature, IlluminantAIsBlackbody) {
    BlackbodyColor a = blackbodyColor(2856.0 * 1.438776877 / 1.435);
    EXPECT_NEAR(a.xy.x, 0.44757, 0.001);
    EXPECT_NEAR(a.xy.y, 0.40745, 0.001);
}

TEST(ColorTemperature, D65Neighbourhood) {
    BlackbodyColor c = blackbodyColor(6504.0);
    // Within 0.003 in x; y within 0.006 (the locus passes 0.0053 below D65, see above).
    EXPECT_NEAR(c.xy.x, 0.3127, 0.003);
    EXPECT_NEAR(c.xy.y, 0.3290, 0.006);
    // D65's CCT is 6504 K: our 6504 K point is the locus point nearest D65 in CIE 1960 uv, at Duv 0.0032.
    glm::dvec2 d65 = uv1960({0.3127, 0.3290});
    auto dist = [&](double k) { return glm::length(uv1960(blackbodyColor(k).xy) - d65); };
    EXPECT_NEAR(dist(6504.0), 0.0032, 0.0004);
    EXPECT_LT(dist(6504.0), dist(6300.0));
    EXPECT_LT(dist(6504.0), dist(6700.0));
}

TEST(ColorTemperature, RgbHasUnitLuminanceAndWarmIsRed) {
    for (double k : {1500.0, 2700.0, 6504.0, 12000.0}) {
        glm::vec3 rgb = blackbodyColor(k).rgbLinear;
        EXPECT_NEAR(0.2126729 * rgb.r + 0.7151522 * rgb.g + 0.0721750 * rgb.b, 1.0, 1e-4) << k;
    }
    glm::vec3 warm = blackbodyColor(2700.0).rgbLinear, cool = blackbodyColor(10000.0).rgbLinear;
    EXPECT_GT(warm.r, warm.g);
    EXPECT_GT(warm.g, warm.b);
    EXPECT_GT(cool.b, cool.r);
    // Near D65 the colour is near white.
    glm::vec3 white = blackbodyColor(6504.0).rgbLinear;
    EXPECT_NEAR(white.r, 1.0, 0.08);
    EXPECT_NEAR(white.g, 1.0, 0.08);
    EXPECT_NEAR(white.b, 1.0, 0.08);
}

TEST(ColorTemperature, PlanckPeakFollowsWien) {
    // Wien's displacement law: lambda_max = 2.897771955e-3 / T.
    double peakNm = 2.897771955e6 / 5000.0;
    EXPECT_GT(planckRadiance(peakNm, 5000.0), planckRadiance(peakNm - 5.0, 5000.0));
    EXPECT_GT(planckRadiance(peakNm, 5000.0), planckRadiance(peakNm + 5.0, 5000.0));
}
