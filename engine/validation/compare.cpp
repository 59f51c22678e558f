#include "validation/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fl::validation {

std::vector<double> luminance(const std::vector<float>& rgba) {
    std::vector<double> y(rgba.size() / 4);
    for (size_t i = 0; i < y.size(); ++i)
        y[i] = 0.2126729 * rgba[i * 4] + 0.7151522 * rgba[i * 4 + 1] + 0.0721750 * rgba[i * 4 + 2];
    return y;
}

namespace {

double percentile(std::vector<double> values, double p) {
    if (values.empty())
        return 0.0;
    size_t k = std::min(values.size() - 1, size_t(std::floor(p * double(values.size() - 1) + 0.5)));
    std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
    return values[k];
}

} // namespace

CompareStats compareImages(const std::vector<float>& a, const std::vector<float>& b, int width, int height,
                           const CompareOptions& o, std::vector<double>* relative) {
    const size_t n = size_t(width) * height;
    const std::vector<double> ya = luminance(a), yb = luminance(b);
    auto inMask = [&](size_t i) { return o.mask.empty() || o.mask[i] != 0; };
    CompareStats s;
    s.total = n;
    s.floor = o.floor;
    if (s.floor < 0.0) {
        std::vector<double> ref;
        for (size_t i = 0; i < n; ++i)
            if (inMask(i) && yb[i] > 0.0)
                ref.push_back(yb[i]);
        s.floor = 0.02 * percentile(ref, 0.99);
    }
    std::vector<double> errors;
    double sumA = 0.0, sumB = 0.0, sumSigned = 0.0;
    if (relative)
        relative->assign(n, -1.0);
    for (size_t i = 0; i < n; ++i) {
        if (!inMask(i) || !(yb[i] > s.floor) || !std::isfinite(ya[i]))
            continue;
        const double e = std::abs(ya[i] - yb[i]) / yb[i];
        errors.push_back(e);
        sumSigned += (ya[i] - yb[i]) / yb[i];
        sumA += ya[i], sumB += yb[i];
        if (relative)
            (*relative)[i] = e;
    }
    s.pixels = errors.size();
    if (errors.empty())
        return s;
    double sum = 0.0;
    for (double e : errors)
        sum += e, s.maxRelative = std::max(s.maxRelative, e);
    s.meanRelative = sum / double(errors.size());
    s.meanSigned = sumSigned / double(errors.size());
    s.ratioOfMeans = sumB > 0.0 ? sumA / sumB : 1.0;
    s.p95Relative = percentile(errors, 0.95);
    return s;
}

namespace {

struct Rgb {
    double r, g, b;
};

// A perceptually ordered ramp: dark blue, blue, cyan, green, yellow, red.
Rgb ramp(double t) {
    static const Rgb stops[] = {{0.05, 0.03, 0.25}, {0.10, 0.25, 0.85}, {0.10, 0.75, 0.90},
                                {0.20, 0.80, 0.25}, {0.95, 0.90, 0.15}, {0.90, 0.10, 0.10}};
    t = std::clamp(t, 0.0, 1.0) * 5.0;
    const int i = std::min(int(t), 4);
    const double f = t - i;
    return {stops[i].r + (stops[i + 1].r - stops[i].r) * f, stops[i].g + (stops[i + 1].g - stops[i].g) * f,
            stops[i].b + (stops[i + 1].b - stops[i].b) * f};
}

// 3x5 glyphs for the legend's labels: digits, '.', '%', '>'.
const char* glyph(char c) {
    switch (c) {
    case '0': return "111101101101111";
    case '1': return "010110010010111";
    case '2': return "111001111100111";
    case '3': return "111001111001111";
    case '4': return "101101111001001";
    case '5': return "111100111001111";
    case '6': return "111100111101111";
    case '7': return "111001010010010";
    case '8': return "111101111101111";
    case '9': return "111101111001111";
    case '.': return "000000000000010";
    case '%': return "101001010100101";
    case '>': return "100010001010100";
    default: return "000000000000000";
    }
}

void drawText(std::vector<uint8_t>& img, int width, int height, int x, int y, const std::string& text, int scale) {
    for (char c : text) {
        const char* g = glyph(c);
        for (int gy = 0; gy < 5; ++gy)
            for (int gx = 0; gx < 3; ++gx)
                if (g[gy * 3 + gx] == '1')
                    for (int sy = 0; sy < scale; ++sy)
                        for (int sx = 0; sx < scale; ++sx) {
                            int px = x + gx * scale + sx, py = y + gy * scale + sy;
                            if (px >= 0 && px < width && py >= 0 && py < height)
                                for (int k = 0; k < 3; ++k)
                                    img[(size_t(py) * width + px) * 4 + k] = 255;
                        }
        x += 4 * scale;
    }
}

std::string percentLabel(double fraction) {
    char text[32];
    double p = fraction * 100.0;
    std::snprintf(text, sizeof(text), p < 10.0 && std::abs(p - std::round(p)) > 1e-9 ? "%.1f%%" : "%.0f%%", p);
    return text;
}

} // namespace

