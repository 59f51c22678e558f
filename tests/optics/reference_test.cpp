// The Monte Carlo ghost reference: an analytic ghost power, 1/sqrt(N) convergence, symmetry, determinism.
#include "optics/coating.h"
#include "optics/reference.h"
#include "optics/spectrum.h"
#include "test_lenses.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fl::optics {
namespace {

// A glass plate (flat faces, n 1.5, 5 mm) with a wide front face and a 5 mm back clear aperture, no stop.
Lens plate() {
    Lens lens;
    lens.surfaces = {test::sphere(0.0, 5.0, Medium{1.5, 0.0}, 20.0), test::sphere(0.0, 5.0, Medium::air(), 5.0)};
    lens.sensorDistanceMm = 5.0; // afocal: put the sensor somewhere
    return lens;
}

ReferenceSettings plateSettings(double sunDeg, long rays) {
    ReferenceSettings s;
    s.sunXDeg = sunDeg;
    s.sunDiameterDeg = 0.0;
    s.raysPerPath = rays;
    s.width = 36, s.height = 24;
    s.wavelengths = 1; // constant index: every wavelength traces alike; one bin has RGB weight (1, 1, 1)
    s.ghosts = {Ghost{1, 0}};
    s.includeDirect = false;
    s.threads = 2;
    return s;
}

TEST(Reference, PlateGhostPowerIsReflectancesTimesThePassingPupil) {
    const double n = 1.5, thickness = 5.0, rb = 5.0;
    for (double sunDeg : {0.0, 20.0}) {
        SCOPED_TRACE(sunDeg);
        const double theta = sunDeg * std::numbers::pi / 180.0;
        const double thetaGlass = std::asin(std::sin(theta) / n);
        // The ghost meets the back face twice, 2 t tan(theta_glass) apart: only rays whose both hits lie in
        // the back aperture pass, the overlap of two discs of radius rb.
        const double d = 2.0 * thickness * std::tan(thetaGlass);
        const double overlap = 2.0 * rb * rb * std::acos(d / (2.0 * rb)) - 0.5 * d * std::sqrt(4.0 * rb * rb - d * d);
        const double rOut = fresnelReflectance(1.0, n, std::cos(theta));   // same at both faces, either side
        const double expected = overlap * std::cos(theta) * (1.0 - rOut) * rOut * rOut * (1.0 - rOut);
        const ReferenceImage img = renderGhostReference(plate(), plateSettings(sunDeg, 200000));
        ASSERT_EQ(img.paths.size(), 1u);
        const PathEstimate& e = img.paths[0];
        EXPECT_GT(e.standardErrorMm2, 0.0);
        EXPECT_LT(e.relativeError(), 0.01);
        EXPECT_NEAR(e.powerMm2, expected, 3.5 * e.standardErrorMm2) << "expected " << expected;
        // The image holds the same power: sum of irradiance times pixel area (grey path: equal channels).
        double imagePower = 0.0;
        for (size_t i = 0; i < img.ghostsRgba.size(); i += 4) imagePower += img.ghostsRgba[i + 1];
        imagePower *= img.pixelWidthMm * img.pixelHeightMm;
        EXPECT_NEAR(imagePower, e.powerMm2, 1e-4 * e.powerMm2);
    }
}

TEST(Reference, StandardErrorFallsAsOneOverSqrtN) {
    const ReferenceImage small = renderGhostReference(plate(), plateSettings(20.0, 4096));
    ReferenceSettings s = plateSettings(20.0, 16 * 4096);
    s.seed = 7;
    const ReferenceImage large = renderGhostReference(plate(), s);
    const double ratio = small.paths[0].standardErrorMm2 / large.paths[0].standardErrorMm2;
    EXPECT_GT(ratio, 4.0 / 1.3);
    EXPECT_LT(ratio, 4.0 * 1.3);
    const double both = std::hypot(small.paths[0].standardErrorMm2, large.paths[0].standardErrorMm2);
    EXPECT_NEAR(small.paths[0].powerMm2, large.paths[0].powerMm2, 4.0 * both);
}

TEST(Reference, ReproducibleAndIndependentOfThreads) {
    ReferenceSettings s = plateSettings(20.0, 10000);
    s.threads = 1;
    const ReferenceImage one = renderGhostReference(plate(), s);
    s.threads = 3;
    const ReferenceImage three = renderGhostReference(plate(), s);
    EXPECT_EQ(one.ghostsRgba, three.ghostsRgba);
    EXPECT_EQ(one.paths[0].powerMm2, three.paths[0].powerMm2);
    s.seed = 2;
    EXPECT_NE(renderGhostReference(plate(), s).paths[0].powerMm2, one.paths[0].powerMm2);
}

// Sum |I(x) - I(-x)| / sum I over the green channel: 0 for an image symmetric under x -> -x.
double mirrorAsymmetry(const ReferenceImage& img) {
    double diff = 0.0, total = 0.0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const float a = img.ghostsRgba[(static_cast<size_t>(y) * img.width + x) * 4 + 1];
            const float b = img.ghostsRgba[(static_cast<size_t>(y) * img.width + (img.width - 1 - x)) * 4 + 1];
            diff += std::abs(a - b), total += a;
        }
    return diff / total;
}

