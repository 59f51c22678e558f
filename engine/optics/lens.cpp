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

double surfaceSagMm(const Surface& s, double rMm) {
    const double c = s.curvature();
    const double r2 = rMm * rMm;
    if (s.kind == SurfaceKind::Flat || s.isStop()) return 0.0;
    const double k = s.kind == SurfaceKind::Asphere ? s.conic : 0.0;
    const double root = 1.0 - (1.0 + k) * c * c * r2;
    if (root < 0.0) return std::numeric_limits<double>::quiet_NaN();
    double z = c * r2 / (1.0 + std::sqrt(root));
    if (s.kind == SurfaceKind::Asphere) {
        double rp = r2;
        for (int i = 0; i < kAsphereTerms; ++i, rp *= r2) z += s.asphereCoefficients[static_cast<size_t>(i)] * rp;
    }
    return z;
}

} // namespace fl::optics
