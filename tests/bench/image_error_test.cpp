// The benchmark's measures against hand-computed values.
#include "bench/bench_files.h"
#include "bench/image_error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fl::bench {
namespace {

std::vector<float> image(std::initializer_list<float> rgb) { // pixels of (v, v, v, alpha)
    std::vector<float> out;
    for (float v : rgb) out.insert(out.end(), {v, v, v, 1.0f});
    return out;
}

TEST(ImageError, ScaledImageHasTheScaleAsRelativeError) {
    const std::vector<float> ref = image({1.0f, 2.0f, 0.0f, 4.0f});
    const std::vector<float> value = image({1.1f, 2.2f, 0.0f, 4.4f});
    const ImageError e = imageError(value, ref);
    EXPECT_NEAR(e.l1, 0.1, 1e-6);
    EXPECT_NEAR(e.relativeRmse, 0.1, 1e-6);
    // rmse = 0.1 * sqrt((1 + 4 + 0 + 16) / 4)
    EXPECT_NEAR(e.rmse, 0.1 * std::sqrt(21.0 / 4.0), 1e-6);
    const ImageError self = imageError(ref, ref);
    EXPECT_EQ(self.l1, 0.0);
    EXPECT_EQ(self.rmse, 0.0);
}

TEST(ImageError, DarkReferenceGivesFiniteFigures) {
    const std::vector<float> dark = image({0.0f, 0.0f});
    EXPECT_EQ(imageError(dark, dark).l1, 0.0);
    EXPECT_EQ(imageError(image({0.0f, 3.0f}), dark).l1, 1.0);
    EXPECT_TRUE(std::isfinite(imageError(image({0.0f, 3.0f}), dark).relativeRmse));
}

TEST(ImageError, HalvesNoiseIsHalfTheirDifference) {
    // a = r + d, b = r - d: the mean is r and its error against the truth is estimated as |d| / r.
    const std::vector<float> a = image({1.2f, 2.0f, 3.3f}), b = image({0.8f, 2.0f, 2.7f});
    const ImageError n = halvesNoise(a, b);
    EXPECT_NEAR(n.l1, (0.2 + 0.0 + 0.3) / (1.0 + 2.0 + 3.0), 1e-6);
    EXPECT_NEAR(n.rmse, std::sqrt((0.04 + 0.0 + 0.09) / 3.0), 1e-6);
}

TEST(Pareto, KeepsOnlyUndominatedPoints) {
    // (time, error): (1, 5) (2, 3) (3, 4) dominated by (2, 3); (4, 1); (4, 2) dominated by (4, 1); (5, 1) too.
    const std::vector<double> t = {1, 2, 3, 4, 4, 5}, e = {5, 3, 4, 1, 2, 1};
    const std::vector<bool> f = paretoFront(t, e);
    const std::vector<bool> expected = {true, true, false, true, false, false};
    EXPECT_EQ(f, expected);
}

TEST(FileStem, IsSafe) {
    EXPECT_EQ(fileStem("nikon-28-75mm-US5835272"), "nikon-28-75mm-us5835272");
    EXPECT_EQ(fileStem("a b/c"), "a-b-c");
    EXPECT_EQ(fileStem("10"), "10");
}

} // namespace
} // namespace fl::bench