std::vector<uint8_t> falseColorPicture(const std::vector<double>& relative, const std::vector<double>& referenceY,
                                       int width, int height, double scaleMax, int& outHeight) {
    const int scale = std::max(1, width / 160);
    const int legend = 12 * scale + 8;
    outHeight = height + legend;
    std::vector<uint8_t> img(size_t(width) * outHeight * 4, 0);
    double peak = 0.0;
    for (double y : referenceY)
        peak = std::max(peak, y);
    for (size_t i = 0; i < size_t(width) * height; ++i) {
        Rgb c;
        if (relative[i] < 0.0) {
            const double g = peak > 0.0 ? 0.35 * std::sqrt(std::max(referenceY[i], 0.0) / peak) : 0.0;
            c = {g, g, g};
        } else if (relative[i] > scaleMax) {
            c = {1.0, 1.0, 1.0};
        } else {
            c = ramp(relative[i] / scaleMax);
        }
        img[i * 4] = uint8_t(std::lround(255.0 * c.r));
        img[i * 4 + 1] = uint8_t(std::lround(255.0 * c.g));
        img[i * 4 + 2] = uint8_t(std::lround(255.0 * c.b));
        img[i * 4 + 3] = 255;
    }
    for (size_t i = size_t(width) * height; i < size_t(width) * outHeight; ++i)
        img[i * 4 + 3] = 255;
    // Colour bar over 80% of the width, labels at 0, 1/2, max and ">" for white.
    const int barX0 = width / 20, barX1 = width * 17 / 20, barY0 = height + 3, barY1 = height + 3 + 4 * scale;
    for (int y = barY0; y < barY1 && y < outHeight; ++y)
        for (int x = barX0; x < barX1; ++x) {
            Rgb c = ramp(double(x - barX0) / std::max(1, barX1 - barX0 - 1));
            uint8_t* p = &img[(size_t(y) * width + x) * 4];
            p[0] = uint8_t(255 * c.r), p[1] = uint8_t(255 * c.g), p[2] = uint8_t(255 * c.b);
        }
    for (int y = barY0; y < barY1 && y < outHeight; ++y)
        for (int x = barX1 + 2 * scale; x < std::min(width, barX1 + 6 * scale); ++x)
            for (int k = 0; k < 3; ++k)
                img[(size_t(y) * width + x) * 4 + k] = 255;
    const int textY = barY1 + 2;
    drawText(img, width, outHeight, barX0, textY, "0%", scale);
    const std::string mid = percentLabel(scaleMax / 2), top = percentLabel(scaleMax);
    drawText(img, width, outHeight, (barX0 + barX1) / 2 - int(mid.size()) * 2 * scale, textY, mid, scale);
    drawText(img, width, outHeight, barX1 - int(top.size()) * 4 * scale, textY, top, scale);
    drawText(img, width, outHeight, barX1 + 2 * scale, textY, ">", scale);
    return img;
}

} // namespace fl::validation
