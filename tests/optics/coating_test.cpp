// Coatings: energy conservation, the quarter-wave condition, single layer against the matrix method.
#include "core/error.h"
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

// The typical multilayer (quarter-half-quarter): at its design wavelength the half wave is absent and the
// two quarter waves reflect ((n3^2 - ns n1^2) / (n3^2 + ns n1^2))^2, zero for n3 = n1 sqrt(ns) (Macleod,
// Thin-Film Optical Filters, ch. 4); across the visible it stays far below the bare glass and below one
// MgF2 layer, on crown and on dense flint glass.
TEST(Coating, TypicalMultilayerAgainstItsClosedForm) {
    for (double ns : {1.52, 1.75, 1.9}) {
        SCOPED_TRACE(ns);
        const Coating c = typicalMultilayerCoating(ns, true);
        ASSERT_EQ(c.layers.size(), 3u);
        EXPECT_EQ(c.layers.front().index, 1.38); // MgF2 against the air
        EXPECT_NEAR(multilayerReflectance(1.0, c.layers, ns, 1.0, kTypicalMultilayerDesignNm), 0.0, 1e-12);
        double multi = 0.0, single = 0.0;
        int n = 0;
        for (double l = 420.0; l <= 680.0; l += 10.0, ++n) {
            multi += multilayerReflectance(1.0, c.layers, ns, 1.0, l);
            single += singleLayerReflectance(1.0, 1.38, quarterWaveThicknessNm(550.0, 1.38), ns, 1.0, l);
        }
        multi /= n, single /= n;
        const double bare = std::pow((ns - 1.0) / (ns + 1.0), 2.0);
        EXPECT_LT(multi, 0.005);
        EXPECT_LT(multi, 0.7 * single);
        EXPECT_LT(multi, 0.1 * bare);
        // The stack reversed for a surface with the air behind it: MgF2 still faces the air.
        EXPECT_EQ(typicalMultilayerCoating(ns, false).layers.back().index, 1.38);
    }
}

TEST(Coating, PolicyCoatsOnlyBareGlassAirSurfaces) {
    Lens lens;
    const Medium glass{1.5168, 64.17}, flint{1.7, 30.0};
    lens.surfaces = {test::sphere(50.0, 5.0, glass, 12.0), test::sphere(-30.0, 2.0, flint, 12.0), // cemented
                     test::sphere(-200.0, 3.0, Medium::air(), 12.0), test::stop(5.0, 6.0),
                     test::sphere(40.0, 4.0, glass, 10.0), test::sphere(0.0, 40.0, Medium::air(), 10.0)};
    lens.surfaces[4].coating.kind = CoatingKind::SingleLayer; // the file's own coating
    Lens autoLens = lens, none = lens, single = lens, multi = lens;
    applyCoatingPolicy(autoLens, CoatingPolicy::Auto);
    applyCoatingPolicy(none, CoatingPolicy::None);
    applyCoatingPolicy(single, CoatingPolicy::Single);
    applyCoatingPolicy(multi, CoatingPolicy::Multi);
    const double nGlass = glass.iorAt(kTypicalMultilayerDesignNm);
    EXPECT_EQ(autoLens.surfaces[0].coating, typicalMultilayerCoating(nGlass, true));
    EXPECT_EQ(autoLens.surfaces[1].coating.kind, CoatingKind::None); // glass to glass: cemented, not coated
    EXPECT_EQ(autoLens.surfaces[2].coating, typicalMultilayerCoating(flint.iorAt(kTypicalMultilayerDesignNm), false));
    EXPECT_EQ(autoLens.surfaces[3].coating.kind, CoatingKind::None); // the stop
    EXPECT_EQ(autoLens.surfaces[4].coating, lens.surfaces[4].coating); // kept
    EXPECT_EQ(multi.surfaces[4].coating, typicalMultilayerCoating(nGlass, true)); // replaced
    EXPECT_EQ(single.surfaces[5].coating.kind, CoatingKind::SingleLayer);
    EXPECT_EQ(single.surfaces[5].coating.layerIndex, 1.38);
    for (const Surface& s : none.surfaces) EXPECT_EQ(s.coating.kind, CoatingKind::None);
    // Coated, the front surface reflects far less than bare at normal incidence.
    EXPECT_LT(surfaceReflectance(autoLens, 0, false, 1.0, 550.0), 0.1 * surfaceReflectance(none, 0, false, 1.0, 550.0));
    EXPECT_EQ(parseCoatingPolicy("off"), CoatingPolicy::None);
    EXPECT_EQ(parseCoatingPolicy("multi"), CoatingPolicy::Multi);
    EXPECT_THROW(parseCoatingPolicy("double"), UserError);
}

} // namespace
} // namespace fl::optics
