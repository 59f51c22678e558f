#include "flare/flare_lens.h"

#include "core/error.h"
#include "optics/coating.h"
#include "optics/ghost_magnification.h"
#include "optics/paraxial.h"
#include "optics/reference.h"
#include "optics/spectrum.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fl::flare {

bool lensHasCoatings(const optics::Lens& lens) {
    for (const optics::Surface& s : lens.surfaces)
        if (s.coating.kind != optics::CoatingKind::None) return true;
    return false;
}

optics::SpectralWeighting chooseSpectralWeighting(const optics::Lens& lens, int wavelengths) {
    if (wavelengths < 2 || wavelengths > 7) return optics::SpectralWeighting::Intervals;
    for (const optics::Surface& s : lens.surfaces)
        if (s.coating.kind == optics::CoatingKind::Multilayer) return optics::SpectralWeighting::Intervals;
    return optics::SpectralWeighting::Quadratic;
}

optics::SpectralSamples ghostSpectralSamples(const optics::Lens& lens, int wavelengths) {
    return optics::spectralSamples(wavelengths, chooseSpectralWeighting(lens, wavelengths));
}

int chooseWavelengthCount(const optics::Lens& lens, int requested) {
    if (requested > 0) return requested;
    return lens.hasDispersionData() || lensHasCoatings(lens) ? 3 : 1;
}

optics::Lens lensAtFNumber(const optics::Lens& lens, double fNumber) {
    if (fNumber <= 0.0) return lens;
    const int stop = lens.stopIndex();
    if (stop < 0) throwUserError("--f-number: the lens has no aperture stop to open or close");
    const double nominal = optics::analyseParaxial(lens).fNumber;
    optics::Lens out = lens;
    out.surfaces[static_cast<size_t>(stop)].semiApertureMm *= nominal / fNumber;
    return out;
}

double entrancePlaneZMm(const optics::Lens& lens) {
    // The reference's plane: 1 mm in front of the front surface's sag at its clear aperture.
    const optics::Surface& front = lens.surfaces.front();
    const double frontSag = optics::surfaceSagMm(front, front.semiApertureMm);
    return std::min(0.0, std::isfinite(frontSag) ? frontSag : -front.semiApertureMm) - 1.0;
}

glm::dvec4 fullEntranceBox(const optics::Lens& lens, double entranceZMm, const glm::dvec3& light) {
    const double shiftX = -entranceZMm * light.x / light.z, shiftY = -entranceZMm * light.y / light.z;
    const double half = lens.surfaces.front().semiApertureMm * 1.02 + 0.01;
    return {-shiftX - half, -shiftY - half, -shiftX + half, -shiftY + half};
}

glm::dvec3 lightFromSunAngles(double sunXDeg, double sunYDeg) { return optics::sunLightDirection(sunXDeg, sunYDeg); }

glm::dvec2 sunAnglesDeg(const glm::dvec3& light) {
    const double toDeg = 180.0 / std::numbers::pi;
    return {std::atan2(-light.x, light.z) * toDeg, std::atan2(-light.y, light.z) * toDeg};
}

namespace {

uint32_t surfaceKind(const optics::Surface& s) {
    switch (s.kind) {
    case optics::SurfaceKind::Spherical: return s.radiusMm == 0.0 ? FL_SURFACE_FLAT : FL_SURFACE_SPHERICAL;
    case optics::SurfaceKind::Flat: return FL_SURFACE_FLAT;
    case optics::SurfaceKind::Asphere:
    case optics::SurfaceKind::ExtendedAsphere:
    case optics::SurfaceKind::OddAsphere: return FL_SURFACE_ASPHERE;
    case optics::SurfaceKind::Stop: return FL_SURFACE_STOP;
    }
    return FL_SURFACE_FLAT;
}

static_assert(optics::kMaxExtendedTerms <= FL_SURFACE_MAX_TERMS, "the GPU surface holds fewer terms than the model");

// An extended asphere's terms, renormalised to the clear aperture R' (A_i' = A_i (R' / R)^(p i), p = 1 odd,
// 2 even): the same surface, but rho' stays near 1 inside the aperture, so that rho'^i neither overflows nor
// vanishes in float (a patent's R = 1 mm with r = 30 mm and 16 even terms would give 30^32).
void setExtendedTerms(const optics::Surface& s, gpu::FlareSurface& g) {
    if (!s.isExtended())
        return;
    const double normMm = s.semiApertureMm;
    const double power = s.kind == optics::SurfaceKind::OddAsphere ? 1.0 : 2.0;
    const double ratio = normMm / s.normRadiusMm;
    for (size_t i = 0; i < s.extendedTermsMm.size(); ++i)
        g.terms[i / 4][int(i % 4)] = float(s.extendedTermsMm[i] * std::pow(ratio, power * double(i + 1)));
    g.extended = glm::vec4(float(1.0 / normMm), float(s.extendedTermsMm.size()), float(power), 0.0f);
}

} // namespace

