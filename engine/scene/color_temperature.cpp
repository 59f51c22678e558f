#include "scene/color_temperature.h"

#include "scene/cie1931.h"

#include <cmath>

namespace fl::scene {

double planckRadiance(double wavelengthNm, double kelvin) {
    constexpr double h = 6.62607015e-34, c = 299792458.0, k = 1.380649e-23;
    double lambda = wavelengthNm * 1e-9;
    return 2.0 * h * c * c / (std::pow(lambda, 5.0) * std::expm1(h * c / (lambda * k * kelvin)));
}

glm::dvec3 rec709FromXyz(const glm::dvec3& xyz) {
    // IEC 61966-2-1 (sRGB) matrix, D65.
    return {3.2404542 * xyz.x - 1.5371385 * xyz.y - 0.4985314 * xyz.z,
            -0.9692660 * xyz.x + 1.8760108 * xyz.y + 0.0415560 * xyz.z,
            0.0556434 * xyz.x - 0.2040259 * xyz.y + 1.0572252 * xyz.z};
}

glm::dvec3 xyzFromRec709(const glm::dvec3& rgb) {
    return {0.4124564 * rgb.x + 0.3575761 * rgb.y + 0.1804375 * rgb.z,
            0.2126729 * rgb.x + 0.7151522 * rgb.y + 0.0721750 * rgb.z,
            0.0193339 * rgb.x + 0.1191920 * rgb.y + 0.9503041 * rgb.z};
}

BlackbodyColor blackbodyColor(double kelvin) {
    // The table is sampled every 5 nm; integrate at 1 nm over the interpolated functions (trapezoid).
    glm::dvec3 xyz(0.0);
    for (double nm = kCieLambdaMinNm; nm <= kCieLambdaMaxNm; nm += 1.0) {
        double w = (nm == kCieLambdaMinNm || nm == kCieLambdaMaxNm) ? 0.5 : 1.0;
        CieXyz cmf = cieColorMatching(nm);
        double b = planckRadiance(nm, kelvin) * w;
        xyz += b * glm::dvec3(cmf.x, cmf.y, cmf.z);
    }
    BlackbodyColor out;
    out.xyz = xyz / xyz.y;
    double sum = xyz.x + xyz.y + xyz.z;
    out.xy = {xyz.x / sum, xyz.y / sum};
    out.rgbLinear = glm::vec3(rec709FromXyz(out.xyz));
    return out;
}

} // namespace fl::scene
