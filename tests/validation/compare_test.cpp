// compare: identical images give zero error, a known scale gives the known relative error, masks and the
// floor leave pixels out, and the false-colour picture carries its legend.
#include "validation/compare.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

std::vector<float> gradient(int w, int h, float scale) {
    std::vector<float> p(size_t(w) * h * 4);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float* q = &p[(size_t(y) * w + x) * 4];
            q[0] = scale * (0.1f + x), q[1] = scale * (0.2f + y), q[2] = scale * 0.3f, q[3] = 1.0f;
        }
    return p;
}

TEST(Compare, IdenticalImagesHaveZeroError) {
    const std::vector<float> a = gradient(32, 16, 1.0f);
    const fl::validation::CompareStats s = fl::validation::compareImages(a, a, 32, 16, {});
    EXPECT_GT(s.pixels, 400u);
    EXPECT_EQ(s.meanRelative, 0.0);
    EXPECT_EQ(s.p95Relative, 0.0);
    EXPECT_EQ(s.maxRelative, 0.0);
}

TEST(Compare, ScaledImageGivesTheScaleAsRelativeError) {
    const std::vector<float> b = gradient(32, 16, 1.0f), a = gradient(32, 16, 1.1f);
    const fl::validation::CompareStats s = fl::validation::compareImages(a, b, 32, 16, {});
    EXPECT_NEAR(s.meanRelative, 0.1, 1e-6);
    EXPECT_NEAR(s.p95Relative, 0.1, 1e-6);
    EXPECT_NEAR(s.meanSigned, 0.1, 1e-6);
    EXPECT_NEAR(s.ratioOfMeans, 1.1, 1e-6);
    const fl::validation::CompareStats darker = fl::validation::compareImages(gradient(32, 16, 0.8f), b, 32, 16, {});
    EXPECT_NEAR(darker.meanRelative, 0.2, 1e-6);
    EXPECT_NEAR(darker.meanSigned, -0.2, 1e-6);
}

TEST(Compare, MaskAndFloorLeavePixelsOut) {
    const int w = 8, h = 4;
    std::vector<float> b = gradient(w, h, 1.0f), a = b;
    a[0] = 100.0f; // pixel 0 wrong, but masked out
    fl::validation::CompareOptions o;
    o.mask.assign(size_t(w) * h, 1);
    o.mask[0] = 0;
    o.floor = 0.0;
    fl::validation::CompareStats s = fl::validation::compareImages(a, b, w, h, o);
    EXPECT_EQ(s.pixels, size_t(w * h - 1));
    EXPECT_EQ(s.maxRelative, 0.0);
    o.mask.clear();
    o.floor = 1e9; // everything below the floor
    s = fl::validation::compareImages(a, b, w, h, o);
    EXPECT_EQ(s.pixels, 0u);
}

TEST(Compare, FalseColourPictureHasALegendBelowTheImage) {
    const int w = 160, h = 40;
    std::vector<double> rel(size_t(w) * h), y(size_t(w) * h, 1.0);
    for (int i = 0; i < w * h; ++i)
        rel[size_t(i)] = (i % w) / double(w) * 0.1;
    int outH = 0;
    const std::vector<uint8_t> img = fl::validation::falseColorPicture(rel, y, w, h, 0.1, outH);
    EXPECT_GT(outH, h);
    ASSERT_EQ(img.size(), size_t(w) * outH * 4);
    // The left of the image (0 error) is dark blue; the right (near 10%) is red.
    EXPECT_GT(img[(size_t(h / 2) * w + 0) * 4 + 2], img[(size_t(h / 2) * w + 0) * 4]);
    EXPECT_GT(img[(size_t(h / 2) * w + w - 1) * 4], img[(size_t(h / 2) * w + w - 1) * 4 + 2]);
    size_t white = 0; // the legend's labels
    for (int yy = h; yy < outH; ++yy)
        for (int x = 0; x < w; ++x)
            white += img[(size_t(yy) * w + x) * 4] == 255 && img[(size_t(yy) * w + x) * 4 + 1] == 255;
    EXPECT_GT(white, 20u);
}

} // namespace
