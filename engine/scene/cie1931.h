#pragma once
// CIE 1931 2-degree standard observer colour-matching functions, 5 nm steps over 360-830 nm
// (CIE 15:2004 tabulation; the same 95 samples pbrt-v4 ships in src/pbrt/cmd/rgb2spec_opt.cpp).
// If engine/optics grows its own spectrum tables, one of the two should go.

#include <array>

namespace fl::scene {

inline constexpr double kCieLambdaMinNm = 360.0;
inline constexpr double kCieLambdaMaxNm = 830.0;
inline constexpr double kCieStepNm = 5.0;
inline constexpr int kCieSamples = 95;

extern const std::array<double, kCieSamples> kCieX;
extern const std::array<double, kCieSamples> kCieY;
extern const std::array<double, kCieSamples> kCieZ;

// x-bar, y-bar, z-bar at wavelengthNm by linear interpolation; zero outside 360-830 nm.
struct CieXyz {
    double x, y, z;
};
CieXyz cieColorMatching(double wavelengthNm);

} // namespace fl::scene
