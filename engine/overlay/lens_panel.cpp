#include "overlay/lens_panel.h"

#include "optics/paraxial.h"

#include <algorithm>
#include <cmath>

namespace fl::overlay {
namespace {

constexpr float kMarginPx = 8.0f;

double edgeZ(const optics::Surface& s, double zVertexMm, double yMm) {
    const double sag = optics::surfaceSagMm(s, std::abs(yMm));
    return zVertexMm + (std::isfinite(sag) ? sag : 0.0);
}

// How far outside its aperture a point on step `step` lies (> 1: outside).
double apertureRelative(const optics::Lens& lens, const optics::TraceContext& ctx, const optics::PathStep& step,
                        const glm::dvec3& p) {
    const optics::Surface& s = lens.surfaces[size_t(step.surface)];
    if (s.isStop())
        return ctx.aperture.relative(p.x, p.y, s.semiApertureMm);
    return std::hypot(p.x, p.y) / s.semiApertureMm;
}

// Liang-Barsky: clips segment a-b to the rectangle; false when nothing is left.
bool clipSegment(glm::vec2& a, glm::vec2& b, const PanelRect& r) {
    double t0 = 0.0, t1 = 1.0;
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double p[4] = {-dx, dx, -dy, dy};
    const double q[4] = {a.x - r.x, r.x + r.w - a.x, a.y - r.y, r.y + r.h - a.y};
    for (int i = 0; i < 4; ++i) {
        if (p[i] == 0.0) {
            if (q[i] < 0.0)
                return false;
            continue;
        }
        const double t = q[i] / p[i];
        if (p[i] < 0.0)
            t0 = std::max(t0, t);
        else
            t1 = std::min(t1, t);
        if (t0 > t1)
            return false;
    }
    const glm::vec2 a0 = a;
    a = a0 + float(t0) * glm::vec2(dx, dy);
    b = a0 + float(t1) * glm::vec2(dx, dy);
    return true;
}

void polyline(OverlayBuilder& ov, const PanelRect& r, const std::vector<glm::vec2>& pts, size_t first, size_t last,
              float widthPx, glm::vec4 color) {
    for (size_t i = first + 1; i <= last && i < pts.size(); ++i) {
        glm::vec2 a = pts[i - 1], b = pts[i];
        if (std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(b.x) && std::isfinite(b.y) && clipSegment(a, b, r))
            ov.line(a, b, widthPx, color);
    }
}

} // namespace

LensPanel layoutLensPanel(const optics::Lens& lens, const LensPanelSettings& settings, PanelRect rect) {
    LensPanel panel;
    panel.rect = rect;
    const std::vector<double> z = lens.vertexZMm();
    const double sensorZ = z.back() + lens.sensorGapMm();
    double maxAperture = 0.5 * lens.sensorHeightMm;
    for (const optics::Surface& s : lens.surfaces)
        maxAperture = std::max(maxAperture, s.semiApertureMm);
    const double span = sensorZ - z.front();
    panel.zMinMm = z.front() - 0.1 * span - 2.0;
    const double zMaxMm = sensorZ + 2.0, heightMm = 2.3 * maxAperture;
    panel.pxPerMm = std::min((rect.w - 2.0 * kMarginPx) / (zMaxMm - panel.zMinMm), (rect.h - 2.0 * kMarginPx) / heightMm);
    // Centre the drawing horizontally in the panel.
    panel.zMinMm -= 0.5 * ((rect.w - 2.0 * kMarginPx) / panel.pxPerMm - (zMaxMm - panel.zMinMm)) +
                    kMarginPx / panel.pxPerMm;

    panel.axis = {panel.toPx(panel.zMinMm, 0.0), panel.toPx(zMaxMm + 1.0, 0.0)};
    for (size_t i = 0; i < lens.surfaces.size(); ++i) {
        const optics::Surface& s = lens.surfaces[i];
        if (s.isStop()) {
            const double r = s.semiApertureMm, out = std::max(r * 1.3, r + 2.0);
            panel.stop.push_back({panel.toPx(z[i], r), panel.toPx(z[i], out)});
            panel.stop.push_back({panel.toPx(z[i], -r), panel.toPx(z[i], -out)});
            continue;
        }
        std::vector<glm::vec2> profile;
        for (int k = 0; k <= 32; ++k) {
            const double y = -s.semiApertureMm + 2.0 * s.semiApertureMm * k / 32.0;
            profile.push_back(panel.toPx(edgeZ(s, z[i], y), y));
        }
        panel.surfaces.push_back(profile);
        // Element edges: join this surface to the next when glass lies between them.
        if (!s.mediumAfter.isAir() && i + 1 < lens.surfaces.size()) {
            const optics::Surface& n = lens.surfaces[i + 1];
            const double ya = s.semiApertureMm, yb = n.semiApertureMm, ym = std::max(ya, yb);
            for (double sign : {1.0, -1.0})
                panel.surfaces.push_back({panel.toPx(edgeZ(s, z[i], ya), sign * ya), panel.toPx(edgeZ(s, z[i], ya), sign * ym),
                                          panel.toPx(edgeZ(n, z[i + 1], yb), sign * ym),
                                          panel.toPx(edgeZ(n, z[i + 1], yb), sign * yb)});
        }
    }
    const double hs = 0.5 * lens.sensorHeightMm;
    panel.sensor = {panel.toPx(sensorZ, -hs), panel.toPx(sensorZ, hs)};

    // The fan: parallel rays of the light's direction across the entrance pupil, in the light's meridian.
    const glm::dvec3 d = glm::normalize(settings.lightDirectionLens);
    if (d.z <= 1e-6)
        return panel; // light from behind the lens: nothing reaches the sensor
    const double radial = std::hypot(d.x, d.y);
    panel.meridianXY = radial > 1e-12 ? glm::dvec2(d.x, d.y) / radial : glm::dvec2(0.0, 1.0);
    const optics::ParaxialResult paraxial = optics::analyseParaxial(lens, settings.wavelengthNm);
    const double pupilZ = paraxial.entrancePupilFromFirstVertexMm + z.front();
    const double r = 0.5 * paraxial.entrancePupilDiameterMm * settings.pupilFraction;
    const optics::TraceContext ctx = optics::makeTraceContext(lens, settings.wavelengthNm, settings.aperture);
    const std::vector<optics::PathStep> path =
        settings.ghost ? optics::ghostPath(lens, *settings.ghost) : optics::directPath(lens);
    const int count = std::max(1, settings.rays);
    for (int i = 0; i < count; ++i) {
        const double h = count == 1 ? 0.0 : -r + 2.0 * r * i / (count - 1);
        const glm::dvec3 atPupil(h * panel.meridianXY.x, h * panel.meridianXY.y, pupilZ);
        const glm::dvec3 start = atPupil + ((panel.zMinMm - pupilZ) / d.z) * d;
        std::vector<glm::dvec3> points{start};
        optics::TraceOptions options;
        options.points = &points;
        options.throughput = false;
        const optics::TraceResult result = optics::tracePath(ctx, path, optics::Ray{start, d}, options);
        LensPanelRay ray;
        ray.traced = result.ok();
        for (size_t k = 0; k < points.size(); ++k) {
            const glm::dvec3& p = points[k];
            ray.pointsPx.push_back(panel.toPx(p.z, p.x * panel.meridianXY.x + p.y * panel.meridianXY.y));
            if (ray.leavesAt < 0 && k >= 1 && k <= path.size() && apertureRelative(lens, ctx, path[k - 1], p) > 1.0)
                ray.leavesAt = int(k);
        }
        if (!ray.traced && ray.leavesAt < 0)
            ray.leavesAt = int(points.size()) - 1; // ends where it missed: mark its last point
        panel.rays.push_back(std::move(ray));
    }
    return panel;
}

void drawLensPanel(OverlayBuilder& ov, const LensPanel& panel, const std::string& title, glm::vec4 rayColor) {
    const PanelRect& r = panel.rect;
    const glm::vec4 background(0.02f, 0.03f, 0.06f, 0.82f), glass(0.55f, 0.75f, 1.0f, 1.0f),
        stopColor(1.0f, 1.0f, 1.0f, 1.0f), sensorColor(0.35f, 0.9f, 0.4f, 1.0f), axisColor(0.5f, 0.5f, 0.5f, 0.7f),
        clipped(rayColor.r * 0.35f, rayColor.g * 0.35f, rayColor.b * 0.35f, 0.6f), mark(1.0f, 0.2f, 0.15f, 1.0f);
    ov.rect(r.x, r.y, r.w, r.h, background);
    polyline(ov, r, panel.axis, 0, 1, 1.0f, axisColor);
    for (const std::vector<glm::vec2>& s : panel.surfaces)
        polyline(ov, r, s, 0, s.size() - 1, 1.5f, glass);
    for (const std::vector<glm::vec2>& s : panel.stop)
        polyline(ov, r, s, 0, 1, 3.0f, stopColor);
    polyline(ov, r, panel.sensor, 0, 1, 2.5f, sensorColor);
    for (const LensPanelRay& ray : panel.rays) {
        if (ray.pointsPx.size() < 2)
            continue;
        const size_t leaves = ray.leavesAt < 0 ? ray.pointsPx.size() - 1 : size_t(ray.leavesAt);
        polyline(ov, r, ray.pointsPx, 0, leaves, 1.2f, rayColor);
        polyline(ov, r, ray.pointsPx, leaves, ray.pointsPx.size() - 1, 1.0f, clipped);
        if (ray.leavesAt >= 0) {
            const glm::vec2 p = ray.pointsPx[leaves];
            if (p.x >= r.x && p.x <= r.x + r.w && p.y >= r.y && p.y <= r.y + r.h)
                ov.rect(p.x - 2.0f, p.y - 2.0f, 4.0f, 4.0f, mark);
        }
    }
    // The title at the scale that fits, cut to the panel's width (nothing is drawn outside the panel).
    const float scale = r.w >= 400.0f ? 2.0f : 1.0f;
    std::string fitted = title;
    while (!fitted.empty() && OverlayBuilder::textSize(fitted, scale).x > r.w - 12.0f)
        fitted.pop_back();
    ov.text(r.x + 6.0f, r.y + 4.0f, fitted, glm::vec4(1.0f), scale);
}

} // namespace fl::overlay
