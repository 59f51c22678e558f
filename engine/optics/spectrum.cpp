#include "optics/spectrum.h"

#include <algorithm>
#include <cmath>

namespace fl::optics {

std::vector<double> wavelengthBinsNm(int count, double minNm, double maxNm) {
    std::vector<double> out;
    for (int k = 0; k < count; ++k) out.push_back(minNm + (k + 0.5) * (maxNm - minNm) / count);
    return out;
}

std::vector<glm::dvec3> spectralRgbWeights(const std::vector<double>& wavelengthsNm) {
    std::vector<glm::dvec3> w;
    glm::dvec3 sum(0.0);
    for (double lambda : wavelengthsNm) {
        w.push_back(linearRec709FromXyz(cieXyzAt(lambda)));
        sum += w.back();
    }
    for (glm::dvec3& v : w) v /= sum;
    return w;
}

} // namespace fl::optics
