// What the viewer's overlay shows: lens, sun, exposure and GPU times (text and a rolling graph), the ghost
// browser, the lens cross-section panel, the reference comparison's legend and the help panel.
#include "viewer.h"

#include "flare/flare_camera.h"
#include "flare_colormap.h"
#include "optics/ghosts.h"
#include "overlay/lens_panel.h"

#include <algorithm>
#include <cstdio>

namespace fl::app {
namespace {

const glm::vec4 kWhite(1.0f), kDim(0.0f, 0.0f, 0.0f, 0.6f), kAccent(1.0f, 0.8f, 0.3f, 1.0f),
    kGhostRay(1.0f, 0.45f, 0.25f, 1.0f), kDirectRay(1.0f, 0.95f, 0.5f, 1.0f);
constexpr float kLine = 22.0f;

std::string format(const char* fmt, auto... args) {
    char text[256];
    std::snprintf(text, sizeof(text), fmt, args...);
    return text;
}

// Lines of text on a dark box with its top-left corner at (x, y); returns the box's height.
float textBox(overlay::OverlayBuilder& ov, float x, float y, const std::vector<std::string>& lines, glm::vec4 color) {
    float width = 0.0f;
    for (const std::string& l : lines)
        width = std::max(width, overlay::OverlayBuilder::textSize(l, 2.0f).x);
    const float h = float(lines.size()) * kLine + 8.0f;
    ov.rect(x, y, width + 12.0f, h, kDim);
    for (size_t i = 0; i < lines.size(); ++i)
        ov.text(x + 6.0f, y + 4.0f + float(i) * kLine, lines[i], color, 2.0f);
    return h;
}

std::string ghostSurfaces(const optics::Lens& lens, const optics::Ghost& g) {
    return format("reflects at surface %d, then %d%s", g.a + 1, g.b + 1,
                  optics::crossesStopThrice(lens, g) ? " (crosses the stop 3x)" : "");
}

void drawBrowser(overlay::OverlayBuilder& ov, const GhostBrowser& b, const FlareHook& flare, VkExtent2D extent) {
    std::vector<std::string> lines{format("ghosts by energy (%zu)", b.ranked.size())};
    const int selected = b.selected ? b.rankOf(*b.selected) : -1;
    const int first = std::max(0, std::min(selected - 3, int(b.ranked.size()) - 7));
    for (int i = first; i < std::min(int(b.ranked.size()), first + 7); ++i) {
        const flare::GhostPlanInfo& g = b.ranked[size_t(i)];
        lines.push_back(format("%s#%-3d %-6s %9.3g mm2 %s", i == selected ? "> " : "  ", i + 1,
                               optics::ghostLabel(g.ghost).c_str(), g.energyMm2, g.drawn ? "" : "culled"));
    }
    if (selected >= 0) {
        const flare::GhostPlanInfo& g = b.ranked[size_t(selected)];
        lines.push_back(format("ghost %s, rank %d of %zu%s", optics::ghostLabel(g.ghost).c_str(), selected + 1,
                               b.ranked.size(), b.isolate ? ", alone" : ""));
        lines.push_back(ghostSurfaces(flare.renderer.lens(), g.ghost));
        lines.push_back(format("energy %.3g mm2, peak %.3g, grid %d", g.energyMm2, g.peakDisplay, g.grid));
    }
    float width = 0.0f;
    for (const std::string& l : lines)
        width = std::max(width, overlay::OverlayBuilder::textSize(l, 2.0f).x);
    textBox(ov, float(extent.width) - width - 20.0f, 4.0f, lines, kWhite);
}

void drawHelp(overlay::OverlayBuilder& ov, VkExtent2D extent) {
    const std::vector<std::string>& lines = viewerHelpLines();
    const size_t rows = (lines.size() + 1) / 2;
    const float columnW = 470.0f, w = 2.0f * columnW + 24.0f, h = 50.0f + kLine * float(rows);
    const float hx = std::max(0.0f, float(extent.width) * 0.5f - w * 0.5f);
    const float hy = std::max(0.0f, float(extent.height) * 0.5f - h * 0.5f);
    ov.rect(hx, hy, w, h, glm::vec4(0.0f, 0.0f, 0.0f, 0.85f));
    ov.text(hx + 12.0f, hy + 10.0f, "flarelab viewer keys", kAccent, 2.0f);
    for (size_t i = 0; i < lines.size(); ++i)
        ov.text(hx + 12.0f + (i < rows ? 0.0f : columnW), hy + 40.0f + float(i % rows) * kLine, lines[i], kWhite, 2.0f);
}

} // namespace

void GhostBrowser::update(const flare::FlareStats& stats) {
    ranked = stats.ghosts;
    std::stable_sort(ranked.begin(), ranked.end(),
                     [](const flare::GhostPlanInfo& a, const flare::GhostPlanInfo& b) { return a.energyMm2 > b.energyMm2; });
}

int GhostBrowser::rankOf(const optics::Ghost& g) const {
    for (size_t i = 0; i < ranked.size(); ++i)
        if (ranked[i].ghost == g)
            return int(i);
    return -1;
}

void GhostBrowser::step(int delta) {
    if (ranked.empty())
        return;
    const int n = int(ranked.size());
    const int current = selected ? rankOf(*selected) : -1;
    const int next = current < 0 ? (delta > 0 ? 0 : n - 1) : ((current + delta) % n + n) % n;
    selected = ranked[size_t(next)].ghost;
}

void drawCrossSection(overlay::OverlayBuilder& ov, const render::FrameSettings& settings, const FlareHook& flare,
                      const std::optional<optics::Ghost>& ghost, VkExtent2D extent) {
    if (!flare.enabled)
        return;
    const float w = std::max(160.0f, 0.4f * float(extent.width)), h = std::max(90.0f, 0.34f * float(extent.height));
    overlay::PanelRect rect{float(extent.width) - w - 8.0f, float(extent.height) - h - 8.0f, w, h};
    overlay::LensPanelSettings s;
    s.lightDirectionLens = flare::lightDirectionLens(settings);
    s.ghost = ghost;
    s.aperture.blades = flare.renderer.config().aperture.blades;
    s.aperture.rotationDeg = flare.renderer.config().aperture.rotationDeg;
    const overlay::LensPanel panel = overlay::layoutLensPanel(flare.renderer.lens(), s, rect);
    const glm::dvec2 sun = flare::sunAnglesDeg(s.lightDirectionLens);
    const std::string title = (ghost ? "ghost " + optics::ghostLabel(*ghost) : std::string("direct path")) +
                              format("  sun %.1f, %.1f deg", sun.x, sun.y);
    overlay::drawLensPanel(ov, panel, title, ghost ? kGhostRay : kDirectRay);
}

void placeCompareLegend(render::CompareSettings& compare, VkExtent2D extent) {
    compare.legendW = std::min(300.0f, 0.5f * float(extent.width));
    compare.legendH = 14.0f;
    compare.legendX = 0.5f * (float(extent.width) - compare.legendW);
    compare.legendY = float(extent.height) - 44.0f;
}

void drawCompareLabels(overlay::OverlayBuilder& ov, const render::CompareSettings& c, VkExtent2D extent) {
    if (c.mode == render::CompareMode::Wipe) {
        const float x = float(c.wipeFraction * extent.width);
        ov.line({x, 0.0f}, {x, float(extent.height)}, 1.0f, glm::vec4(1.0f, 1.0f, 1.0f, 0.8f));
        ov.text(x - 80.0f, 30.0f, "frame", kWhite, 2.0f);
        ov.text(x + 8.0f, 30.0f, "reference", kWhite, 2.0f);
    } else if (c.mode == render::CompareMode::SideBySide) {
        ov.text(8.0f, 0.25f * float(extent.height) - 24.0f, "frame", kWhite, 2.0f);
        ov.text(0.5f * float(extent.width) + 8.0f, 0.25f * float(extent.height) - 24.0f, "reference", kWhite, 2.0f);
    } else if (c.mode == render::CompareMode::Difference) {
        // Labels under the shader's colour bar: 0 at its left, the scale at 1/1.1 of its width, white above.
        const float y = c.legendY + c.legendH + 3.0f;
        ov.rect(c.legendX - 40.0f, c.legendY - 26.0f, c.legendW + 80.0f, c.legendH + 50.0f, kDim);
        ov.text(c.legendX, c.legendY - 22.0f, "relative error |frame - ref| / ref", kWhite, 2.0f);
        for (int i = 0; i <= 2; ++i) {
            const double value = c.errorScale * i / 2.0;
            ov.text(c.legendX + float(i) / 2.0f * c.legendW / 1.1f - 8.0f, y, format("%g%%", 100.0 * value), kWhite, 2.0f);
        }
    }
}

// The colour legend of the current flare debug view (bottom left), in the colours the view's shader uses
// (shaders/flare_colormap.h). The overlay draws over the tone-mapped frame, so the bars show the same hues.
void drawViewLegend(overlay::OverlayBuilder& ov, flare::FlareView view, VkExtent2D extent) {
    if (view != flare::FlareView::Reldist && view != flare::FlareView::Area && view != flare::FlareView::Aperture)
        return;
    const float x = 12.0f, w = 390.0f, barH = 16.0f, y = float(extent.height) - 92.0f;
    ov.rect(x - 8.0f, y - 30.0f, 520.0f, 110.0f, kDim);
    constexpr int kSteps = 60;
    const float step = w / kSteps;
    auto bar = [&](auto colourAt) {
        for (int i = 0; i < kSteps; ++i)
            ov.rect(x + float(i) * step, y, step + 0.5f, barH, glm::vec4(colourAt((float(i) + 0.5f) / kSteps), 1.0f));
    };
    if (view == flare::FlareView::Reldist) {
        ov.text(x, y - 24.0f, "max relative radius r (of clear apertures)", kWhite, 2.0f);
        bar([](float t) { return gpu::flareReldistColour(t); });
        ov.text(x, y + barH + 4.0f, "0", kWhite, 2.0f);
        ov.text(x + w - 10.0f, y + barH + 4.0f, "1", kWhite, 2.0f);
        ov.rect(x, y + barH + 28.0f, 16.0f, 16.0f, glm::vec4(gpu::flareReldistColour(1.0f), 1.0f));
        ov.text(x + 22.0f, y + barH + 28.0f, "r >= 1: outside   black: missed", kWhite, 2.0f);
    } else if (view == flare::FlareView::Area) {
        ov.text(x, y - 24.0f, "irradiance scale (entrance / sensor area)", kWhite, 2.0f);
        bar([](float t) { return gpu::flareLogColourMap(t); });
        for (int d = -3; d <= 2; ++d)
            ov.text(x + w * float(d + 3) / 5.0f - (d == 2 ? 36.0f : 0.0f), y + barH + 4.0f, format("1e%d", d), kWhite, 2.0f);
        ov.text(x, y + barH + 28.0f, "dim: cut by an aperture; red: caustics", kWhite, 2.0f);
    } else {
        ov.text(x, y - 24.0f, "aperture coordinates at the stop", kWhite, 2.0f);
        bar([](float t) { return glm::vec3(t, 0.5f, 1.0f); });
        ov.text(x, y + barH + 4.0f, "red: x -1..1   green: y -1..1", kWhite, 2.0f);
        ov.text(x, y + barH + 28.0f, "blue: through the stop; dim: outside", kWhite, 2.0f);
    }
}

void buildViewerOverlay(overlay::OverlayBuilder& ov, const OverlayContent& content, const render::FrameSettings& settings,
                        const FlareHook& flare, const std::vector<gpu::GpuTimer::Scope>& timings, VkExtent2D extent) {
    ov.clear();
    if (content.compare && content.compare->mode != render::CompareMode::Off)
        drawCompareLabels(ov, *content.compare, extent);
    if (content.crossSection)
        drawCrossSection(ov, settings, flare, content.browser ? content.browser->selected : std::nullopt, extent);
    if (!content.panel) {
        if (content.help)
            drawHelp(ov, extent);
        return;
    }
    std::vector<std::string> lines;
    if (flare.enabled) {
        const glm::dvec2 sun = flare::sunAnglesDeg(flare::lightDirectionLens(settings));
        const flare::FlareConfig& cfg = flare.renderer.config();
        lines.push_back(format("%s  f %.1f mm  N %.2f", flare.renderer.lens().name.c_str(), flare.camera.eflMm,
                               flare.camera.workingFNumber));
        lines.push_back(format("sun %.1f, %.1f deg (visible %.0f%%)  view %s", sun.x, sun.y,
                               100.0 * flare.sunVisibility, flare::flareViewName(flare.view)));
        lines.push_back(format("blades %d  curvature %.2f  coating %+.0f nm", cfg.aperture.blades,
                               cfg.aperture.bladeCurvature, flare.renderer.lens().coatingThicknessOffsetNm));
        lines.push_back(format("grid %s  %d wavelengths  cull %g", cfg.fixedGrid ? std::to_string(cfg.fixedGrid).c_str() : "adaptive",
                               flare.renderer.wavelengthCount(), cfg.cullThreshold));
        if (content.browser)
            lines.push_back(format("ghosts %zu: %zu traced and drawn, %zu culled", content.browser->ranked.size(),
                                   size_t(std::count_if(content.browser->ranked.begin(), content.browser->ranked.end(),
                                                        [](const flare::GhostPlanInfo& g) { return g.drawn; })),
                                   size_t(std::count_if(content.browser->ranked.begin(), content.browser->ranked.end(),
                                                        [](const flare::GhostPlanInfo& g) { return !g.drawn; }))));
    }
    lines.push_back(format("EV100 %.1f  exposure %.3g", settings.ev100, settings.exposure));
    double total = 0.0, overlayMs = 0.0;
    std::vector<std::string> passLines{""};
    for (const gpu::GpuTimer::Scope& t : timings) {
        total += t.milliseconds;
        if (t.name == "overlay")
            overlayMs = t.milliseconds;
        const std::string pass = format("%s %.1f  ", t.name.c_str(), t.milliseconds);
        // Wrapped at 60 characters (about 480 pixels at scale 2).
        if (passLines.back().size() + pass.size() > 60)
            passLines.emplace_back();
        passLines.back() += pass;
    }
    if (content.frameWallMs > 0.0)
        lines.push_back(format("frame %.0f ms wall (%.1f frames/s)", content.frameWallMs, 1000.0 / content.frameWallMs));
    lines.push_back(format("GPU %.1f ms (overlay %.2f ms)", total, overlayMs));
    for (const std::string& l : passLines)
        if (!l.empty())
            lines.push_back(l);
    if (content.compare && content.compare->mode != render::CompareMode::Off)
        lines.push_back(std::string("reference: ") + render::compareModeName(content.compare->mode));
    if (!content.message.empty())
        lines.push_back(content.message);
    lines.push_back("H: help");
    const float boxH = textBox(ov, 4.0f, 4.0f, lines, kWhite);
    if (content.graph && content.graph->frames() > 0)
        content.graph->draw(ov, 4.0f, 4.0f + boxH + 6.0f, 240.0f, 64.0f);
    if (flare.enabled && content.browser && !content.browser->ranked.empty())
        drawBrowser(ov, *content.browser, flare, extent);
    if (flare.enabled)
        drawViewLegend(ov, flare.view, extent);

    if (!content.shaderError.empty()) {
        // The compiler's first lines, in red along the bottom: the old shaders keep running meanwhile.
        std::vector<std::string> errorLines{"shader reload failed (old shaders kept):"};
        std::string rest = content.shaderError;
        while (!rest.empty() && errorLines.size() < 6) {
            size_t nl = rest.find('\n');
            errorLines.push_back(rest.substr(0, nl));
            rest = nl == std::string::npos ? "" : rest.substr(nl + 1);
        }
        float ey = float(extent.height) - kLine * float(errorLines.size()) - 8.0f;
        ov.rect(0.0f, ey - 4.0f, float(extent.width), kLine * float(errorLines.size()) + 12.0f,
                glm::vec4(0.25f, 0.0f, 0.0f, 0.85f));
        for (const std::string& l : errorLines) {
            ov.text(8.0f, ey, l, glm::vec4(1.0f, 0.45f, 0.4f, 1.0f), 2.0f);
            ey += kLine;
        }
    }
    if (content.help)
        drawHelp(ov, extent);
}

} // namespace fl::app
