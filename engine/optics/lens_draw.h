#pragma once
// Cross-section drawing of a lens in the meridional (y-z) plane, to scale: surface profiles over their
// clear apertures, element edges, the stop, the sensor, and traced ray fans (on axis and at a field angle:
// marginal and chief rays; optionally one ghost's path). Output as SVG text or an RGBA8 raster.

#include "optics/ghosts.h"
#include "optics/lens.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace fl::optics {

struct DrawSettings {
    double fieldDeg = 0.0;         // 0: half the diagonal field of view, capped at 30 degrees
    std::optional<Ghost> ghost;
    int raysPerFan = 7;
};

struct Polyline {
    std::vector<std::pair<double, double>> zyMm;
    std::uint32_t rgb = 0x000000;
    double widthPx = 1.0;
};

struct LensDrawing {
    std::vector<Polyline> lines;
    double zMinMm = 0, zMaxMm = 0, yMinMm = 0, yMaxMm = 0;
};

LensDrawing drawLens(const Lens& lens, const DrawSettings& settings);
std::string drawingToSvg(const LensDrawing& drawing, const std::string& title);
// White background, width in pixels; height from the drawing's aspect. rgba8 is top row first.
std::vector<std::uint8_t> rasteriseDrawing(const LensDrawing& drawing, int widthPx, int& heightPx);

} // namespace fl::optics
