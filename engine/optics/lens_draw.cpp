#include "optics/lens_draw.h"

#include "optics/paraxial.h"
#include "optics/trace.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

namespace fl::optics {
namespace {

constexpr std::uint32_t kSurfaceRgb = 0x1f3a93, kStopRgb = 0x000000, kAxisRgb = 0x999999, kSensorRgb = 0x2e7d32;
constexpr std::uint32_t kAxialRgb = 0xd35400, kFieldRgb = 0x8e44ad, kGhostRgb = 0xc0392b, kClippedRgb = 0xbbbbbb;

double edgeZ(const Surface& s, double z, double y) {
    const double sag = surfaceSagMm(s, y);
    return z + (std::isfinite(sag) ? sag : 0.0);
}

void addFan(LensDrawing& d, const Lens& lens, const std::vector<PathStep>& path, double angleDeg, int rays,
            std::uint32_t rgb, bool chief) {
    const ParaxialResult p = analyseParaxial(lens);
    const TraceContext ctx = makeTraceContext(lens, kDLineNm);
    const double a = angleDeg * std::numbers::pi / 180.0;
    const double zStart = std::min(0.0, p.entrancePupilFromFirstVertexMm) - 0.15 * (d.zMaxMm - d.zMinMm) - 5.0;
    const double r = 0.5 * p.entrancePupilDiameterMm;
    std::vector<double> heights;
    for (int i = 0; i < rays; ++i) heights.push_back(rays == 1 ? 0.0 : -r + 2.0 * r * i / (rays - 1));
    if (chief) heights.push_back(0.0);
    for (size_t i = 0; i < heights.size(); ++i) {
        const double h = heights[i];
        const glm::dvec3 dir{0.0, std::sin(a), std::cos(a)};
        const double yStart = h + (zStart - p.entrancePupilFromFirstVertexMm) * std::tan(a);
        std::vector<glm::dvec3> pts{{0.0, yStart, zStart}};
        TraceOptions opt;
        opt.points = &pts;
        opt.throughput = false;
        const TraceResult res = tracePath(ctx, path, Ray{{0.0, yStart, zStart}, dir}, opt);
        Polyline line;
        line.rgb = res.passes() ? rgb : kClippedRgb;
        line.widthPx = chief && i + 1 == heights.size() ? 1.6 : 1.0;
        for (const glm::dvec3& q : pts) line.zyMm.push_back({q.z, q.y});
        d.lines.push_back(line);
    }
}

} // namespace

LensDrawing drawLens(const Lens& lens, const DrawSettings& settings) {
    LensDrawing d;
    const std::vector<double> z = lens.vertexZMm();
    const double sensorZ = z.back() + lens.sensorGapMm();
    double maxAperture = 0.5 * lens.sensorHeightMm;
    for (const Surface& s : lens.surfaces) maxAperture = std::max(maxAperture, s.semiApertureMm);
    d.zMinMm = -0.2 * (sensorZ - z.front()) - 5.0;
    d.zMaxMm = sensorZ + 5.0;
    d.yMinMm = -1.15 * maxAperture, d.yMaxMm = 1.15 * maxAperture;
    d.lines.push_back({{{d.zMinMm, 0.0}, {d.zMaxMm, 0.0}}, kAxisRgb, 0.6});
    for (size_t i = 0; i < lens.surfaces.size(); ++i) {
        const Surface& s = lens.surfaces[i];
        if (s.isStop()) {
            const double r = s.semiApertureMm, out = std::max(r * 1.3, r + 2.0);
            d.lines.push_back({{{z[i], r}, {z[i], out}}, kStopRgb, 2.5});
            d.lines.push_back({{{z[i], -r}, {z[i], -out}}, kStopRgb, 2.5});
            continue;
        }
        Polyline profile{{}, kSurfaceRgb, 1.4};
        for (int k = 0; k <= 64; ++k) {
            const double y = -s.semiApertureMm + 2.0 * s.semiApertureMm * k / 64.0;
            profile.zyMm.push_back({edgeZ(s, z[i], y), y});
        }
        d.lines.push_back(profile);
        // Element edges: join this surface to the next one when glass lies between them.
        if (!s.mediumAfter.isAir() && i + 1 < lens.surfaces.size()) {
            const Surface& n = lens.surfaces[i + 1];
            const double ya = s.semiApertureMm, yb = n.semiApertureMm, ym = std::max(ya, yb);
            for (double sign : {1.0, -1.0})
                d.lines.push_back({{{edgeZ(s, z[i], ya), sign * ya}, {edgeZ(s, z[i], ya), sign * ym},
                                    {edgeZ(n, z[i + 1], yb), sign * ym}, {edgeZ(n, z[i + 1], yb), sign * yb}},
                                   kSurfaceRgb, 1.0});
        }
    }
    const double hs = 0.5 * lens.sensorHeightMm;
    d.lines.push_back({{{sensorZ, -hs}, {sensorZ, hs}}, kSensorRgb, 2.0});

    double field = settings.fieldDeg;
    if (field == 0.0) field = std::min(30.0, 0.5 * analyseParaxial(lens).fieldOfViewDiagonalDeg);
    const std::vector<PathStep> direct = directPath(lens);
    addFan(d, lens, direct, 0.0, settings.raysPerFan, kAxialRgb, false);
    addFan(d, lens, direct, field, 3, kFieldRgb, true);
    if (settings.ghost) addFan(d, lens, ghostPath(lens, *settings.ghost), 0.0, settings.raysPerFan, kGhostRgb, false);
    // Rays may wander outside the frame (ghosts, clipped rays): the frame stays the lens's.
    return d;
}

std::string drawingToSvg(const LensDrawing& d, const std::string& title) {
    std::ostringstream o;
    const double w = d.zMaxMm - d.zMinMm, h = d.yMaxMm - d.yMinMm;
    const double pxPerMm = 1200.0 / w;
    o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w * pxPerMm << "\" height=\"" << h * pxPerMm
      << "\" viewBox=\"" << d.zMinMm << " " << -d.yMaxMm << " " << w << " " << h << "\">\n";
    o << "<title>" << title << "</title>\n<rect x=\"" << d.zMinMm << "\" y=\"" << -d.yMaxMm << "\" width=\"" << w
      << "\" height=\"" << h << "\" fill=\"white\"/>\n";
    for (const Polyline& l : d.lines) {
        char colour[8];
        std::snprintf(colour, sizeof(colour), "#%06x", static_cast<unsigned>(l.rgb & 0xffffff));
        o << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"" << l.widthPx / pxPerMm << "\" points=\"";
        for (const auto& [zz, yy] : l.zyMm) o << zz << "," << -yy << " ";
        o << "\"/>\n";
    }
    o << "</svg>\n";
    return o.str();
}

std::vector<std::uint8_t> rasteriseDrawing(const LensDrawing& d, int widthPx, int& heightPx) {
    const double pxPerMm = widthPx / (d.zMaxMm - d.zMinMm);
    heightPx = std::max(1, static_cast<int>(std::lround((d.yMaxMm - d.yMinMm) * pxPerMm)));
    std::vector<std::uint8_t> rgba(static_cast<size_t>(widthPx) * heightPx * 4, 255);
    auto plot = [&](double x, double y, std::uint32_t rgb, double coverage) {
        const int ix = static_cast<int>(std::floor(x)), iy = static_cast<int>(std::floor(y));
        if (ix < 0 || iy < 0 || ix >= widthPx || iy >= heightPx || coverage <= 0.0) return;
        std::uint8_t* p = &rgba[(static_cast<size_t>(iy) * widthPx + ix) * 4];
        const double c[3] = {double((rgb >> 16) & 255), double((rgb >> 8) & 255), double(rgb & 255)};
        const double a = std::min(1.0, coverage);
        for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(std::lround(p[k] * (1.0 - a) + c[k] * a));
    };
    for (const Polyline& l : d.lines) {
        for (size_t i = 1; i < l.zyMm.size(); ++i) {
            // Sample the segment densely and stamp a disc of the line width (simple, good enough for drawings).
            const double x0 = (l.zyMm[i - 1].first - d.zMinMm) * pxPerMm, y0 = (d.yMaxMm - l.zyMm[i - 1].second) * pxPerMm;
            const double x1 = (l.zyMm[i].first - d.zMinMm) * pxPerMm, y1 = (d.yMaxMm - l.zyMm[i].second) * pxPerMm;
            const double len = std::hypot(x1 - x0, y1 - y0);
            if (!std::isfinite(len) || len > 1e5) continue;
            const int steps = std::max(1, static_cast<int>(std::ceil(len * 2.0)));
            const double r = 0.5 * l.widthPx;
            for (int s = 0; s <= steps; ++s) {
                const double x = x0 + (x1 - x0) * s / steps, y = y0 + (y1 - y0) * s / steps;
                for (int dy = -2; dy <= 2; ++dy)
                    for (int dx = -2; dx <= 2; ++dx) {
                        const double px = std::floor(x) + dx + 0.5, py = std::floor(y) + dy + 0.5;
                        const double dist = std::hypot(px - x, py - y);
                        plot(px, py, l.rgb, 0.35 * std::clamp(r + 0.5 - dist, 0.0, 1.0));
                    }
            }
        }
    }
    return rgba;
}

} // namespace fl::optics
