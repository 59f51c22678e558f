#include "flare/compare.h"
#include "flare/flare_quality.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace fl::flare {

double imagePowerMm2(const std::vector<float>& rgba, double pixelAreaMm2) {
    double sum = 0.0;
    for (size_t i = 0; i + 3 < rgba.size(); i += 4) sum += (double(rgba[i]) + rgba[i + 1] + rgba[i + 2]) / 3.0;
    return sum * pixelAreaMm2;
}

double relativeL1(const std::vector<float>& value, const std::vector<float>& reference) {
    double diff = 0.0, norm = 0.0;
    for (size_t i = 0; i < reference.size(); ++i) {
        if (i % 4 == 3) continue;
        diff += std::abs(double(value[i]) - reference[i]);
        norm += std::abs(double(reference[i]));
    }
    return norm > 0.0 ? diff / norm : (diff > 0.0 ? INFINITY : 0.0);
}

namespace {

ApertureSettings apertureFor(const optics::ApertureShape& shape) {
    ApertureSettings a;
    a.blades = shape.blades;
    a.rotationDeg = shape.rotationDeg;
    return a;
}

optics::ReferenceSettings referenceSettings(const optics::Lens& lens, const CompareSettings& s) {
    optics::ReferenceSettings r;
    r.weighting = chooseSpectralWeighting(lens, s.wavelengths); // the GPU's, at the same wavelengths
    r.sunXDeg = s.sunXDeg, r.sunYDeg = s.sunYDeg;
    r.sunDiameterDeg = s.sunDiameterDeg;
    r.width = s.width;
    r.wavelengths = s.wavelengths;
    r.seed = s.seed;
    r.threads = s.threads;
    r.includeDirect = false;
    r.aperture = s.aperture;
    return r;
}

} // namespace

std::vector<optics::Ghost> brightestGhosts(const optics::Lens& lens, const CompareSettings& s, int count) {
    optics::ReferenceSettings r = referenceSettings(lens, s);
    r.raysPerPath = s.selectionRays;
    r.width = 32;
    const optics::ReferenceImage image = optics::renderGhostReference(lens, r);
    std::vector<size_t> order(image.paths.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return image.paths[a].powerMm2 > image.paths[b].powerMm2; });
    std::vector<optics::Ghost> out;
    for (size_t i = 0; i < order.size() && int(out.size()) < count; ++i)
        if (!image.paths[order[i]].direct && image.paths[order[i]].powerMm2 > 0.0) out.push_back(image.paths[order[i]].ghost);
    return out;
}

std::vector<GhostComparison> compareWithReference(const gpu::Context& ctx, const optics::Lens& lens,
                                                  const CompareSettings& s) {
    if (s.grid == 0 && s.quality.empty()) throwUserError("--grid 0 (adaptive grids) needs --flare-quality");
    if (s.grid != 0 && (s.grid < 4 || s.grid > 256)) throwUserError("--grid must be 4..256 (or 0 with --flare-quality)");
    if (s.cutLossBudget >= 0.0 && s.grid != 0)
        throwUserError("--cut-loss-budget applies to adaptive grids only: give --grid 0 --flare-quality P");
    if (s.wavelengths < 1 || s.wavelengths > FL_FLARE_MAX_WAVELENGTHS)
        throwUserError("--wavelengths must be 1.." + std::to_string(FL_FLARE_MAX_WAVELENGTHS));
    const std::vector<optics::Ghost> ghosts = s.ghosts.empty() ? brightestGhosts(lens, s, s.top) : s.ghosts;
    if (ghosts.empty()) return {};

    // Two halves with different seeds: their average is the reference, half their L1 its noise.
    optics::ReferenceSettings r = referenceSettings(lens, s);
    r.raysPerPath = std::max(1L, s.rays / 2);
    r.ghosts = ghosts;
    r.layerPerPath = true;
    optics::ReferenceImage reference = optics::renderGhostReference(lens, r);
    r.seed = s.seed + 7919;
    const optics::ReferenceImage second = optics::renderGhostReference(lens, r);
    std::vector<double> noise(ghosts.size(), 0.0);
    for (size_t i = 0; i < ghosts.size(); ++i) {
        noise[i] = 0.5 * relativeL1(second.pathRgba[i], reference.pathRgba[i]);
        for (size_t p = 0; p < reference.pathRgba[i].size(); ++p)
            reference.pathRgba[i][p] = 0.5f * (reference.pathRgba[i][p] + second.pathRgba[i][p]);
        const double e1 = reference.paths[i].standardErrorMm2, e2 = second.paths[i].standardErrorMm2;
        reference.paths[i].powerMm2 = 0.5 * (reference.paths[i].powerMm2 + second.paths[i].powerMm2);
        reference.paths[i].standardErrorMm2 = 0.5 * std::sqrt(e1 * e1 + e2 * e2);
    }

    FlareConfig config;
    if (!s.quality.empty()) config = withFlareQuality(config, parseFlareQuality(s.quality, "--flare-quality"));
    config.wavelengths = s.wavelengths;
    config.fixedGrid = s.grid;
    config.replanDeg = 0.0; // each ghost's image planned for itself (the solo ghost)
    if (s.cutLossBudget >= 0.0) config.cutLossBudget = s.cutLossBudget;
    config.boxFromCoarse = s.boxFromCoarse;
    config.cullThreshold = 0.0;
    config.ghosts = ghosts;
    config.aperture = apertureFor(s.aperture);
    config.targetFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
    if (s.grid > 0)
        config.maxVertices = uint32_t(std::min<uint64_t>(uint64_t(ghosts.size()) * s.wavelengths * s.grid * s.grid, 1u << 24));
    FlareRenderer renderer;
    struct Guard {
        FlareRenderer& r;
        ~Guard() { r.destroy(); } // also when init or a render throws
    } guard{renderer};
    renderer.init(ctx, lens, config);
    const glm::dvec3 light = lightFromSunAngles(s.sunXDeg, s.sunYDeg);
    std::vector<GhostComparison> out;
    for (size_t i = 0; i < ghosts.size(); ++i) {
        const SensorImage gpuImage = renderSensorImage(ctx, renderer, light, reference.width, reference.height, int(i),
                                                       glm::dvec3(1.0), s.gpuSunDisc ? s.sunDiameterDeg : 0.0);
        const double pixelArea = reference.pixelWidthMm * reference.pixelHeightMm;
        GhostComparison c;
        c.ghost = ghosts[i];
        c.referenceMm2 = imagePowerMm2(reference.pathRgba[i], pixelArea);
        c.gpuMm2 = imagePowerMm2(gpuImage.rgba, pixelArea);
        c.referenceRelativeError = reference.paths[i].relativeError();
        c.energyError = c.referenceMm2 > 0.0 ? c.gpuMm2 / c.referenceMm2 - 1.0 : 0.0;
        c.l1 = relativeL1(gpuImage.rgba, reference.pathRgba[i]);
        c.referenceNoiseL1 = noise[i];
        c.width = reference.width, c.height = reference.height;
        c.gpuRgba = gpuImage.rgba;
        c.referenceRgba = reference.pathRgba[i];
        out.push_back(c);
    }
    return out;
}

} // namespace fl::flare
