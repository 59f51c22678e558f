// Coatings: energy conservation, the quarter-wave condition, single layer against the matrix method.
#include "optics/coating.h"
#include "test_lenses.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fl::optics {
namespace {

TEST(Coating, BareInterfaceFresnel) {
    const double n1 = 1.0, n2 = 1.5;
    EXPECT_NEAR(fresnelReflectance(n1, n2, 1.0), std::pow((n2 - n1) / (n2 + n1), 2.0), 1e-15);
    // Brewster: rp = 0, so R = Rs / 2.
    const double brewster = std::atan(n2 / n1);
    const double cosT = std::cos(std::asin(std::sin(brewster) / n2));
    const double rs = (n1 * std::cos(brewster) - n2 * cosT) / (n1 * std::cos(brewster) + n2 * cosT);
    EXPECT_NEAR(fresnelReflectance(n1, n2, std::cos(brewster)), 0.5 * rs * rs, 1e-14);
    EXPECT_DOUBLE_EQ(fresnelReflectance(1.5, 1.0, std::cos(0.8)), 1.0); // beyond the critical angle
    for (double c : {1.0, 0.9, 0.5, 0.1}) {
        // The matrix method with no layers is the bare interface, and R + T = 1.
        EXPECT_NEAR(multilayerReflectance(n1, {}, n2, c, 550.0), fresnelReflectance(n1, n2, c), 1e-14);
        EXPECT_NEAR(multilayerReflectance(n2, {}, n1, c, 550.0) + multilayerTransmittance(n2, {}, n1, c, 550.0), 1.0, 1e-14);
    }
}

TEST(Coating, QuarterWaveAtTheIdealIndexReflectsNothing) {
    const double n0 = 1.0, n2 = 1.52, n1 = std::sqrt(n0 * n2), lambda0 = 550.0;
    const double d = quarterWaveThicknessNm(lambda0, n1);
    EXPECT_NEAR(singleLayerReflectance(n0, n1, d, n2, 1.0, lambda0), 0.0, 1e-15);
    EXPECT_NEAR(multilayerReflectance(n0, {{n1, d}}, n2, 1.0, lambda0), 0.0, 1e-15);
    // Off the design wavelength it reflects, but less than the bare glass.
    const double r450 = singleLayerReflectance(n0, n1, d, n2, 1.0, 450.0);
    EXPECT_GT(r450, 1e-4);
    EXPECT_LT(r450, fresnelReflectance(n0, n2, 1.0));
    // MgF2 on crown glass: the textbook 1.3% (about ((n0 n2 - n1^2) / (n0 n2 + n1^2))^2).
    const double mgf2 = singleLayerReflectance(1.0, 1.38, quarterWaveThicknessNm(550.0, 1.38), 1.52, 1.0, 550.0);
    EXPECT_NEAR(mgf2, std::pow((1.52 - 1.38 * 1.38) / (1.52 + 1.38 * 1.38), 2.0), 1e-12);
}

TEST(Coating, SingleLayerClosedFormEqualsMatrices) {
    for (double c : {1.0, 0.95, 0.7, 0.3, 0.05})
        for (double lambda : {380.0, 480.0, 550.0, 700.0})
            for (double d : {50.0, 99.6, 250.0}) {
                const double closed = singleLayerReflectance(1.0, 1.38, d, 1.75, c, lambda);
                const double matrix = multilayerReflectance(1.0, {{1.38, d}}, 1.75, c, lambda);
                EXPECT_NEAR(closed, matrix, 1e-13) << c << " " << lambda << " " << d;
                // Light from the glass side sees the same reflectance (lossless stack).
                const double c2 = std::sqrt(1.0 - (1.0 - c * c) / (1.75 * 1.75));
                EXPECT_NEAR(singleLayerReflectance(1.75, 1.38, d, 1.0, c2, lambda), closed, 1e-12);
            }
}

TEST(Coating, MultilayerConservesEnergy) {
    const std::vector<CoatingLayer> stack = {{1.38, 99.6}, {2.05, 134.0}, {1.62, 84.9}, {1.46, 20.0}};
    for (double c : {1.0, 0.8, 0.5, 0.2})
        for (double lambda = 380.0; lambda <= 780.0; lambda += 50.0) {
            const double r = multilayerReflectance(1.0, stack, 1.6, c, lambda);
            const double t = multilayerTransmittance(1.0, stack, 1.6, c, lambda);
            EXPECT_GE(r, 0.0);
            EXPECT_NEAR(r + t, 1.0, 1e-12);
        }
    // Beyond the critical angle of the substrate side everything reflects.
    EXPECT_NEAR(multilayerReflectance(1.6, stack, 1.0, std::cos(1.0), 550.0), 1.0, 1e-12);
}

TEST(Coating, SurfaceReflectanceUsesTheLensCoating) {
    Lens lens;
    lens.surfaces = {test::sphere(50.0, 5.0, Medium{1.52, 0.0}, 10.0), test::sphere(-50.0, 40.0, Medium::air(), 10.0)};
    lens.surfaces[0].coating.kind = CoatingKind::SingleLayer;
    lens.surfaces[0].coating.designWavelengthNm = 550.0;
    lens.surfaces[0].coating.layerIndex = 0.0; // ideal
    EXPECT_NEAR(surfaceReflectance(lens, 0, false, 1.0, 550.0), 0.0, 1e-15);
    EXPECT_NEAR(surfaceReflectance(lens, 1, true, 1.0, 550.0), fresnelReflectance(1.52, 1.0, 1.0), 1e-15);
    lens.coatingThicknessOffsetNm = 30.0; // the global control detunes it
    EXPECT_GT(surfaceReflectance(lens, 0, false, 1.0, 550.0), 1e-4);
}

} // namespace
} // namespace fl::optics
