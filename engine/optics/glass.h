#pragma once
// Optical media given by nd and Abbe number Vd. Dispersion is a two-term Cauchy fit
// n(lambda) = A + B / lambda^2 (lambda in micrometres), exact at the d line and with
// nF - nC = (nd - 1) / Vd: B = 0.52345 (nd - 1) / Vd, A = nd - B / 0.34522792 (docs/FACTS.md, "Dispersion from nd and Vd").
// Those constants use lambda_d = 587.561 nm, F = 486.1 nm, C = 656.3 nm; with the five-digit line
// wavelengths (486.1327, 656.2725) the fitted Abbe number is 0.04% higher than Vd. Without an Abbe number (Vd = 0)
// the index is constant: the medium has no dispersion data.

namespace fl::optics {

constexpr double kDLineUm2 = 0.34522792;  // lambda_d^2 in um^2 used by the fit
constexpr double kDLineNm = 587.56099258; // sqrt(kDLineUm2) * 1000

struct Medium {
    double nd = 1.0;
    double abbeVd = 0.0; // 0 = not known: constant index

    static Medium air() { return Medium{1.0, 0.0}; }
    bool isAir() const { return nd == 1.0; }
    bool hasDispersion() const { return abbeVd > 0.0 && nd != 1.0; }

    double iorAt(double wavelengthNm) const {
        if (!hasDispersion()) return nd;
        const double b = 0.52345 * (nd - 1.0) / abbeVd;
        const double a = nd - b / kDLineUm2;
        const double lambdaUm = wavelengthNm * 1e-3;
        return a + b / (lambdaUm * lambdaUm);
    }
    bool operator==(const Medium&) const = default;
};

} // namespace fl::optics
