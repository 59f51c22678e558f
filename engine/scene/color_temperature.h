#pragma once
// Light colour from a colour temperature: Planck's law integrated against the CIE 1931 2-degree
// colour-matching functions (core/colorimetry.h), converted to linear Rec.709 primaries (D65 white, the sRGB
// matrix of IEC 61966-2-1) and normalised to luminance Y = 1. Valid for roughly 1000-40000 K.

#include "core/colorimetry.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace fl::scene {

struct BlackbodyColor {
    glm::dvec3 xyz;          // CIE XYZ with Y = 1
    glm::dvec2 xy;           // CIE 1931 chromaticity
    glm::vec3 rgbLinear;     // linear Rec.709, luminance (0.2126729, 0.7151522, 0.0721750) . rgb = 1; may hold
                             // a slightly negative channel far from white (out of the Rec.709 gamut)
};

// Spectral radiance of a blackbody, W / (m^2 sr m), at wavelengthNm (Planck's law, CODATA 2018 constants).
double planckRadiance(double wavelengthNm, double kelvin);
BlackbodyColor blackbodyColor(double kelvin);

// CIE XYZ (any scale) to linear Rec.709 and back (D65 white).
using fl::rec709FromXyz; // core/colorimetry.h
using fl::xyzFromRec709;

} // namespace fl::scene
