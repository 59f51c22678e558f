#pragma once
// Image comparison for validation: per-pixel relative error of luminance against a reference, summary
// statistics over a mask and above a floor, and a false-colour picture with a legend.

#include <cstdint>
#include <string>
#include <vector>

namespace fl::validation {

struct CompareOptions {
    double floor = -1.0;          // reference luminance below this is left out; < 0: 2% of the reference's 99th percentile
    std::vector<uint8_t> mask;    // width * height, non-zero = compared; empty = every pixel
};

struct CompareStats {
    double meanRelative = 0.0;    // mean of |Ya - Yb| / Yb over the compared pixels
    double p95Relative = 0.0;     // 95th percentile of the same
    double maxRelative = 0.0;
    double meanSigned = 0.0;      // mean of (Ya - Yb) / Yb: the bias (a > b: positive)
    double ratioOfMeans = 1.0;    // sum Ya / sum Yb over the compared pixels
    double floor = 0.0;           // the floor used
    size_t pixels = 0;            // compared pixels
    size_t total = 0;
};

// Luminance (Rec.709 weights) of RGBA pixels.
std::vector<double> luminance(const std::vector<float>& rgba);

// a: the image under test, b: the reference; both width * height RGBA.
// relative (optional out): per pixel |Ya - Yb| / Yb, or -1 where not compared.
CompareStats compareImages(const std::vector<float>& a, const std::vector<float>& b, int width, int height,
                           const CompareOptions& options, std::vector<double>* relative = nullptr);

// False colour of the relative error, 0 (dark blue) to scaleMax (red, and white above), over the reference's
// luminance in grey where not compared, with a colour bar and labels (in percent) drawn below the image.
// Returns RGBA8 of width x (height + legendHeight(width)).
std::vector<uint8_t> falseColorPicture(const std::vector<double>& relative, const std::vector<double>& referenceY,
                                       int width, int height, double scaleMax, int& outHeight);

} // namespace fl::validation
