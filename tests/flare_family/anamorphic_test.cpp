// Anamorphic streaks: off by default for spherical lenses; the streak holds exactly the configured fraction
// (times the tint) of the thresholded highlights' energy, computed here on the CPU from the frame without the
// streak; its direction follows the angle; its length follows the squeeze. The streak is read from the
// anamorphic view (the streak alone over black): added to the half-float frame, the smallest streak values
// would round away (a bias of several per cent), alone they keep their precision.
#include "family_harness.h"

#include "flare_family/anamorphic.h"
#include "optics/lens_io.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fl::test {
namespace {

TEST(Anamorphic, OffByDefaultForSphericalLenses) {
    const optics::Lens lens = optics::readLens(std::string(FLARELAB_REPO_DIR) + "/lenses/nikon-28-75mm.lens");
    EXPECT_FALSE(flare_family::defaultAnamorphic(lens));
    optics::Lens named = lens;
    named.name = "Test Anamorphic 50mm";
    EXPECT_TRUE(flare_family::defaultAnamorphic(named));
}

constexpr uint32_t kW = 256, kH = 128;

// A small pool of light on the floor, well inside the frame (a lamp 0.25 m above the floor, 4 m ahead).
const std::string& poolScene() {
    static const std::string path = sceneWithLights("anamorphic", {{0.0, 0.25, -4.0}}, 40.0);
    return path;
}

flare_family::FlareFamilySettings streakOnly(double threshold, double angleDeg, double squeeze, glm::dvec3 tint) {
    flare_family::FlareFamilySettings fs = nothing();
    fs.anamorphic = true;
    fs.anamorphicSettings.threshold = threshold;
    fs.anamorphicSettings.energyFraction = 0.05;
    fs.anamorphicSettings.angleDeg = angleDeg;
    fs.anamorphicSettings.squeeze = squeeze;
    fs.anamorphicSettings.lengthFraction = 0.02; // 10 e-folding lengths at squeeze 2 stay inside the frame
    fs.anamorphicSettings.tint = tint;
    fs.solo = flare_family::FamilyPart::Anamorphic;
    return fs;
}

double luminance(const float* p) { return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]; }

struct Moments {
    glm::dvec3 sum{0.0};
    double varX = 0.0, varY = 0.0; // luminance-weighted, about the centroid, in pixels^2
};

// `image(i)`: the RGB of pixel i.
template <class F> Moments moments(F image) {
    Moments m;
    double s = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, syy = 0.0;
    for (uint32_t y = 0; y < kH; ++y)
        for (uint32_t x = 0; x < kW; ++x) {
            const glm::dvec3 c = image(size_t(y) * kW + x);
            m.sum += c;
            const double v = 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z;
            s += v, sx += v * x, sy += v * y, sxx += v * x * x, syy += v * y * y;
        }
    m.varX = sxx / s - (sx / s) * (sx / s);
    m.varY = syy / s - (sy / s) * (sy / s);
    return m;
}

struct Streak {
    Moments highlights, streak;
    uint32_t validationMessages = 0;
};

// The frame without and with the streak; the highlights as the prefilter defines them (colour kept,
// L (Y - threshold) / Y above the threshold), at full resolution.
Streak renderStreak(double thresholdFraction, double angleDeg, double squeeze, glm::dvec3 tint) {
    const FamilyRender base = renderFamily(poolScene(), kW, kH, lookAlongMinusZ, nothing());
    double peak = 0.0;
    for (size_t i = 0; i < size_t(kW) * kH; ++i) peak = std::max(peak, luminance(&base.hdr[i * 4]));
    const double threshold = thresholdFraction * peak;
    const FamilyRender with =
        renderFamily(poolScene(), kW, kH, lookAlongMinusZ, streakOnly(threshold, angleDeg, squeeze, tint));
    Streak out;
    out.highlights = moments([&](size_t i) {
        const float* p = &base.hdr[i * 4];
        const double y = luminance(p);
        return y > threshold ? glm::dvec3(p[0], p[1], p[2]) * ((y - threshold) / y) : glm::dvec3(0.0);
    });
    out.streak = moments([&](size_t i) { return glm::dvec3(with.hdr[i * 4], with.hdr[i * 4 + 1], with.hdr[i * 4 + 2]); });
    out.validationMessages = base.validationMessages + with.validationMessages;
    return out;
}

TEST(Anamorphic, TheStreakAloneHoldsTheConfiguredFractionOfTheThresholdedEnergy) {
    const glm::dvec3 tint(0.6, 0.8, 1.0);
    const Streak s = renderStreak(0.5, 0.0, 1.0, tint);
    ASSERT_GT(s.highlights.sum.y, 0.0);
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(s.streak.sum[c] / (0.05 * tint[c] * s.highlights.sum[c]), 1.0, 0.01) << "channel " << c;
    EXPECT_EQ(s.validationMessages, 0u);
}

TEST(Anamorphic, AngleSetsTheDirectionAndSqueezeTheLength) {
    const glm::dvec3 white(1.0);
    const Streak horizontal = renderStreak(0.5, 0.0, 1.0, white);
    const Streak longer = renderStreak(0.5, 0.0, 2.0, white);
    // Direction, with a long streak (squeeze 4): at angle 0 its spread along x far exceeds y, at 90 the other
    // way (less: the frame is half as high, so the vertical streak is cut by the frame's edges).
    const Streak alongX = renderStreak(0.5, 0.0, 4.0, white);
    const Streak alongY = renderStreak(0.5, 90.0, 4.0, white);
    EXPECT_GT(alongX.streak.varX, 20.0 * alongX.streak.varY);
    EXPECT_GT(alongY.streak.varY, 5.0 * alongY.streak.varX);
    // Length: the added spread along x (the streak's variance minus the highlights') is the blur kernel's
    // variance. The kernel is exp(-|k| / L) over integer steps of the quarter-resolution image (L = lengthFraction
    // * squeeze * low-res width, taps far beyond 4 L), whose variance is 2 q / (1 - q)^2 with q = e^(-1/L), plus
    // the box downsample's (15/192) and the bilinear upsampling's (1/6), in low-res texels^2; 16 px^2 each.
    auto expectedVariancePx2 = [](double squeeze) {
        const double lowWidth = kW / 4.0, l = 0.02 * squeeze * lowWidth, q = std::exp(-1.0 / l);
        return 16.0 * (2.0 * q / ((1.0 - q) * (1.0 - q)) + 15.0 / 192.0 + 1.0 / 6.0);
    };
    auto addedVariance = [](const Streak& s) { return s.streak.varX - s.highlights.varX; };
    EXPECT_NEAR(addedVariance(horizontal) / expectedVariancePx2(1.0), 1.0, 0.05);
    EXPECT_NEAR(addedVariance(longer) / expectedVariancePx2(2.0), 1.0, 0.05);
    // Doubling the squeeze doubles the rms length (about: the fixed blur of the resampling aside).
    EXPECT_NEAR(std::sqrt(addedVariance(longer) / addedVariance(horizontal)), 2.0, 0.1);
    EXPECT_EQ(horizontal.validationMessages + longer.validationMessages + alongX.validationMessages +
                  alongY.validationMessages,
              0u);
}

} // namespace
} // namespace fl::test