TEST(Reference, SymmetricLensGivesMirrorSymmetricGhosts) {
    const Lens lens = test::libraryLens("dgauss-50mm.lens");
    ReferenceSettings s;
    s.raysPerPath = 16384;
    s.width = 12, s.height = 8;
    s.wavelengths = 4;
    s.includeDirect = false;
    s.pilotGrid = 32;
    s.sunYDeg = 8.0; // in the y-z plane: the ghosts are symmetric about it
    const double symmetric = mirrorAsymmetry(renderGhostReference(lens, s));
    s.sunXDeg = 6.0; // now they are not
    const double tilted = mirrorAsymmetry(renderGhostReference(lens, s));
    std::printf("mirror asymmetry: sun in the y-z plane %.3f, tilted %.3f\n", symmetric, tilted);
    EXPECT_LT(symmetric, 0.12);
    EXPECT_GT(tilted, 3.0 * symmetric);
}

TEST(Spectrum, ColourMatchingAndRec709) {
    EXPECT_NEAR(cieXyzAt(555.0).y, 1.0, 1e-12);
    EXPECT_NEAR(cieXyzAt(600.0).x, 1.0622, 1e-12);
    EXPECT_NEAR(cieXyzAt(557.5).y, 0.5 * (1.0 + 0.995), 1e-12);
    EXPECT_EQ(cieXyzAt(900.0), glm::dvec3(0.0));
    // D65 white (X, Y, Z) = (0.95047, 1, 1.08883) maps to RGB (1, 1, 1).
    const glm::dvec3 white = linearRec709FromXyz({0.95047, 1.0, 1.08883});
    EXPECT_NEAR(white.r, 1.0, 1e-3);
    EXPECT_NEAR(white.g, 1.0, 1e-3);
    EXPECT_NEAR(white.b, 1.0, 1e-3);
    const std::vector<glm::dvec3> w = spectralRgbWeights(wavelengthBinsNm(16));
    glm::dvec3 sum(0.0);
    for (const glm::dvec3& v : w) sum += v;
    EXPECT_NEAR(sum.r, 1.0, 1e-12);
    EXPECT_NEAR(sum.b, 1.0, 1e-12);
    EXPECT_GT(w[15].r, w[15].b); // 767.5 nm is red
    EXPECT_GT(w[1].b, w[1].r);   // 407.5 nm is blue
}

// The few-sample quadrature against the integral itself (0.1 nm steps): a coloured transmission (a smooth
// bump in the red, as a coating's reflectance rises) keeps its RGB within about 10% with 3 samples and 3%
// with 7, where point weights at equal bin centres miss it by 130%; white stays white; many samples agree.
TEST(Spectrum, FewSamplesIntegrateColouredSpectra) {
    auto transmission = [](double nm) { return 0.2 + 0.8 * std::exp(-0.5 * std::pow((nm - 630.0) / 35.0, 2.0)); };
    glm::dvec3 exact(0.0), white(0.0);
    for (double nm = 380.05; nm < 780.0; nm += 0.1) {
        const glm::dvec3 rgb = linearRec709FromXyz(cieXyzAt(nm));
        exact += transmission(nm) * rgb;
        white += rgb;
    }
    exact /= white; // per channel, white balanced like the weights
    auto apply = [&](const std::vector<double>& nm, const std::vector<glm::dvec3>& w) {
        glm::dvec3 c(0.0);
        for (size_t k = 0; k < nm.size(); ++k) c += transmission(nm[k]) * w[k];
        return c;
    };
    auto worst = [&](const glm::dvec3& c) {
        return std::max({std::abs(c.r / exact.r - 1.0), std::abs(c.g / exact.g - 1.0), std::abs(c.b / exact.b - 1.0)});
    };
    const SpectralSamples three = spectralSamples(3);
    ASSERT_EQ(three.wavelengthsNm.size(), 3u);
    glm::dvec3 sum(0.0);
    for (size_t k = 0; k < 3; ++k) sum += three.rgbWeights[k];
    // About one channel each: blue, green, red, in order.
    EXPECT_GT(three.rgbWeights[0].b, three.rgbWeights[0].g);
    EXPECT_GT(three.rgbWeights[1].g, three.rgbWeights[1].b);
    EXPECT_GT(three.rgbWeights[2].r, three.rgbWeights[2].g);
    EXPECT_LT(three.wavelengthsNm[0], three.wavelengthsNm[1]);
    EXPECT_LT(three.wavelengthsNm[1], three.wavelengthsNm[2]);
    EXPECT_NEAR(sum.r, 1.0, 1e-12);
    EXPECT_NEAR(sum.g, 1.0, 1e-12);
    EXPECT_NEAR(sum.b, 1.0, 1e-12);
    const double quadrature = worst(apply(three.wavelengthsNm, three.rgbWeights));
    const std::vector<double> centres = wavelengthBinsNm(3);
    const double point = worst(apply(centres, spectralRgbWeights(centres)));
    std::printf("3 samples: worst channel error %.2f%% (point weights at the bin centres %.2f%%)\n", 100.0 * quadrature,
                100.0 * point);
    EXPECT_LT(quadrature, 0.12);
    EXPECT_LT(quadrature, 0.2 * point);
    const SpectralSamples seven = spectralSamples(7);
    EXPECT_LT(worst(apply(seven.wavelengthsNm, seven.rgbWeights)), 0.03);
    const SpectralSamples many = spectralSamples(32);
    EXPECT_LT(worst(apply(many.wavelengthsNm, many.rgbWeights)), 0.005);
}

