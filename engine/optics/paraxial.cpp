#include "optics/paraxial.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fl::optics {
namespace {

RayTransfer multiply(const RayTransfer& l, const RayTransfer& r) {
    return {l.a * r.a + l.b * r.c, l.a * r.b + l.b * r.d, l.c * r.a + l.d * r.c, l.c * r.b + l.d * r.d};
}

} // namespace

int apertureStopIndex(const Lens& lens, double wavelengthNm) {
    if (lens.stopIndex() >= 0) return lens.stopIndex();
    int best = 0;
    double bestRatio = INFINITY;
    for (int i = 0; i < static_cast<int>(lens.surfaces.size()); ++i) {
        const RayTransfer m = i == 0 ? RayTransfer{} : systemMatrix(lens, 0, i - 1, wavelengthNm);
        // height at vertex i of a ray entering at height 1, parallel to the axis
        const double t = i == 0 ? 0.0 : lens.surfaces[static_cast<size_t>(i - 1)].thicknessMm;
        const double n = lens.mediumBefore(i).iorAt(wavelengthNm);
        const double y = m.a + t * m.c / n;
        const double ratio = lens.surfaces[static_cast<size_t>(i)].semiApertureMm / std::abs(y);
        if (ratio < bestRatio) bestRatio = ratio, best = i;
    }
    return best;
}

double paraxialCurvature(const Surface& s) {
    if (s.kind == SurfaceKind::Asphere) return s.curvature() + 2.0 * s.asphereCoefficients[0];
    if (s.isExtended()) {
        // The rho^2 term: A rho^2 = (A / R^2) r^2 adds 2 A / R^2 (the first extended term, the second odd one).
        const size_t i = s.kind == SurfaceKind::ExtendedAsphere ? 0 : 1;
        const double a = i < s.extendedTermsMm.size() ? s.extendedTermsMm[i] : 0.0;
        return s.curvature() + 2.0 * a / (s.normRadiusMm * s.normRadiusMm);
    }
    return s.curvature();
}

bool hasAxiconTerm(const Surface& s) {
    return s.kind == SurfaceKind::OddAsphere && !s.extendedTermsMm.empty() && s.extendedTermsMm[0] != 0.0;
}

RayTransfer systemMatrix(const Lens& lens, int first, int last, double wavelengthNm) {
    RayTransfer m;
    for (int i = first; i <= last; ++i) {
        const Surface& s = lens.surfaces[static_cast<size_t>(i)];
        const double n = lens.mediumBefore(i).iorAt(wavelengthNm);
        const double nAfter = s.mediumAfter.iorAt(wavelengthNm);
        const RayTransfer refract{1.0, 0.0, -(nAfter - n) * paraxialCurvature(s), 1.0};
        m = multiply(refract, m);
        if (i < last) m = multiply(RayTransfer{1.0, s.thicknessMm / nAfter, 0.0, 1.0}, m);
    }
    return m;
}

ParaxialResult analyseParaxial(const Lens& lens, double wavelengthNm) {
    if (lens.surfaces.empty()) throwUserError("lens has no surfaces");
    const int last = static_cast<int>(lens.surfaces.size()) - 1;
    const RayTransfer m = systemMatrix(lens, 0, last, wavelengthNm);
    if (std::abs(m.c) < 1e-15) throwUserError("lens '" + lens.name + "' has no optical power (afocal)");
    const double nImage = lens.surfaces.back().mediumAfter.iorAt(wavelengthNm);
    ParaxialResult r;
    r.eflMm = -1.0 / m.c;
    r.bflMm = -nImage * m.a / m.c;
    r.ffdMm = m.d / m.c;
    r.frontPrincipalFromFirstVertexMm = (m.d - 1.0) / m.c;
    r.rearPrincipalFromLastVertexMm = nImage * (1.0 - m.a) / m.c;
    for (int i = 0; i < last; ++i) r.totalTrackMm += lens.surfaces[static_cast<size_t>(i)].thicknessMm;
    // Nearly afocal: |C| is tiny but not 0 (rounding in a file's numbers). The focus then lies kilometres
    // away: no image at a sensor. Relative to the lens's own size, so it does not depend on the units.
    double sizeMm = r.totalTrackMm;
    for (const Surface& x : lens.surfaces) sizeMm = std::max(sizeMm, x.semiApertureMm);
    if (std::abs(r.eflMm) > kMaxFocalLengthPerSize * sizeMm)
        throwUserError("lens '" + lens.name + "' is nearly afocal (EFL " + std::to_string(r.eflMm) +
                       " mm for a lens " + std::to_string(sizeMm) +
                       " mm in size): it forms no image at a finite distance (afocal attachments, used in front "
                       "of a camera lens, are not supported on their own)");

    const int s = apertureStopIndex(lens, wavelengthNm);
    const double stopRadius = lens.surfaces[static_cast<size_t>(s)].semiApertureMm;
    // Entrance pupil: image of the stop through the surfaces in front of it.
    if (s == 0) {
        r.entrancePupilFromFirstVertexMm = 0.0;
        r.entrancePupilDiameterMm = 2.0 * stopRadius;
    } else {
        const Surface& before = lens.surfaces[static_cast<size_t>(s - 1)];
        const double n = before.mediumAfter.iorAt(wavelengthNm);
        const RayTransfer f =
            multiply(RayTransfer{1.0, before.thicknessMm / n, 0.0, 1.0}, systemMatrix(lens, 0, s - 1, wavelengthNm));
        r.entrancePupilFromFirstVertexMm = f.b / f.a;
        r.entrancePupilDiameterMm = 2.0 * stopRadius / std::abs(f.a);
    }
    // Exit pupil: image of the stop through the surfaces behind it.
    const RayTransfer g = systemMatrix(lens, s, last, wavelengthNm);
    r.exitPupilFromLastVertexMm = -nImage * g.b / g.d;
    r.exitPupilDiameterMm = 2.0 * stopRadius / std::abs(g.d);
    r.fNumber = std::abs(r.eflMm) / r.entrancePupilDiameterMm;
    const double uImage = m.c * 0.5 * r.entrancePupilDiameterMm / nImage;
    r.workingFNumber = 1.0 / (2.0 * nImage * std::abs(uImage));
    const double halfDiagonal = 0.5 * std::hypot(lens.sensorWidthMm, lens.sensorHeightMm);
    r.fieldOfViewDiagonalDeg = 2.0 * std::atan(halfDiagonal / std::abs(r.eflMm)) * 180.0 / std::numbers::pi;
    return r;
}

} // namespace fl::optics
