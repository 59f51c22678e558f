// The starburst has no edge: it is as large as the source needs, its border lies below the threshold, its
// spikes follow the far field of a straight blade edge, and the whole pattern still holds the source's energy.
// References, derived independently of the code (docs/FACTS.md, "Far field of an aperture edge"):
//   - Fraunhofer diffraction of a straight edge of length L in an aperture of area A (pupil radius R):
//     the power per unit angle across its spike, at an angle theta along the edge's normal, is
//         P(theta) = L lambda / (4 pi^2 A R theta^2)        (per unit irradiance; L, A in units of R, R^2);
//     for a regular N-gon whose corners lie on the unit circle L = 2 sin(pi / N), A = N sin(2 pi / N) / 2.
//     An odd N-gon has 2N spikes, each from one edge. The decade checked spans the FFT texture, the blend and
//     the analytic far field, so the far field carries the energy the FFT holds there (Parseval's split of the
//     unit total between the core and the tails is kept across the blend).
#include "family_harness.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fl::test {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kPupilMm = 20.0; // the harness's entrance pupil
constexpr double kLambdaNm = 550.0;

flare_family::FlareFamilySettings starburstAlone(int blades) {
    flare_family::FlareFamilySettings fs = nothing();
    fs.starburst = true;
    fs.solo = flare_family::FamilyPart::Starburst;
    fs.starburstSettings.aperture.blades = blades;
    fs.starburstSettings.wavelengthsNm = {kLambdaNm};
    return fs;
}

struct Frame {
    FamilyRender r;
    uint32_t w = 0, h = 0;
    // Angle from the image centre, direction (lens x right, y up) and solid angle of pixel (x, y).
    double theta(uint32_t x, uint32_t y) const { return std::atan(std::hypot(tx(x), ty(y))); }
    double phi(uint32_t x, uint32_t y) const { return std::atan2(ty(y), tx(x)); }
    double tx(uint32_t x) const { return ((x + 0.5) / w * 2.0 - 1.0) * r.frame.tanHalfFovX; }
    double ty(uint32_t y) const { return (1.0 - (y + 0.5) / h * 2.0) * r.frame.tanHalfFovY; }
    double solidAngle(uint32_t x, uint32_t y) const {
        const double c = std::cos(theta(x, y));
        return (2.0 * r.frame.tanHalfFovX / w) * (2.0 * r.frame.tanHalfFovY / h) * c * c * c;
    }
    double value(uint32_t x, uint32_t y) const { return r.hdr[(size_t(y) * w + x) * 4]; } // red
};

// The sun straight ahead at `irradiance` (pre-exposed: lux * exposure), a camera of vertical field fovDeg.
Frame renderSun(int blades, double irradiance, double fovDeg, uint32_t w, uint32_t h) {
    const std::string scene = sceneWithLights("far_field", {});
    Frame f;
    f.w = w;
    f.h = h;
    f.r = renderFamily(scene, w, h,
                       [&](render::FrameSettings& s) {
                           lookAlongMinusZ(s);
                           s.camera.positionWorld = {0.0f, 10.0f, 0.0f}; // the ground far below the frame
                           s.camera.targetWorld = {0.0f, 10.0f, -10.0f};
                           s.camera.verticalFovDeg = float(fovDeg);
                           s.sun.illuminanceLux = irradiance;
                           s.sun.colorLinear = {1.0f, 1.0f, 1.0f};
                           s.sun.directionToSunWorld = {0.0f, 0.0f, -1.0f};
                       },
                       starburstAlone(blades));
    return f;
}