// The quadratic weights against the integral (0.1 nm steps) for what a ghost's throughput looks like: the
// product of two coated surfaces' reflectances (quarter-wave MgF2 at 450 and 650 nm, and the typical
// multilayer; glass of index 1.5 to 1.9 and that plus 0.1; incidence cosines 1, 0.8, 0.6). With the same samples
// the quadratic weights miss the colour (L1 over the channels) by less than the intervals' in every case and by
// under three quarters of it in sum (4.6 against 6.7 with three samples, 2.0 against 3.6 with five), and keep
// white white. Most of the sums are the multilayer near normal incidence, whose twice-reflected light sits at
// the ends of the spectrum: few samples miss it by 40-110% either way. The intervals serve narrow features
// better (the 35 nm bump above: 24% against 11% with three samples), which thin films do not make.
TEST(Spectrum, QuadraticWeightsIntegrateCoatedGhosts) {
    for (int count = 1; count <= 16; ++count) {
        const SpectralSamples q = spectralSamples(count, SpectralWeighting::Quadratic);
        const SpectralSamples in = spectralSamples(count, SpectralWeighting::Intervals);
        ASSERT_EQ(q.wavelengthsNm, in.wavelengthsNm) << count;
        glm::dvec3 sum(0.0);
        for (const glm::dvec3& w : q.rgbWeights) sum += w;
        EXPECT_NEAR(sum.r, 1.0, 1e-12) << count;
        EXPECT_NEAR(sum.g, 1.0, 1e-12) << count;
        EXPECT_NEAR(sum.b, 1.0, 1e-12) << count;
    }
    for (int count : {3, 5, 7}) {
        const SpectralSamples q = spectralSamples(count, SpectralWeighting::Quadratic);
        const SpectralSamples in = spectralSamples(count, SpectralWeighting::Intervals);
        double quadraticSum = 0.0, intervalsSum = 0.0;
        for (double glass : {1.5, 1.7, 1.9})
            for (double cosI : {1.0, 0.8, 0.6})
                for (int coating = 0; coating < 3; ++coating) {
                    const Coating multi = typicalMultilayerCoating(glass, true);
                    auto reflectance = [&](double nm, double n2) {
                        if (coating == 0) return multilayerReflectance(1.0, multi.layers, n2, cosI, nm);
                        const double design = coating == 1 ? 450.0 : 650.0;
                        return singleLayerReflectance(1.0, 1.38, quarterWaveThicknessNm(design, 1.38), n2, cosI, nm);
                    };
                    auto ghost = [&](double nm) { return reflectance(nm, glass) * reflectance(nm, glass + 0.1); };
                    glm::dvec3 exact(0.0), white(0.0);
                    for (double nm = 380.05; nm < 780.0; nm += 0.1) {
                        const glm::dvec3 rgb = linearRec709FromXyz(cieXyzAt(nm));
                        exact += ghost(nm) * rgb;
                        white += rgb;
                    }
                    exact /= white;
                    auto l1 = [&](const SpectralSamples& s) {
                        glm::dvec3 c(0.0);
                        for (size_t k = 0; k < s.wavelengthsNm.size(); ++k) c += ghost(s.wavelengthsNm[k]) * s.rgbWeights[k];
                        const glm::dvec3 d = glm::abs(c - exact);
                        return (d.r + d.g + d.b) / (exact.r + exact.g + exact.b);
                    };
                    const double lq = l1(q), li = l1(in);
                    EXPECT_LT(lq, li) << count << " samples, glass " << glass << ", cos " << cosI << ", coating " << coating;
                    quadraticSum += lq, intervalsSum += li;
                }
        std::printf("%d samples: colour L1 summed over 27 coated ghosts, quadratic %.2f, intervals %.2f\n", count,
                    quadraticSum, intervalsSum);
        EXPECT_LT(quadraticSum, 0.75 * intervalsSum) << count;
    }
}

} // namespace
} // namespace fl::optics
