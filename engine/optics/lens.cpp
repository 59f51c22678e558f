#include "optics/lens.h"

#include "core/error.h"
#include "core/input_limits.h"
#include "optics/paraxial.h"

#include <cmath>
#include <limits>

namespace fl::optics {

int Lens::stopIndex() const {
    for (size_t i = 0; i < surfaces.size(); ++i)
        if (surfaces[i].isStop()) return static_cast<int>(i);
    return -1;
}

int Lens::refractingSurfaceCount() const {
    int n = 0;
    for (const Surface& s : surfaces) n += s.isStop() ? 0 : 1;
    return n;
}

bool Lens::hasDispersionData() const {
    for (const Surface& s : surfaces)
        if (s.mediumAfter.hasDispersion()) return true;
    return false;
}

const Medium& Lens::mediumBefore(int i) const {
    static const Medium kAir = Medium::air();
    return i <= 0 ? kAir : surfaces[static_cast<size_t>(i - 1)].mediumAfter;
}

std::vector<double> Lens::vertexZMm() const {
    std::vector<double> z(surfaces.size(), 0.0);
    for (size_t i = 1; i < surfaces.size(); ++i) z[i] = z[i - 1] + surfaces[i - 1].thicknessMm;
    return z;
}

double Lens::sensorGapMm() const {
    if (sensorDistanceMm) return *sensorDistanceMm;
    return analyseParaxial(*this).bflMm;
}

void validateLens(const Lens& lens, const std::string& where) {
    auto fail = [&](size_t i, const std::string& what) {
        throwUserError(where + ": surface " + std::to_string(i + 1) + ": " + what);
    };
    if (lens.surfaces.empty()) throwUserError(where + ": the lens has no surfaces");
    limits::checkAtMost(where, 0, "the number of surfaces", lens.surfaces.size(), limits::kMaxLensSurfaces);
    int stops = 0;
    for (size_t i = 0; i < lens.surfaces.size(); ++i) {
        const Surface& s = lens.surfaces[i];
        if (s.isStop()) ++stops;
        if (!std::isfinite(s.radiusMm) || !std::isfinite(s.thicknessMm) || !std::isfinite(s.semiApertureMm))
            fail(i, "non-finite value");
        if (s.thicknessMm < 0.0)
            fail(i, "negative thickness (reflective or folded designs are not supported)");
        if (!(s.semiApertureMm > 0.0)) fail(i, "clear semi-aperture must be > 0");
        if (!(s.mediumAfter.nd >= 1.0) || s.mediumAfter.nd > 4.0)
            fail(i, "index of refraction must be between 1 and 4 (mirrors are not supported)");
        if (s.mediumAfter.abbeVd < 0.0) fail(i, "Abbe number must be >= 0");
        if (s.kind == SurfaceKind::Spherical && s.radiusMm == 0.0) fail(i, "spherical surface with radius 0");
        if (!std::isfinite(s.conic)) fail(i, "non-finite conic");
        for (double a : s.asphereCoefficients)
            if (!std::isfinite(a)) fail(i, "non-finite asphere coefficient");
        if (s.isExtended()) {
            if (!(s.normRadiusMm > 0.0) || !std::isfinite(s.normRadiusMm))
                fail(i, "the normalisation radius of an extended asphere must be > 0");
            if (s.extendedTermsMm.empty() || s.extendedTermsMm.size() > size_t(kMaxExtendedTerms))
                fail(i, "an extended asphere needs 1.." + std::to_string(kMaxExtendedTerms) + " terms");
            for (double a : s.extendedTermsMm)
                if (!std::isfinite(a)) fail(i, "non-finite extended asphere term");
        } else if (!s.extendedTermsMm.empty() || s.normRadiusMm != 0.0) {
            fail(i, "extended asphere terms on a surface of another kind");
        }
        if ((s.kind == SurfaceKind::Flat || s.isStop()) && s.radiusMm != 0.0) fail(i, "flat surface with a radius");
        if (s.isStop() && s.mediumAfter != lens.mediumBefore(static_cast<int>(i)))
            fail(i, "the medium must not change at the aperture stop");
        if (s.coating.kind == CoatingKind::SingleLayer &&
            (!(s.coating.designWavelengthNm > 0.0) || s.coating.layerIndex < 0.0 || s.coating.thicknessNm < 0.0))
            fail(i, "bad single-layer coating");
        if (s.coating.layers.size() > limits::kMaxCoatingLayers)
            fail(i, "more than " + std::to_string(limits::kMaxCoatingLayers) + " coating layers");
        for (const CoatingLayer& l : s.coating.layers)
            if (!(l.index >= 1.0) || l.thicknessNm < 0.0) fail(i, "bad coating layer");
    }
    if (stops > 1) throwUserError(where + ": more than one aperture stop");
    if (lens.sensorDistanceMm && !(*lens.sensorDistanceMm > 0.0))
        throwUserError(where + ": sensor distance must be > 0");
    if (!(lens.sensorWidthMm > 0.0) || !(lens.sensorHeightMm > 0.0))
        throwUserError(where + ": sensor size must be > 0");
    // Whether the lens forms a real image of a distant object (last: the paraxial trace needs the above).
    ParaxialResult p;
    try {
        p = analyseParaxial(lens);
    } catch (const UserError& e) {
        throwUserError(where + ": " + e.what());
    }
    if (!(p.eflMm > 0.0))
        throwUserError(where + ": the lens diverges (EFL " + std::to_string(p.eflMm) +
                       " mm): it forms no real image of a distant object");
    if (!lens.sensorDistanceMm && !(p.bflMm > 0.0))
        throwUserError(where + ": the paraxial focus lies " + std::to_string(-p.bflMm) +
                       " mm in front of the last surface (negative back focus): there is no room for a sensor");
}

namespace {

// The extended polynomial by Horner's rule in rho (odd) or rho^2 (extended): sum A_i rho^(step i).
double extendedSum(const Surface& s, double rho) {
    const double x = s.kind == SurfaceKind::OddAsphere ? rho : rho * rho;
    double sum = 0.0;
    for (size_t i = s.extendedTermsMm.size(); i-- > 0;) sum = (sum + s.extendedTermsMm[i]) * x;
    return sum;
}

// d/d rho of extendedSum: sum step i A_i rho^(step i - 1).
double extendedSumDerivative(const Surface& s, double rho) {
    const bool odd = s.kind == SurfaceKind::OddAsphere;
    const double x = odd ? rho : rho * rho;
    double sum = 0.0; // sum i A_i x^(i-1)
    for (size_t i = s.extendedTermsMm.size(); i-- > 0;) sum = sum * x + double(i + 1) * s.extendedTermsMm[i];
    return odd ? sum : 2.0 * rho * sum; // d x / d rho = 2 rho for the even form
}

} // namespace

double surfaceSagMm(const Surface& s, double rMm) {
    if (s.kind == SurfaceKind::Flat || s.isStop()) return 0.0;
    const double c = s.curvature();
    const double r2 = rMm * rMm;
    const double k = s.isAspheric() ? s.conic : 0.0;
    const double root = 1.0 - (1.0 + k) * c * c * r2;
    if (root < 0.0) return std::numeric_limits<double>::quiet_NaN();
    double z = c * r2 / (1.0 + std::sqrt(root));
    if (s.kind == SurfaceKind::Asphere) {
        double rp = r2;
        for (int i = 0; i < kAsphereTerms; ++i, rp *= r2) z += s.asphereCoefficients[static_cast<size_t>(i)] * rp;
    } else if (s.isExtended()) {
        z += extendedSum(s, std::abs(rMm) / s.normRadiusMm);
    }
    return z;
}

double surfaceSagSlope(const Surface& s, double rMm) {
    if (s.kind == SurfaceKind::Flat || s.isStop()) return 0.0;
    const double c = s.curvature();
    const double k = s.isAspheric() ? s.conic : 0.0;
    const double root = 1.0 - (1.0 + k) * c * c * rMm * rMm;
    double slope = root > 0.0 ? c * rMm / std::sqrt(root) : INFINITY;
    if (s.kind == SurfaceKind::Asphere) {
        double rp = rMm; // d/dr a_i r^(2i) = 2i a_i r^(2i-1)
        for (int i = 0; i < kAsphereTerms; ++i, rp *= rMm * rMm)
            slope += 2.0 * (i + 1) * s.asphereCoefficients[static_cast<size_t>(i)] * rp;
    } else if (s.isExtended()) {
        slope += extendedSumDerivative(s, rMm / s.normRadiusMm) / s.normRadiusMm;
    }
    return slope;
}

const char* surfaceKindLabel(SurfaceKind kind) {
    switch (kind) {
    case SurfaceKind::Spherical: return "spherical";
    case SurfaceKind::Flat: return "flat";
    case SurfaceKind::Asphere: return "even asphere";
    case SurfaceKind::Stop: return "stop";
    case SurfaceKind::ExtendedAsphere: return "extended asphere";
    case SurfaceKind::OddAsphere: return "extended odd asphere";
    }
    return "?";
}

} // namespace fl::optics
