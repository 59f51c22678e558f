// Starburst: spikes perpendicular to the blade edges (2n for odd n, n for even n), the Airy ring of a
// circular pupil at 1.22 lambda / D and its doubling with the wavelength, Parseval energy.
#include "flare_family/starburst.h"
#include "support/gpu_test.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

namespace fl::test {
namespace {

class Starburst : public GpuTest {};

flare_family::StarburstSettings small(int blades) {
    flare_family::StarburstSettings s;
    s.aperture.blades = blades;
    s.fftSize = 256;
    s.textureSize = 512;
    s.wavelengths = 4;
    return s;
}

// Power summed over radii [r0, r1] bins along each of 720 directions (spectrum unshifted, n x n).
std::vector<double> angularProfile(const std::vector<float>& p, int n, double r0, double r1) {
    std::vector<double> prof(720, 0.0);
    for (int a = 0; a < 720; ++a) {
        const double phi = a * std::numbers::pi / 360.0;
        for (double r = r0; r <= r1; r += 0.5) {
            const double fx = r * std::cos(phi), fy = r * std::sin(phi);
            const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
            const double tx = fx - x0, ty = fy - y0;
            auto at = [&](int x, int y) { return double(p[size_t((y + n) % n) * n + size_t((x + n) % n)]); };
            prof[size_t(a)] += (1 - ty) * ((1 - tx) * at(x0, y0) + tx * at(x0 + 1, y0)) +
                               ty * ((1 - tx) * at(x0, y0 + 1) + tx * at(x0 + 1, y0 + 1));
        }
    }
    return prof;
}

// Directions (deg) of the profile's strong local maxima (4x the 10th percentile).
std::vector<double> spikes(const std::vector<double>& prof) {
    std::vector<double> sorted = prof;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 10, sorted.end());
    const double floor = sorted[sorted.size() / 10]; // the background between spikes
    std::vector<double> out;
    const int m = int(prof.size());
    for (int a = 0; a < m; ++a) {
        bool peak = prof[size_t(a)] > 4.0 * floor;
        for (int d = 1; d <= 8 && peak; ++d)
            peak = prof[size_t(a)] >= prof[size_t((a + d) % m)] && prof[size_t(a)] > prof[size_t((a - d + m) % m)];
        if (peak) out.push_back(a * 0.5);
    }
    return out;
}

double angleDistanceDeg(double a, double b) {
    const double d = std::fmod(std::abs(a - b), 360.0);
    return std::min(d, 360.0 - d);
}

TEST_F(Starburst, SpikesPerpendicularToTheBladesTwoNForOddNForEven) {
    for (int blades : {5, 6, 7, 8}) {
        flare_family::StarburstSettings s = small(blades);
        s.aperture.rotationDeg = 10.0;
        flare_family::StarburstPass pass;
        pass.init(ctx, s, 10.0);
        const std::vector<double> prof = angularProfile(pass.readPowerSpectrum(), 256, 16.0, 60.0);
        const std::vector<double> found = spikes(prof);
        pass.destroy();
        // Each edge's normal (and its opposite) is a spike: blade k's edge normal at rot + (2k + 1) pi / n.
        std::vector<double> expected;
        for (int k = 0; k < blades; ++k)
            for (double flip : {0.0, 180.0}) {
                const double a = std::fmod(s.aperture.rotationDeg + (2 * k + 1) * 180.0 / blades + flip, 360.0);
                bool dup = false;
                for (double e : expected) dup = dup || angleDistanceDeg(e, a) < 1.0;
                if (!dup) expected.push_back(a);
            }
        EXPECT_EQ(int(expected.size()), blades % 2 ? 2 * blades : blades);
        ASSERT_EQ(found.size(), expected.size()) << blades << " blades";
        for (double e : expected) {
            double best = 360.0;
            for (double f : found) best = std::min(best, angleDistanceDeg(e, f));
            EXPECT_LT(best, 2.0) << blades << " blades, expected spike at " << e << " deg";
        }
    }
}

// Radius (rad) of the first minimum of the radial profile along +x of the raw texture.
double firstMinimumRad(const flare_family::StarburstPass& pass) {
    const std::vector<float> t = pass.readTexture(false);
    const int m = pass.textureSize();
    const double texel = 2.0 * pass.halfAngleRad() / m;
    const int row = m / 2; // texel centres at +0.5: row m/2 is half a texel above the axis
    double prev = 1e30;
    for (int i = m / 2; i < m - 1; ++i) {
        const double v = t[(size_t(row) * m + i) * 4 + 1];
        const double next = t[(size_t(row) * m + i + 1) * 4 + 1];
        if (v < prev && v <= next) {
            // Parabolic refinement through the three samples.
            const double denom = prev - 2.0 * v + next;
            const double off = denom > 0.0 ? 0.5 * (prev - next) / denom : 0.0;
            return (i + 0.5 + off - 0.5 * m) * texel;
        }
        prev = v;
    }
    return 0.0;
}

TEST_F(Starburst, AiryRingAtFraunhoferAngleAndDoublesWithTheWavelength) {
    const double pupilMm = 10.0;
    double at500 = 0.0;
    for (double lambda : {500.0, 1000.0}) {
        flare_family::StarburstSettings s = small(0);
        s.fftSize = 512;
        s.padding = 4;        // the first zero at 1.22 * 4 * 1.25 = 6.1 bins
        s.textureSize = 1024; // texel = n / m = 0.5 frequency bins
        s.wavelengthsNm = {lambda};
        flare_family::StarburstPass pass;
        pass.init(ctx, s, pupilMm);
        const double r = firstMinimumRad(pass);
        pass.destroy();
        // Airy: first zero at 1.22 lambda / D (sampling of the pupil edge and the grid: a few percent).
        EXPECT_NEAR(r / (1.22 * lambda * 1e-6 / pupilMm), 1.0, 0.05) << lambda << " nm";
        if (lambda == 500.0) at500 = r;
        else EXPECT_NEAR(r / at500, 2.0, 0.02);
    }
}

TEST_F(Starburst, EnergyEqualsTheApertureAreaTerm) {
    flare_family::StarburstSettings s = small(6);
    s.aperture.softness = 0.02;
    s.spiralTaps = 12;
    flare_family::StarburstPass pass;
    pass.init(ctx, s, 10.0);
    const int n = pass.fftSize();
    const std::vector<float> p = pass.readPowerSpectrum();
    double sumP = 0.0, sumT2 = 0.0;
    for (float v : p) sumP += v;
    for (float t : pass.transmission()) sumT2 += double(t) * t;
    // Parseval for the unnormalised DFT: sum |F|^2 = n^2 sum |t|^2.
    EXPECT_NEAR(sumP / (double(n) * n * sumT2), 1.0, 0.01);
    // The drawn pattern: per channel, the integral of intensity (sr^-1) over solid angle is 1 (the
    // weights of each channel sum to 1), before and after the spiral filter.
    const int m = pass.textureSize();
    const double texel = 2.0 * pass.halfAngleRad() / m;
    for (bool filtered : {false, true}) {
        const std::vector<float> t = pass.readTexture(filtered);
        for (int c = 0; c < 3; ++c) {
            double e = 0.0;
            for (size_t i = 0; i < size_t(m) * m; ++i) e += t[i * 4 + size_t(c)];
            EXPECT_NEAR(e * texel * texel, 1.0, 0.01) << (filtered ? "filtered" : "raw") << " channel " << c;
        }
    }
    pass.destroy();
}

} // namespace
} // namespace fl::test
