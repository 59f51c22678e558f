#include "flare/flare_quality.h"

#include "core/error.h"

namespace fl::flare {

FlareQuality parseFlareQuality(const std::string& text, const std::string& option) {
    if (text == "draft") return FlareQuality::Draft;
    if (text == "default") return FlareQuality::Default;
    if (text == "quality") return FlareQuality::Quality;
    throwUserError(option + " '" + text + "': expected draft, default or quality");
}

const char* flareQualityName(FlareQuality q) {
    switch (q) {
    case FlareQuality::Draft: return "draft";
    case FlareQuality::Default: return "default";
    case FlareQuality::Quality: return "quality";
    }
    return "default";
}

namespace {

// One preset's knobs (FlareConfig members of the same names; wavelengths 0: the lens's automatic count).
struct Preset {
    int wavelengths, coarseGrid, estimateGrid, minAdaptiveGrid, maxAdaptiveGrid;
    double replanDeg, splatLevelSpanPx;
    bool centreSampling;
    double pilotReuseDeg, sharedPathPx, sharedPathCells, cutLossBudget, centreCellPx;
};

// Three presets along the speed-accuracy chart (docs/PERFORMANCE.md, "How the presets were chosen", holds
// the measurements behind every value):
// - draft, while the sun or the camera moves: small grids (exact coverage keeps the energy; shapes soften),
//   coarse splat levels, the plan kept longer and its boxes following the sun;
// - default: finer grids, raised where a ghost would misplace light at the cuts, one path for the ghosts that
//   disperse little;
// - quality: more wavelengths (its main accuracy knob), grids by deformation, finer splat levels.
// The coarse grid stays at 32 but for the draft: at 16 narrow bundles slip between its vertices.
constexpr Preset kDraft{.wavelengths = 0, .coarseGrid = 16, .estimateGrid = 12, .minAdaptiveGrid = 8,
                        .maxAdaptiveGrid = 8, .replanDeg = 1.5, .splatLevelSpanPx = 8.0, .centreSampling = true,
                        .pilotReuseDeg = 3.0, .sharedPathPx = 4.0, .sharedPathCells = 0.3, .cutLossBudget = 0.0,
                        .centreCellPx = 0.0};
constexpr Preset kDefault{.wavelengths = 0, .coarseGrid = 32, .estimateGrid = 16, .minAdaptiveGrid = 16,
                          .maxAdaptiveGrid = 16, .replanDeg = 1.0, .splatLevelSpanPx = 24.0, .centreSampling = true,
                          .pilotReuseDeg = 1.5, .sharedPathPx = 4.0, .sharedPathCells = 0.2, .cutLossBudget = 0.02,
                          .centreCellPx = 1.0};
constexpr Preset kQuality{.wavelengths = 4, .coarseGrid = 32, .estimateGrid = 32, .minAdaptiveGrid = 16,
                          .maxAdaptiveGrid = 24, .replanDeg = 1.0, .splatLevelSpanPx = 32.0, .centreSampling = true,
                          .pilotReuseDeg = 1.5, .sharedPathPx = 0.0, .sharedPathCells = 0.0, .cutLossBudget = 0.02,
                          .centreCellPx = 1.0};

} // namespace

FlareConfig withFlareQuality(FlareConfig c, FlareQuality q) {
    const Preset& p = q == FlareQuality::Draft ? kDraft : q == FlareQuality::Quality ? kQuality : kDefault;
    if (c.wavelengths == 0) c.wavelengths = p.wavelengths;
    c.coarseGrid = p.coarseGrid;
    c.estimateGrid = p.estimateGrid;
    c.minAdaptiveGrid = p.minAdaptiveGrid;
    c.maxAdaptiveGrid = p.maxAdaptiveGrid;
    c.replanDeg = p.replanDeg;
    c.pilotReuseDeg = p.pilotReuseDeg;
    c.splatLevelSpanPx = p.splatLevelSpanPx;
    c.centreSampling = p.centreSampling;
    c.centreCellPx = p.centreCellPx;
    c.sharedPathPx = p.sharedPathPx;
    c.sharedPathCells = p.sharedPathCells;
    c.cutLossBudget = p.cutLossBudget;
    return c;
}

} // namespace fl::flare
