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

SpectralSamples spectralSamples(int count, SpectralWeighting weighting, double minNm, double maxNm) {
    SpectralSamples out;
    if (count < 1 || !(maxNm > minNm)) return out;
    // The spectrum in fine steps: its linear Rec.709 values and each channel's integral.
    const int steps = std::max(count * 8, int(std::lround((maxNm - minNm) * 4.0))); // 0.25 nm or finer
    const double dl = (maxNm - minNm) / steps;
    std::vector<glm::dvec3> rgb(static_cast<size_t>(steps));
    glm::dvec3 total(0.0);
    for (int i = 0; i < steps; ++i) {
        rgb[size_t(i)] = linearRec709FromXyz(cieXyzAt(minNm + (i + 0.5) * dl));
        total += rgb[size_t(i)];
    }
    // Colour mass: how much a wavelength counts in the channels, each channel normalised to 1; the intervals
    // hold equal shares of it (three samples: about one channel each).
    std::vector<double> mass(static_cast<size_t>(steps));
    double massTotal = 0.0;
    for (int i = 0; i < steps; ++i) {
        const glm::dvec3& c = rgb[size_t(i)];
        mass[size_t(i)] = std::abs(c.r / total.r) + std::abs(c.g / total.g) + std::abs(c.b / total.b);
        massTotal += mass[size_t(i)];
    }
    int i = 0;
    double cumulative = 0.0;
    for (int k = 0; k < count; ++k) {
        const double target = massTotal * (k + 1) / count;
        glm::dvec3 weight(0.0);
        double m = 0.0, moment = 0.0;
        const int first = i;
        while (i < steps && (k == count - 1 || cumulative + 0.5 * mass[size_t(i)] < target || i == first)) {
            weight += rgb[size_t(i)];
            m += mass[size_t(i)];
            moment += mass[size_t(i)] * (minNm + (i + 0.5) * dl);
            cumulative += mass[size_t(i)];
            ++i;
        }
        out.wavelengthsNm.push_back(m > 0.0 ? moment / m : minNm + (first + 0.5) * dl);
        out.rgbWeights.push_back(weight);
    }
    if (weighting == SpectralWeighting::Quadratic && count > 1) {
        // Each fine step's colour shared out by the Lagrange basis of its three nearest samples (two when there
        // are two): the integral of the interpolant through the samples, exactly, whatever the samples' values.
        const std::vector<double>& x = out.wavelengthsNm;
        std::fill(out.rgbWeights.begin(), out.rgbWeights.end(), glm::dvec3(0.0));
        for (int s = 0; s < steps; ++s) {
            const double nm = minNm + (s + 0.5) * dl;
            const auto nearest = std::min_element(x.begin(), x.end(), [&](double a, double b) {
                return std::abs(nm - a) < std::abs(nm - b);
            });
            const int lo = count == 2 ? 0 : std::clamp(int(nearest - x.begin()) - 1, 0, count - 3);
            const int hi = count == 2 ? 1 : lo + 2;
            for (int k = lo; k <= hi; ++k) {
                double basis = 1.0;
                for (int j = lo; j <= hi; ++j)
                    if (j != k) basis *= (nm - x[size_t(j)]) / (x[size_t(k)] - x[size_t(j)]);
                out.rgbWeights[size_t(k)] += basis * rgb[size_t(s)];
            }
        }
    }
    // Either way each fine step's colour is shared out whole (the intervals hold every step once; the bases sum
    // to 1 at every step), so the weights sum to the spectrum's integral: normalised by it, to (1, 1, 1).
    for (glm::dvec3& w : out.rgbWeights) w /= total;
    return out;
}

} // namespace fl::optics
