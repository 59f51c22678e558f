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

// Where the lens disperses, 3 wavelengths at least: 1 misses most of the colour (23% L1 on the Nikon at 10
// degrees). The coarse grid of the plan is 32 but for the draft: at 16 narrow bundles slip between its
// vertices and their ghosts read as empty (the Nikon at 10 degrees lost 4.6% of its energy against 0.6% at
// 32; docs/PERFORMANCE.md).
// - draft, while the sun or the camera moves: 8 x 8 grids (exact coverage keeps the energy; shapes soften),
//   coarse splat levels, the plan kept over 1.5 degrees, its boxes following the sun (kept over a degree:
//   6.78% -> 6.28% L1 with the boxes moved; over 1.5 degrees 7.05%, 9.15% with them where they were; a new
//   plan every seventh frame instead of every fifth: mean 26.2-26.4 -> 23.9 ms);
// - default: 16 x 16 grids (with exact coverage finer grids pay little: fixed 16 against 32 at 3 wavelengths,
//   2.97% against 2.73% L1 in the benchmark of 2026-12-15), the plan kept over a degree, its boxes following
//   the sun (FlareConfig::shiftPlanBoxes: a plan a degree old cost 4.41% L1 with its boxes where they were,
//   2.90% with them moved, against 2.87% for a plan half a degree old; a new plan every fifth frame instead
//   of every third: mean 105 -> 94 ms), splat levels 24 pixels a level (32: 77 -> 70 ms a frame, 2.90% ->
//   2.92% L1; docs/PERFORMANCE.md, 2026-12-24);
// - quality: more wavelengths (the main accuracy knob: 16 x 16 grids at 7 wavelengths gave 1.90% L1 against
//   2.97% at 3 on the reference of 2026-12-15), grids of 16 to 24 by deformation, finer splat levels.
// Centre sampling in the splat (FlareConfig::centreSampling), in the quality preset too since 2026-12-24 (below):
// the default's splat 182 -> 125 ms for 3.72% -> 3.77% L1, the quality's 2.37% -> 2.49% (docs/PERFORMANCE.md,
// 2026-12-18).
// The estimating round over each pilot box on 16 x 16 grids but for the quality preset: a re-planned default
// frame's coarse pass 534 -> 226 ms, 3.54% -> 3.72% L1 (docs/PERFORMANCE.md, 2026-12-18).
// The draft's on 12 x 12: its coarse pass 74 -> 42 ms, the viewer's sun turned by 1-degree keys 208 -> 188-191
// ms a frame, its L1 at its worst 6.99% -> 7.32% (8 x 8 made its splat slower: 64 -> 100 ms; 2026-12-22).
// A new plan from the last pilot round's boxes within 1.5 degrees of its sun (FlareConfig::pilotReuseDeg; at 2
// degrees a 25-degree sun lost 1.4% of its energy), 3 for the draft, whose plans are a degree apart: the
// viewer's sun turned by 1-degree keys otherwise re-plans 2 degrees from the last pilot every time (draft
// 6.72% -> 6.99% L1 at its worst, the pilot 3.96 degrees old; docs/PERFORMANCE.md, 2026-12-22).
// Wavelengths by need (FlareConfig::sharedPathPx, sharedPathCells): a ghost whose landings move by at most 4
// pixels of its level and its grid quads by at most 0.2 of their size (0.3 for the draft) between the
// wavelengths, and whose bundle does not fold, is traced on one path carrying every wavelength's throughput. On
// the Nikon at 10 degrees (reference 6.0e7 rays, noise 1.9%): the default's plan-kept frame 177 -> 84 ms (mean
// 200 -> 110) for 3.56% -> 3.62% L1, the draft's 63 -> 28 ms for 7.32% -> 7.31%. Thresholds of 2 pixels and 0.1
// cells gave 106 ms for the default; the quality preset at 4 and 0.2 took 1466 -> 515 ms for +0.17 points of
// L1, so it traces every wavelength (docs/PERFORMANCE.md, 2026-12-24).
// Grids by need at the cuts (FlareConfig::cutLossBudget) but for the draft: a ghost whose grid is predicted to
// misplace more than 2% of its energy at the clear apertures and the stop, light that is more than a quarter
// of a percent of the flare's, gets a finer one (the fisheye's ghost 4,2 at 30 degrees lost 26% of its energy
// on the default grids, 0.3% so raised; on the Nikon at 10 degrees the frame's time does not move). The draft,
// whose 8 x 8 grids would raise a dozen ghosts (its frame 26 -> 33 ms), keeps its grids while the sun moves
// (docs/PERFORMANCE.md, 2026-12-24).
// Five wavelengths for the quality preset, seven before the quadratic spectral weights
// (optics::SpectralWeighting::Quadratic): on the Nikon at 10 degrees seven gave 2.26% L1 in 1310 ms, five 2.26%
// in 899 ms, four 2.28% in 707 ms, three 2.40% in 515 ms (docs/PERFORMANCE.md, 2026-12-24). The draft's splat
// levels 8 pixels a level instead of 16: its frame 23.6 -> 21.7 ms for 6.41% -> 6.78% L1.
// Against a reference of four times the rays (noise 0.92% L1 instead of 1.88%), which can tell the quality
// preset's error from the reference's own, the quality preset is four wavelengths, centre sampling, grids of
// 16 to 24, splat levels of 32 pixels and a plan kept over a degree with its boxes following the sun: 1.62% L1
// in 375 ms a frame, where five wavelengths, the exact clip, grids up to 32 and levels of 48 pixels gave 1.34%
// in 1053 ms; each of those knobs on its own (three wavelengths 1.57% -> 1.75% for 563 -> 450 ms with centre
// sampling; grids up to 24 1.75% -> 1.80% for 423 -> 314 ms) in docs/PERFORMANCE.md, 2026-12-24 evening.
// The draft samples the pixel centres of every ghost whose bundle does not fold (FlareConfig::centreCellPx 0),
// the small ones too, whose cells are under a pixel of their level (the others keep the exact clip there): on the
// Nikon at 10 degrees 6.85% -> 7.10% L1 for a frame of 23.7-24.8 -> 20.8-21.3 ms median, 26.6-27.2 -> 24.0 ms
// mean (three A/B rounds; the Canon 200mm at 5 degrees 6.89% either way, the fisheye at 20 degrees 20.6% ->
// 20.7%; docs/PERFORMANCE.md, 2026-12-24 night).
constexpr Preset kDraft{0, 16, 12, 8, 8, 1.5, 8.0, true, 3.0, 4.0, 0.3, 0.0, 0.0};
constexpr Preset kDefault{0, 32, 16, 16, 16, 1.0, 24.0, true, 1.5, 4.0, 0.2, 0.02, 1.0};
constexpr Preset kQuality{4, 32, 32, 16, 24, 1.0, 32.0, true, 1.5, 0.0, 0.0, 0.02, 1.0};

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
