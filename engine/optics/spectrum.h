#pragma once
// Spectral to colour: the CIE 1931 2-degree observer (5 nm table, linear interpolation), XYZ to linear
// Rec.709 (sRGB primaries, D65), and the per-wavelength weights the ghost reference (and the GPU ghosts)
// use to turn a few traced wavelengths into RGB.

#include <glm/glm.hpp>

#include <vector>

namespace fl::optics {

inline constexpr double kCieMinNm = 360.0;
inline constexpr double kCieMaxNm = 830.0;
inline constexpr double kCieStepNm = 5.0;
inline constexpr int kCieSamples = 95;

// (x-bar, y-bar, z-bar) at the wavelength; zero outside 360-830 nm.
glm::dvec3 cieXyzAt(double wavelengthNm);
glm::dvec3 linearRec709FromXyz(const glm::dvec3& xyz);

// Centres of `count` equal bins over [minNm, maxNm].
std::vector<double> wavelengthBinsNm(int count, double minNm = 380.0, double maxNm = 780.0);
// RGB weight of each wavelength of the set: linear Rec.709 of its colour-matching values, scaled per
// channel so that the weights sum to (1, 1, 1). A spectrally flat (equal-energy) light of irradiance E seen
// through a grey transmission t therefore gives RGB (t E, t E, t E): white balanced to illuminant E.
// Weights of deep-blue or deep-red wavelengths can have negative channels (outside the Rec.709 gamut).
std::vector<glm::dvec3> spectralRgbWeights(const std::vector<double>& wavelengthsNm);

} // namespace fl::optics
