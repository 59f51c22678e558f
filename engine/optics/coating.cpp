#include "optics/coating.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

namespace fl::optics {
namespace {

using Complex = std::complex<double>;

// cos(theta_j) in a medium of index n from Snell's invariant n0 sin(theta0); complex beyond the critical angle.
Complex cosInMedium(double n0, double cos0, double n) {
    const double sin0 = std::sqrt(std::max(0.0, 1.0 - cos0 * cos0));
    const double s = n0 * sin0 / n;
    Complex c = std::sqrt(Complex(1.0 - s * s, 0.0));
    // Evanescent branch: choose the root with positive imaginary part (decaying wave).
    if (c.imag() < 0.0) c = -c;
    return c;
}

// Tilted admittance: s = n cos, p = n / cos.
Complex admittance(double n, Complex cosT, bool pPolarised) { return pPolarised ? n / cosT : n * cosT; }

struct StackResult {
    double r = 0.0, t = 0.0;
};

StackResult stack(double n0, const std::vector<CoatingLayer>& layers, double n2, double cos0, double wavelengthNm,
                  bool p) {
    const Complex eta0 = admittance(n0, Complex(cos0, 0.0), p);
    const Complex cosSub = cosInMedium(n0, cos0, n2);
    const Complex etaSub = admittance(n2, cosSub, p);
    // M = product of layer matrices [[cos d, i sin d / eta], [i eta sin d, cos d]], first layer on the left.
    Complex m00(1.0), m01(0.0), m10(0.0), m11(1.0);
    for (const CoatingLayer& layer : layers) {
        const Complex cosL = cosInMedium(n0, cos0, layer.index);
        const Complex eta = admittance(layer.index, cosL, p);
        const Complex delta = 2.0 * std::numbers::pi * layer.index * layer.thicknessNm * cosL / wavelengthNm;
        const Complex c = std::cos(delta), s = std::sin(delta);
        const Complex i(0.0, 1.0);
        const Complex a00 = c, a01 = i * s / eta, a10 = i * eta * s, a11 = c;
        const Complex n00 = m00 * a00 + m01 * a10, n01 = m00 * a01 + m01 * a11;
        const Complex n10 = m10 * a00 + m11 * a10, n11 = m10 * a01 + m11 * a11;
        m00 = n00, m01 = n01, m10 = n10, m11 = n11;
    }
    const Complex b = m00 + m01 * etaSub;
    const Complex cc = m10 + m11 * etaSub;
    const Complex denom = eta0 * b + cc;
    StackResult out;
    out.r = std::norm((eta0 * b - cc) / denom);
    out.t = 4.0 * eta0.real() * etaSub.real() / std::norm(denom);
    return out;
}

} // namespace

double fresnelReflectance(double n0, double n2, double cosIncident) {
    const double cos0 = std::clamp(cosIncident, 0.0, 1.0);
    const double sin2 = (n0 / n2) * (n0 / n2) * (1.0 - cos0 * cos0);
    if (sin2 >= 1.0) return 1.0;
    const double cos2 = std::sqrt(1.0 - sin2);
    const double rs = (n0 * cos0 - n2 * cos2) / (n0 * cos0 + n2 * cos2);
    const double rp = (n2 * cos0 - n0 * cos2) / (n2 * cos0 + n0 * cos2);
    return 0.5 * (rs * rs + rp * rp);
}

double singleLayerReflectance(double n0, double n1, double thicknessNm, double n2, double cosIncident,
                              double wavelengthNm) {
    const Complex c0(std::clamp(cosIncident, 0.0, 1.0), 0.0);
    const Complex c1 = cosInMedium(n0, c0.real(), n1);
    const Complex c2 = cosInMedium(n0, c0.real(), n2);
    const Complex phase = std::exp(Complex(0.0, 1.0) * (4.0 * std::numbers::pi / wavelengthNm) * n1 * thicknessNm * c1);
    double r = 0.0;
    for (int p = 0; p < 2; ++p) {
        const Complex r01 = p ? (n1 * c0 - n0 * c1) / (n1 * c0 + n0 * c1) : (n0 * c0 - n1 * c1) / (n0 * c0 + n1 * c1);
        const Complex r12 = p ? (n2 * c1 - n1 * c2) / (n2 * c1 + n1 * c2) : (n1 * c1 - n2 * c2) / (n1 * c1 + n2 * c2);
        r += std::norm((r01 + r12 * phase) / (1.0 + r01 * r12 * phase));
    }
    return 0.5 * r;
}

double multilayerReflectance(double n0, const std::vector<CoatingLayer>& layers, double n2, double cosIncident,
                             double wavelengthNm) {
    const double c = std::clamp(cosIncident, 0.0, 1.0);
    return 0.5 * (stack(n0, layers, n2, c, wavelengthNm, false).r + stack(n0, layers, n2, c, wavelengthNm, true).r);
}

double multilayerTransmittance(double n0, const std::vector<CoatingLayer>& layers, double n2, double cosIncident,
                               double wavelengthNm) {
    const double c = std::clamp(cosIncident, 0.0, 1.0);
    return 0.5 * (stack(n0, layers, n2, c, wavelengthNm, false).t + stack(n0, layers, n2, c, wavelengthNm, true).t);
}

std::vector<CoatingLayer> coatingLayers(const Coating& coating, const Medium& before, const Medium& after,
                                        double thicknessOffsetNm) {
    std::vector<CoatingLayer> layers;
    if (coating.kind == CoatingKind::SingleLayer) {
        const double lambda0 = coating.designWavelengthNm;
        const double n1 = coating.layerIndex > 0.0 ? coating.layerIndex
                                                   : std::sqrt(before.iorAt(lambda0) * after.iorAt(lambda0));
        const double d = coating.thicknessNm > 0.0 ? coating.thicknessNm : quarterWaveThicknessNm(lambda0, n1);
        layers.push_back({n1, std::max(0.0, d + thicknessOffsetNm)});
    } else if (coating.kind == CoatingKind::Multilayer) {
        for (const CoatingLayer& l : coating.layers) layers.push_back({l.index, std::max(0.0, l.thicknessNm + thicknessOffsetNm)});
    }
    return layers;
}

double surfaceReflectance(const Lens& lens, int surface, bool fromImageSide, double cosIncident, double wavelengthNm) {
    const Surface& s = lens.surfaces[static_cast<size_t>(surface)];
    const Medium& before = lens.mediumBefore(surface);
    const Medium& after = s.mediumAfter;
    double n0 = before.iorAt(wavelengthNm), n2 = after.iorAt(wavelengthNm);
    if (s.coating.kind == CoatingKind::None) {
        if (fromImageSide) std::swap(n0, n2);
        return fresnelReflectance(n0, n2, cosIncident);
    }
    std::vector<CoatingLayer> layers = coatingLayers(s.coating, before, after, lens.coatingThicknessOffsetNm);
    if (fromImageSide) {
        std::swap(n0, n2);
        std::reverse(layers.begin(), layers.end());
    }
    if (layers.size() == 1) return singleLayerReflectance(n0, layers[0].index, layers[0].thicknessNm, n2, cosIncident, wavelengthNm);
    return multilayerReflectance(n0, layers, n2, cosIncident, wavelengthNm);
}

CoatingPolicy parseCoatingPolicy(const std::string& text) {
    if (text == "auto" || text == "on") return CoatingPolicy::Auto;
    if (text == "none" || text == "off") return CoatingPolicy::None;
    if (text == "single") return CoatingPolicy::Single;
    if (text == "multi") return CoatingPolicy::Multi;
    throwUserError("--coatings: unknown value '" + text + "' (auto, none, single, multi)");
}

const char* coatingPolicyName(CoatingPolicy policy) {
    switch (policy) {
    case CoatingPolicy::Auto: return "auto";
    case CoatingPolicy::None: return "none";
    case CoatingPolicy::Single: return "single";
    case CoatingPolicy::Multi: return "multi";
    }
    return "?";
}

Coating typicalMultilayerCoating(double glassIndex, bool airBefore) {
    const double l0 = kTypicalMultilayerDesignNm;
    const double n1 = 1.38, n2 = 2.05, n3 = n1 * std::sqrt(glassIndex);
    Coating c;
    c.kind = CoatingKind::Multilayer;
    c.layers = {{n1, l0 / (4.0 * n1)}, {n2, l0 / (2.0 * n2)}, {n3, l0 / (4.0 * n3)}};
    if (!airBefore) std::reverse(c.layers.begin(), c.layers.end());
    return c;
}

void applyCoatingPolicy(Lens& lens, CoatingPolicy policy) {
    for (size_t i = 0; i < lens.surfaces.size(); ++i) {
        Surface& s = lens.surfaces[i];
        if (policy == CoatingPolicy::None) {
            s.coating = {};
            continue;
        }
        const bool airBefore = lens.mediumBefore(int(i)).isAir(), airAfter = s.mediumAfter.isAir();
        if (s.isStop() || airBefore == airAfter) continue; // the stop, cemented or air-air surfaces
        if (policy == CoatingPolicy::Auto && s.coating.kind != CoatingKind::None) continue;
        if (policy == CoatingPolicy::Single) {
            s.coating = Coating{};
            s.coating.kind = CoatingKind::SingleLayer;
            s.coating.designWavelengthNm = 550.0;
            s.coating.layerIndex = 1.38;
        } else {
            const Medium& glass = airBefore ? s.mediumAfter : lens.mediumBefore(int(i));
            s.coating = typicalMultilayerCoating(glass.iorAt(kTypicalMultilayerDesignNm), airBefore);
        }
    }
}

} // namespace fl::optics