LensUpload buildLensUpload(const optics::Lens& lens, const std::vector<optics::Ghost>& ghosts, int wavelengths,
                           const std::vector<int>& gridSizes, double maxAreaScale) {
    if (wavelengths < 1 || wavelengths > FL_FLARE_MAX_WAVELENGTHS)
        throwUserError("--wavelengths must be 1.." + std::to_string(FL_FLARE_MAX_WAVELENGTHS));
    if (gridSizes.size() > FL_FLARE_GRID_SIZES) throwUserError("too many grid sizes");
    LensUpload up;
    const size_t count = lens.surfaces.size();
    const std::vector<double> z = lens.vertexZMm();
    for (size_t i = 0; i < count; ++i) {
        const optics::Surface& s = lens.surfaces[i];
        gpu::FlareSurface g{};
        const uint32_t kind = surfaceKind(s);
        g.geometry = glm::vec4(float(z[i]), kind == FL_SURFACE_FLAT ? 0.0f : float(s.curvature()), float(s.conic),
                               float(s.semiApertureMm));
        for (int k = 0; k < 4; ++k) {
            g.asphere0[k] = float(s.asphereCoefficients[size_t(k)]);
            g.asphere1[k] = float(s.asphereCoefficients[size_t(k + 4)]);
        }
        // The reciprocals the tracer multiplies by at every step (a division costs llvmpipe several multiplies).
        const float curvature = g.geometry.y;
        g.kind = glm::vec4(float(kind), s.coating.kind != optics::CoatingKind::None ? 1.0f : 0.0f,
                           s.semiApertureMm > 0.0 ? float(1.0 / s.semiApertureMm) : 0.0f,
                           std::abs(curvature) >= 1e-9f ? float(1.0 / double(curvature)) : 0.0f);
        setExtendedTerms(s, g);
        up.surfaces.push_back(g);
    }
    const optics::SpectralSamples spectrum = ghostSpectralSamples(lens, wavelengths);
    up.wavelengthsNm = spectrum.wavelengthsNm;
    const std::vector<glm::dvec3>& weights = spectrum.rgbWeights;
    constexpr int kSamples = FL_FLARE_REFLECTANCE_SAMPLES;
    for (double lambda : up.wavelengthsNm)
        for (size_t i = 0; i < count; ++i) {
            const float before = float(lens.mediumBefore(int(i)).iorAt(lambda));
            const float after = float(lens.surfaces[i].mediumAfter.iorAt(lambda));
            up.iors.emplace_back(before, after, before / after, after / before);
            for (int side = 0; side < 2; ++side)
                for (int j = 0; j < kSamples; ++j) {
                    const double cosI = double(j) / (kSamples - 1);
                    const double r = lens.surfaces[i].isStop()
                                         ? 0.0
                                         : optics::surfaceReflectance(lens, int(i), side == 1, cosI, lambda);
                    up.reflectance.push_back(std::isfinite(r) ? float(std::clamp(r, 0.0, 1.0)) : 1.0f);
                }
        }
    up.ghostList = ghosts;
    for (const optics::Ghost& g : ghosts)
        up.ghosts.push_back({glm::uvec4(uint32_t(g.a), uint32_t(g.b), optics::crossesStopThrice(lens, g) ? 1u : 0u, 0u),
                             glm::vec4(float(optics::ghostImageShiftMmPerRad(lens, &g)), 0.0f, 0.0f, 0.0f)});

    gpu::FlareLensHeader& h = up.header;
    const int stop = lens.stopIndex();
    h.counts = glm::uvec4(uint32_t(count), uint32_t(ghosts.size()), uint32_t(wavelengths),
                          stop < 0 ? 0xffffffffu : uint32_t(stop));
    const double entranceZ = entrancePlaneZMm(lens);
    h.sensorZ = float(z.back() + lens.sensorGapMm());
    h.sensorWidthMm = float(lens.sensorWidthMm);
    h.sensorHeightMm = float(lens.sensorHeightMm);
    h.entranceZ = float(entranceZ);
    h.entrance = glm::vec4(float(lens.surfaces.front().semiApertureMm * 1.02 + 0.01), float(maxAreaScale), 0.0f, 0.0f);
    for (size_t k = 0; k < gridSizes.size(); ++k) {
        const uint32_t n = uint32_t(gridSizes[k]);
        h.gridN[k / 4][int(k % 4)] = n;
    }
    for (int w = 0; w < wavelengths; ++w) {
        h.wavelengthNm[w / 4][w % 4] = float(up.wavelengthsNm[size_t(w)]);
        h.rgbWeight[w] = glm::vec4(glm::vec3(weights[size_t(w)]), 0.0f);
    }
    return up;
}

} // namespace fl::flare
