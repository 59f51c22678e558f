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

FlareConfig withFlareQuality(FlareConfig c, FlareQuality q) {
    // Every preset: the plan kept while the sun turns less than replanDeg, ghosts splatted at the coarsest
    // level at which they still span splatLevelSpanPx pixels. Where the lens disperses, 3 wavelengths at
    // least: 1 misses most of the colour (23% L1 on the Nikon at 10 degrees). The plan's coarse grid is 32
    // but for the draft: at 16 narrow bundles slip between its vertices and their ghosts read as empty (the
    // Nikon at 10 degrees lost 4.6% of its energy, against 0.6% at 32; docs/PERFORMANCE.md).
    c.coarseGrid = 32;
    switch (q) {
    case FlareQuality::Draft:
        // While the sun or the camera moves: 8 x 8 grids (exact coverage keeps the energy; shapes soften),
        // coarse levels, a 16 x 16 coarse grid, the plan kept over a degree.
        c.coarseGrid = 16;
        c.minAdaptiveGrid = 8;
        c.maxAdaptiveGrid = 8;
        c.replanDeg = 1.0;
        c.splatLevelSpanPx = 16.0;
        break;
    case FlareQuality::Default:
        // 16 x 16 grids: with exact coverage finer grids pay little (fixed 16 against 32 at 3 wavelengths:
        // 2.97% against 2.73% L1 in the benchmark of 2026-12-15), the plan kept over half a degree (over a
        // degree the stale entrance boxes cost 2.5 points of L1 at 10 degrees).
        c.minAdaptiveGrid = 16;
        c.maxAdaptiveGrid = 16;
        c.replanDeg = 0.5;
        c.splatLevelSpanPx = 32.0;
        break;
    case FlareQuality::Quality:
        // Seven wavelengths (the main accuracy knob: 16 x 16 grids at 7 wavelengths gave 1.90% L1 against
        // 2.97% at 3), grids of 16 to 32 by deformation, finer splat levels.
        if (c.wavelengths == 0) c.wavelengths = 7;
        c.minAdaptiveGrid = 16;
        c.maxAdaptiveGrid = 32;
        c.replanDeg = 0.5;
        c.splatLevelSpanPx = 48.0;
        break;
    }
    return c;
}

} // namespace fl::flare
