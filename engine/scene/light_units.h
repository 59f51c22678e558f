#pragma once
// Reference light functions of KHR_lights_punctual, in double precision: the CPU reference that the GPU
// shader is tested against. Kept to plain arithmetic so the shader can copy them line for line.
//   Range window (extension README, "Range Property"): max(min(1 - (d/range)^4, 1), 0) / d^2; without a
//   range (range <= 0 here) pure 1 / d^2.
//   Spot cone (extension README, "Inner and Outer Cone Angles"):
//     scale = 1 / max(0.001, cos(inner) - cos(outer)), offset = -cos(outer) * scale,
//     attenuation = saturate(cos(angle) * scale + offset)^2.

#include <algorithm>
#include <cmath>

namespace fl::scene {

inline double rangeAttenuation(double distance, double range) {
    double d2 = distance * distance;
    if (range <= 0.0) return 1.0 / d2;
    double r = distance / range;
    return std::max(std::min(1.0 - r * r * r * r, 1.0), 0.0) / d2;
}

// A games-era clamped falloff 1 / (d + e)^2, e = 1 / maxValue (`--falloff clamped`).
inline double clampedAttenuation(double distance, double epsilon) {
    return 1.0 / ((distance + epsilon) * (distance + epsilon));
}

struct SpotScaleOffset {
    double scale, offset;
};
inline SpotScaleOffset spotScaleOffset(double innerConeRad, double outerConeRad) {
    double cosOuter = std::cos(outerConeRad);
    double scale = 1.0 / std::max(0.001, std::cos(innerConeRad) - cosOuter);
    return {scale, -cosOuter * scale};
}

// cosAngle: cosine between the spot's direction (-Z of its node) and the direction to the lit point.
inline double spotAttenuation(double cosAngle, double innerConeRad, double outerConeRad) {
    SpotScaleOffset so = spotScaleOffset(innerConeRad, outerConeRad);
    double t = std::clamp(cosAngle * so.scale + so.offset, 0.0, 1.0);
    return t * t;
}

// Luminance of a uniform disc (the sun) of angular diameter angularDiameterRad producing illuminanceLux
// at normal incidence: L = E / solid angle, solid angle = 2 pi (1 - cos(half angle)).
inline double discRadianceNits(double illuminanceLux, double angularDiameterRad) {
    double solidAngle = 2.0 * 3.14159265358979323846 * (1.0 - std::cos(0.5 * angularDiameterRad));
    return illuminanceLux / solidAngle;
}

} // namespace fl::scene
