#pragma once
// Colorimetry shared by the optics (spectral ghosts) and the scene (colour temperature): the CIE 1931
// 2-degree standard observer, 5 nm steps over 360-830 nm (CIE 15:2004 tabulation; the same 95 samples
// pbrt-v4 ships in src/pbrt/cmd/rgb2spec_opt.cpp), and XYZ <-> linear Rec.709 (sRGB primaries, D65).

#include <array>

#include <glm/vec3.hpp>

namespace fl {

inline constexpr double kCieMinNm = 360.0;
inline constexpr double kCieMaxNm = 830.0;
inline constexpr double kCieStepNm = 5.0;
inline constexpr int kCieSamples = 95;

extern const std::array<double, kCieSamples> kCieX;
extern const std::array<double, kCieSamples> kCieY;
extern const std::array<double, kCieSamples> kCieZ;

// (x-bar, y-bar, z-bar) at the wavelength by linear interpolation; zero outside 360-830 nm.
glm::dvec3 cieXyzAt(double wavelengthNm);
glm::dvec3 rec709FromXyz(const glm::dvec3& xyz);
glm::dvec3 xyzFromRec709(const glm::dvec3& rgb);

} // namespace fl
