// Dispersion: the Cauchy fit from nd and Vd is exact at the d line and reproduces Vd from nF and nC.
#include "optics/glass.h"

#include <gtest/gtest.h>

namespace fl::optics {
namespace {

TEST(Glass, CauchyFitExactAtDLineAndMatchesAbbe) {
    const Medium bk7{1.5168, 64.17};
    EXPECT_NEAR(bk7.iorAt(kDLineNm), 1.5168, 1e-12);
    // The fit's constants are those of F = 486.1 nm, C = 656.3 nm.
    EXPECT_NEAR((1.5168 - 1.0) / (bk7.iorAt(486.1) - bk7.iorAt(656.3)), 64.17, 1e-3);
    // With the precise line wavelengths it is within 0.1%.
    const double vdPrecise = (1.5168 - 1.0) / (bk7.iorAt(486.1327) - bk7.iorAt(656.2725));
    EXPECT_NEAR(vdPrecise, 64.17, 64.17e-3);
    EXPECT_GT(bk7.iorAt(400.0), bk7.iorAt(700.0));
    EXPECT_TRUE(bk7.hasDispersion());
}

TEST(Glass, NoAbbeMeansConstantIndex) {
    const Medium m{1.6751, 0.0};
    EXPECT_FALSE(m.hasDispersion());
    EXPECT_DOUBLE_EQ(m.iorAt(400.0), 1.6751);
    EXPECT_DOUBLE_EQ(m.iorAt(700.0), 1.6751);
    EXPECT_TRUE(Medium::air().isAir());
}

} // namespace
} // namespace fl::optics
