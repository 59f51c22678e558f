#pragma once
// Error of a flare image against a reference image of the same size (RGBA floats, alpha ignored).

#include <cstddef>
#include <vector>

namespace fl::bench {

struct ImageError {
    double l1 = 0.0;           // sum |value - reference| / sum |reference| over pixels and RGB
    double rmse = 0.0;         // sqrt(mean (value - reference)^2) over pixels and RGB, in the images' units
    double relativeRmse = 0.0; // rmse / rms(reference)
};

// A dark reference (sum 0) gives 0 when the value is dark too, else 1 (so that every figure is finite).
ImageError imageError(const std::vector<float>& value, const std::vector<float>& reference);

// The noise of the mean of two independent half estimates a and b against the truth: half the error of a
// against b (their difference has twice the variance of one half, the mean half the variance of one half),
// normalised by the mean.
ImageError halvesNoise(const std::vector<float>& a, const std::vector<float>& b);

std::vector<float> meanImage(const std::vector<float>& a, const std::vector<float>& b);
double imageSum(const std::vector<float>& rgba); // over RGB
// Counts the non-finite values (NaN, Inf) of a buffer.
size_t countNonFinite(const std::vector<float>& values);

} // namespace fl::bench