TEST(StarburstFarField, SpikeFollowsTheStraightEdgeFarFieldOverADecadeOfAngle) {
    const int blades = 5; // odd: each spike comes from one edge (no parallel edge to interfere with)
    // Pixels of 8.5 microradians: the texture's core is sampled finely from a tenth of its half angle out.
    const double irradiance = 5e-5;
    Frame f = renderSun(blades, irradiance, 0.5, 1024, 1024);
    ASSERT_EQ(f.r.validationMessages, 0u);
    const double L = 2.0 * std::sin(kPi / blades), A = 0.5 * blades * std::sin(2.0 * kPi / blades);
    const double R = 0.5 * kPupilMm * 1e-3, lambda = kLambdaNm * 1e-9;
    const double k = L * lambda / (4.0 * kPi * kPi * A * R); // P(theta) = k / theta^2
    // The texture's half angle: 512 bins over the grid's 2 * 2.5 pupil radii (starburst.h).
    const double textureHalfRad = 0.5 * 512 * lambda / (2.0 * 2.5 * 0.5 * kPupilMm * 1e-3);
    // The 2N spikes lie along the edge normals (2k + 1) pi / N and their opposites: every multiple of pi / N. Each
    // one's sector reaches halfway to the next spike.
    const double spacing = kPi / blades;
    const double theta0 = 0.1 * textureHalfRad;
    const int bins = 5;
    for (int b = 0; b < bins; ++b) {
        const double t1 = theta0 * std::pow(10.0, double(b) / bins), t2 = theta0 * std::pow(10.0, double(b + 1) / bins);
        std::vector<double> energy(size_t(2 * blades), 0.0);
        for (uint32_t y = 0; y < f.h; ++y)
            for (uint32_t x = 0; x < f.w; ++x) {
                const double th = f.theta(x, y);
                if (th < t1 || th >= t2) continue;
                const double u = f.phi(x, y) / spacing;
                const int q = int(std::lround(u) + 2 * blades) % (2 * blades);
                energy[size_t(q)] += f.value(x, y) * f.solidAngle(x, y);
            }
        const double expected = irradiance * k * (1.0 / t1 - 1.0 / t2);
        std::printf("theta %.3g..%.3g rad (%.2f..%.2f of the texture), spike power / straight-edge law:", t1, t2,
                    t1 / textureHalfRad, t2 / textureHalfRad);
        for (int q = 0; q < 2 * blades; ++q) {
            std::printf(" %.3f", energy[size_t(q)] / expected);
            EXPECT_NEAR(energy[size_t(q)] / expected, 1.0, 0.10) << "spike " << q << ", theta " << t1 << ".." << t2;
        }
        std::printf("\n");
    }
}

TEST(StarburstFarField, BorderBelowAThousandthOfDisplayWhite) {
    // Two source levels, ten times apart: the sprite grows with the source, its border stays dark.
    for (double irradiance : {0.05, 0.5}) {
        SCOPED_TRACE(irradiance);
        Frame f = renderSun(6, irradiance, 30.0, 400, 400);
        ASSERT_EQ(f.r.validationMessages, 0u);
        ASSERT_EQ(f.r.starbursts, 1u);
        double border = 0.0, inner = 0.0;
        // The sprite's half size from the frame itself: the outermost lit pixel along the rows through the centre.
        uint32_t lastLit = f.w / 2;
        for (uint32_t x = f.w / 2; x < f.w; ++x)
            for (uint32_t y = 0; y < f.h; ++y)
                if (f.value(x, y) > 0.0f) lastLit = std::max(lastLit, x);
        ASSERT_LT(lastLit, f.w - 2) << "the sprite must fit in the frame for this test";
        const uint32_t half = lastLit - f.w / 2;
        for (uint32_t y = 0; y < f.h; ++y)
            for (uint32_t x = 0; x < f.w; ++x) {
                const double v = f.value(x, y);
                const uint32_t dx = x >= f.w / 2 ? x - f.w / 2 : f.w / 2 - 1 - x;
                const uint32_t dy = y >= f.h / 2 ? y - f.h / 2 : f.h / 2 - 1 - y;
                if (std::max(dx, dy) + 2 >= half && std::max(dx, dy) <= half) border = std::max(border, v);
                if (std::max(dx, dy) * 2 >= half && std::max(dx, dy) * 3 <= 2 * half) inner = std::max(inner, v);
            }
        std::printf("irradiance %.3g: sprite half %u px, border max %.3g, max at half to two thirds %.3g\n",
                    irradiance, half, border, inner);
        EXPECT_LT(border, 1e-3);
        EXPECT_GT(inner, 1e-3); // the spikes reach well out: the sprite is not larger than it needs
    }
}

} // namespace
} // namespace fl::test
