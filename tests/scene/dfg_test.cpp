// DFG LUT against closed forms at roughness 0 and a brute-force quadrature of the BRDF written here
// from the glTF specification (appendix B): D = a^2 / (pi (NoH^2 (a^2 - 1) + 1)^2), height-correlated
// V = 0.5 / (NoL sqrt(NoV^2 (1 - a^2) + a^2) + NoV sqrt(NoL^2 (1 - a^2) + a^2)), alpha = roughness^2.
#include "scene/dfg.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace fl::scene;

namespace {

const double kPi = 3.14159265358979323846;

// Integral over the hemisphere of D V w(VoH) NoL, w = 1 - (1-VoH)^5 (scale) or (1-VoH)^5 (bias).
void bruteForce(double mu, double roughness, double& scale, double& bias) {
    double alpha = roughness * roughness, a2 = alpha * alpha;
    double vx = std::sqrt(1 - mu * mu), vz = mu;
    const int nT = 1200, nP = 600; // phi over [0, pi], doubled by symmetry
    scale = bias = 0;
    for (int it = 0; it < nT; ++it) {
        double th = (it + 0.5) / nT * (kPi / 2);
        double st = std::sin(th), ct = std::cos(th);
        for (int ip = 0; ip < nP; ++ip) {
            double ph = (ip + 0.5) / nP * kPi;
            double lx = st * std::cos(ph), ly = st * std::sin(ph), lz = ct;
            double hx = vx + lx, hy = ly, hz = vz + lz;
            double hl = std::sqrt(hx * hx + hy * hy + hz * hz);
            hx /= hl, hy /= hl, hz /= hl;
            double voh = vx * hx + vz * hz;
            double d = a2 / (kPi * std::pow(hz * hz * (a2 - 1) + 1, 2));
            double v = 0.5 / (lz * std::sqrt(mu * mu * (1 - a2) + a2) + mu * std::sqrt(lz * lz * (1 - a2) + a2));
            double fc = std::pow(1 - voh, 5);
            double w = d * v * lz * st * (kPi / 2 / nT) * (kPi / nP) * 2;
            scale += (1 - fc) * w;
            bias += fc * w;
        }
    }
}

} // namespace

TEST(Dfg, RoughnessZeroIsSchlick) {
    for (double mu : {0.1, 0.5, 0.9, 1.0}) {
        DfgValue v = integrateDfg(mu, 0.0, 64);
        EXPECT_NEAR(v.scale + v.bias, 1.0, 1e-9) << mu;
        EXPECT_NEAR(v.bias, std::pow(1.0 - mu, 5.0), 1e-9) << mu;
    }
}

TEST(Dfg, MatchesBruteForceIntegration) {
    for (double roughness : {0.5, 0.8, 1.0}) {
        for (double mu : {0.25, 0.7, 1.0}) {
            double s, b;
            bruteForce(mu, roughness, s, b);
            DfgValue v = integrateDfg(mu, roughness, 4096);
            EXPECT_NEAR(v.scale, s, 0.004) << "mu " << mu << " roughness " << roughness;
            EXPECT_NEAR(v.bias, b, 0.004) << "mu " << mu << " roughness " << roughness;
            EXPECT_NEAR(ggxDirectionalAlbedo(mu, roughness, 4096), s + b, 0.006);
        }
    }
}

// Speed belongs to benchmarks, not to tests (docs/PERFORMANCE.md): this test checks energy only.
TEST(Dfg, LutEnergyAtMostOne) {
    DfgLut lut = generateDfgLut(64, 512);
    ASSERT_EQ(lut.texels.size(), 64u * 64u);
    for (const DfgTexel& t : lut.texels) {
        EXPECT_LE(t.scale + t.bias, 1.0f + 1e-5f);
        EXPECT_GE(t.scale, 0.0f);
        EXPECT_GE(t.bias, 0.0f);
        EXPECT_LE(t.average, 1.0f + 1e-4f);
    }
    // Smoothest row keeps nearly all energy; the roughest loses most of it at normal incidence.
    EXPECT_GT(lut.texels[63].albedo, 0.99f);
    EXPECT_LT(lut.texels[63 * 64 + 63].albedo, 0.35f);
    // Roughness 1, NdotV 1: a uniform-hemisphere Monte Carlo of the same BRDF (2e5 samples, written
    // separately in Python) gives 0.3070; at NdotV 0.5, 0.4508.
    EXPECT_NEAR(ggxDirectionalAlbedo(1.0, 1.0, 4096), 0.3070, 0.004);
    EXPECT_NEAR(ggxDirectionalAlbedo(0.5, 1.0, 4096), 0.4508, 0.004);
}
