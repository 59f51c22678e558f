#include "scene/color_temperature.h"

#include "core/colorimetry.h"

#include <cmath>

namespace fl::scene {

double planckRadiance(double wavelengthNm, double kelvin) {
    constexpr double h = 6.62607015e-34, c = 299792458.0, k = 1.380649e-23;
    double lambda = wavelengthNm * 1e-9;
    return 2.0 * h * c * c / (std::pow(lambda, 5.0) * std::expm1(h * c / (lambda * k * kelvin)));
}

BlackbodyColor blackbodyColor(double kelvin) {
    // The table is sampled every 5 nm; integrate at 1 nm over the interpolated functions (trapezoid).
    glm::dvec3 xyz(0.0);
    for (double nm = fl::kCieMinNm; nm <= fl::kCieMaxNm; nm += 1.0) {
        double w = (nm == fl::kCieMinNm || nm == fl::kCieMaxNm) ? 0.5 : 1.0;
        glm::dvec3 cmf = fl::cieXyzAt(nm);
        double b = planckRadiance(nm, kelvin) * w;
        xyz += b * glm::dvec3(cmf.x, cmf.y, cmf.z);
    }
    BlackbodyColor out;
    out.xyz = xyz / xyz.y;
    double sum = xyz.x + xyz.y + xyz.z;
    out.xy = {xyz.x / sum, xyz.y / sum};
    out.rgbLinear = glm::vec3(fl::rec709FromXyz(out.xyz));
    return out;
}

} // namespace fl::scene
