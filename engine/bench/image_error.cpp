#include "bench/image_error.h"

#include <cmath>
#include <stdexcept>

namespace fl::bench {

ImageError imageError(const std::vector<float>& value, const std::vector<float>& reference) {
    if (value.size() != reference.size()) throw std::logic_error("imageError: the images differ in size");
    double diff = 0.0, norm = 0.0, diff2 = 0.0, norm2 = 0.0;
    size_t n = 0;
    for (size_t i = 0; i < reference.size(); ++i) {
        if (i % 4 == 3) continue;
        const double d = double(value[i]) - double(reference[i]);
        diff += std::abs(d), diff2 += d * d;
        norm += std::abs(double(reference[i])), norm2 += double(reference[i]) * reference[i];
        ++n;
    }
    ImageError e;
    if (n == 0) return e;
    e.rmse = std::sqrt(diff2 / double(n));
    if (norm > 0.0) {
        e.l1 = diff / norm;
        e.relativeRmse = e.rmse / std::sqrt(norm2 / double(n));
    } else {
        e.l1 = e.relativeRmse = diff > 0.0 ? 1.0 : 0.0;
    }
    return e;
}

std::vector<float> meanImage(const std::vector<float>& a, const std::vector<float>& b) {
    if (a.size() != b.size()) throw std::logic_error("meanImage: the images differ in size");
    std::vector<float> out(a.size());
    for (size_t i = 0; i < a.size(); ++i) out[i] = 0.5f * (a[i] + b[i]);
    return out;
}

ImageError halvesNoise(const std::vector<float>& a, const std::vector<float>& b) {
    const std::vector<float> mean = meanImage(a, b);
    ImageError e;
    double norm = 0.0, norm2 = 0.0, diff = 0.0, diff2 = 0.0;
    size_t n = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        if (i % 4 == 3) continue;
        const double d = double(a[i]) - double(b[i]);
        diff += std::abs(d), diff2 += d * d;
        norm += std::abs(double(mean[i])), norm2 += double(mean[i]) * mean[i];
        ++n;
    }
    if (n == 0) return e;
    e.rmse = 0.5 * std::sqrt(diff2 / double(n));
    e.l1 = norm > 0.0 ? 0.5 * diff / norm : 0.0;
    e.relativeRmse = norm2 > 0.0 ? e.rmse / std::sqrt(norm2 / double(n)) : 0.0;
    return e;
}

double imageSum(const std::vector<float>& rgba) {
    double s = 0.0;
    for (size_t i = 0; i < rgba.size(); ++i)
        if (i % 4 != 3) s += rgba[i];
    return s;
}

size_t countNonFinite(const std::vector<float>& values) {
    size_t n = 0;
    for (float v : values) n += std::isfinite(v) ? 0 : 1;
    return n;
}

} // namespace fl::bench
