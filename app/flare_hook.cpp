#include "flare_hook.h"

#include "core/error.h"
#include "core/text_file.h"
#include "flare/flare_quality.h"
#include "frame_session.h"
#include "optics/coating.h"
#include "optics/ghosts.h"
#include "optics/lens_io.h"
#include "optics/paraxial.h"
#include "render/sun_visibility.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fl::app {

void FlareHook::init(const FrameOptions& o, render::Session& session, render::FrameSettings& settings) {
    const FlareOptions& f = o.flare;
    if (f.lens.empty())
        return;
    optics::Lens lens = optics::readLens(f.lens, {f.config});
    lens.coatingThicknessOffsetNm = f.coatingOffsetNm;
    optics::applyCoatingPolicy(lens, optics::parseCoatingPolicy(f.coatings));
    flare_family::FlareFamilySettings familySettings;
    familySettings.anamorphic = flare_family::defaultAnamorphic(lens);
    if (f.parts != "auto") {
        ghosts = familySettings.starburst = familySettings.screenGhosts = familySettings.anamorphic = false;
        size_t start = 0;
        while (start <= f.parts.size()) {
            size_t end = f.parts.find(',', start);
            std::string part = trim(f.parts.substr(start, end == std::string::npos ? std::string::npos : end - start));
            if (part == "ghosts")
                ghosts = true;
            else if (part == "starburst")
                familySettings.starburst = true;
            else if (part == "screen")
                familySettings.screenGhosts = true;
            else if (part == "anamorphic")
                familySettings.anamorphic = true;
            else if (part == "diffraction")
                familySettings.diffraction = true;
            else
                throwUserError("--flare: unknown part '" + part + "' (ghosts, starburst, screen, anamorphic, diffraction)");
            if (end == std::string::npos)
                break;
            start = end + 1;
        }
    }
    flare::FlareConfig config;
    config.wavelengths = f.wavelengths;
    config.fixedGrid = f.grid > 0 ? f.grid : (f.adaptiveGrid == "off" ? 64 : 0);
    config.cullThreshold = f.cullThreshold;
    config.splat = f.ghostRaster == "splat";
    sunDisc = f.ghostSunDisc == "on";
    config.fNumber = f.fNumber;
    config.aperture.blades = f.apertureBlades;
    config.aperture.rotationDeg = f.apertureRotationDeg;
    config.aperture.cornerRounding = f.apertureRounding;
    config.aperture.bladeCurvature = f.apertureCurvature;
    config.aperture.rippleAmplitude = f.apertureRipple;
    config.aperture.softness = f.apertureSoftness;
    config.aperture.imagePath = f.apertureImage;
    config.targetFormat = render::Renderer::kHdrFormat;
    const flare::FlareQuality quality = flare::parseFlareQuality(f.quality);
    std::string ghostText;
    // `--view starburst|screen|anamorphic`: that family part alone over black (parsed here, the ghosts'
    // views by the flare renderer).
    if (flare_family::parseFamilyView(f.view, familySettings.solo)) {
        view = flare::FlareView::Beauty;
    } else {
        try {
            view = flare::parseFlareView(f.view, ghostText);
        } catch (const UserError& e) {
            throwUserError(std::string(e.what()) + ", or one flare-family part: starburst, screen, anamorphic");
        }
    }
    if (familySettings.solo != flare_family::FamilyPart::All)
        familySettings.starburst = familySettings.screenGhosts = familySettings.anamorphic = true; // init picks
    renderer.init(session.context(), lens, flare::withFlareQuality(config, quality));
    if (progressive && quality != flare::FlareQuality::Draft && f.grid == 0)
        draft.init(session.context(), lens, flare::withFlareQuality(config, flare::FlareQuality::Draft));
    composite.init(session.context(), f.resolutionDivisor);
    familyOn = familySettings.starburst || familySettings.screenGhosts || familySettings.anamorphic ||
               familySettings.diffraction;
    if (familyOn) {
        familySettings.starburstSettings.aperture = config.aperture;
        family.init(session.context(), renderer.lens(), familySettings,
                    optics::analyseParaxial(renderer.lens()).entrancePupilDiameterMm);
        familyPass = flare_family::flareFamilyHdrPass(family, [this, &settings](const render::HdrPassInfo& info) {
            static const std::vector<scene::Light> none;
            return flare_family::flareFamilyFrame(withSunVisibility(settings), lights ? *lights : none, info.extent,
                                                  camera.frameWidthMm,
                                                  camera.frameHeightMm, camera.workingFNumber);
        });
    }
    if (view == flare::FlareView::Ghost) {
        const optics::Ghost g = optics::parseGhost(renderer.lens(), ghostText);
        const auto& list = renderer.upload().ghostList;
        solo = int(std::find(list.begin(), list.end(), g) - list.begin());
        std::printf("flare: ghost %s: reflections at surface %d then %d%s\n", optics::ghostLabel(g).c_str(), g.a + 1,
                    g.b + 1, optics::crossesStopThrice(renderer.lens(), g) ? " (crosses the stop thrice)" : "");
    }
    camera = flare::lensCamera(renderer.lens(), o.width, o.height);
    settings.camera.verticalFovDeg = float(camera.verticalFovDeg);
    if (!f.sunDeg.empty()) {
        double x = 0.0, y = 0.0;
        parseSunPair(f.sunDeg, x, y, true);
        settings.sun.directionToSunWorld = flare::sunWorldFromAngles(settings.camera, x, y);
    }
    enabled = true;
    lastLight_ = glm::dvec3(0.0);
    pass = [this, &settings](VkCommandBuffer cmd, const render::HdrPassInfo& info, gpu::GpuTimer& timer) {
        recordGhosts(cmd, info, timer, settings);
    };
    attach(session);
}

render::FrameSettings FlareHook::withSunVisibility(const render::FrameSettings& settings) {
    const VisibilityKey key{occluders, settings.camera.positionWorld, settings.sun.directionToSunWorld,
                            settings.sun.angularDiameterDeg};
    if (!(key == visibilityKey_)) {
        sunVisibility = occluders ? render::sunVisibleFraction(*occluders, key.camera, key.sun, key.diameterDeg) : 1.0;
        visibilityKey_ = key;
    }
    render::FrameSettings s = settings;
    s.sun.visibleFraction = sunVisibility;
    return s;
}

void FlareHook::recordGhosts(VkCommandBuffer cmd, const render::HdrPassInfo& info, gpu::GpuTimer& timer,
                             const render::FrameSettings& settings) {
    flare::FlareFrameInput in = flare::flareFrameInput(camera, withSunVisibility(settings));
    in.view = view;
    in.soloGhost = solo;
    if (!sunDisc) in.sunDiameterDeg = 0.0;
    in.clearTarget = view != flare::FlareView::Beauty;
    // Progressive: the draft while the sun turns in lens space and for kStillSeconds after.
    const auto now = std::chrono::steady_clock::now();
    if (in.lightDirection != lastLight_) {
        if (lastLight_ != glm::dvec3(0.0))
            lastMove_ = now;
        lastLight_ = in.lightDirection;
    }
    const bool moving = std::chrono::duration<double>(now - lastMove_).count() < kStillSeconds;
    composite.record(cmd, info, draft.initialised() && moving ? draft : renderer, in, timer);
}

void FlareHook::attach(render::Session& session) const {
    if (!enabled)
        return;
    std::vector<render::HdrPass> passes;
    const bool familySolo = familyOn && family.settings.solo != flare_family::FamilyPart::All;
    if ((ghosts || view != flare::FlareView::Beauty) && !familySolo)
        passes.push_back(pass);
    if (familyOn && view == flare::FlareView::Beauty)
        passes.push_back(familyPass);
    session.renderer().setHdrPasses(passes);
}

void FlareHook::printSummary(const render::FrameSettings& settings, bool perGhost) const {
    if (!enabled)
        return;
    const flare::FlareStats st = renderer.readStats();
    const glm::dvec3 light = flare::lightDirectionLens(settings);
    const glm::dvec2 sun = flare::sunAnglesDeg(light);
    std::printf("flare: %s, EFL %.2f mm, N %.2f, vfov %.2f deg, sun %.2f,%.2f deg, %d wavelength(s)\n",
                renderer.lens().name.c_str(), camera.eflMm, camera.workingFNumber, camera.verticalFovDeg, sun.x, sun.y,
                renderer.wavelengthCount());
    std::printf("flare: sun disc %.4f visible (%d rays over its %.2f deg; ghosts, starburst and sprites scaled "
                "alike)\n", sunVisibility, render::kSunVisibilityRays, settings.sun.angularDiameterDeg);
    std::printf("flare: %zu ghosts, %u traced and drawn, %u culled (cut %.3g, culled peaks sum %.3g), %u "
                "vertices, %u grids lowered, %u fold vertices, %u ghosts on one path for every wavelength, %u grids "
                "raised at the cuts\n",
                st.ghosts.size(), st.drawn, st.culled, st.cutLevel, st.culledPeakSum, st.vertices, st.lowered, st.folds,
                st.sharedPaths, st.raisedAtCuts);
    if (!(light.z > flare::kFlareMinLightCosine))
        std::printf("flare: the sun is %.2f deg off the optical axis, %s: no ghosts drawn\n",
                    std::acos(std::clamp(light.z, -1.0, 1.0)) * 180.0 / 3.14159265358979323846,
                    light.z <= 0.0 ? "behind the camera" : "grazing the lens (past 88.85 deg)");
    printReuse();
    if (familyOn && family.settings.starburst)
        std::printf("flare: starburst spectrum once per aperture: FFT %.1f ms, spectrum + filter %.1f ms (wall)\n",
                    family.starburst.fftMs(), family.starburst.spectrumFilterMs());
    if (!perGhost)
        return;
    std::printf("%8s %5s %6s %12s %12s %10s %8s %6s %13s %9s %5s %9s %8s\n", "ghost", "grid", "drawn", "energy_mm2",
                "peak_display", "variation", "folds", "level", "dispersion_px", "cell_disp", "paths", "base_grid",
                "cut_loss");
    for (const flare::GhostPlanInfo& g : st.ghosts)
        std::printf("%8s %5d %6s %12.4g %12.4g %10.3f %8u %6u %13.3f %9.4f %5d %9d %8.4f\n",
                    optics::ghostLabel(g.ghost).c_str(), g.grid, g.drawn ? "yes" : "no", g.energyMm2, g.peakDisplay,
                    g.variation, g.folds, g.splatLevel, g.dispersionPx, g.cellDispersion,
                    g.sharedPath ? 1 : renderer.wavelengthCount(), g.gridBeforeCuts, g.cutLoss);
}

void FlareHook::printReuse() const {
    if (!enabled)
        return;
    auto line = [](const char* what, const flare::FlareStats& s) {
        std::printf("flare: %s: %llu frames, %llu plans made (%llu with a pilot round), %llu traces, %llu frames "
                    "re-traced nothing\n",
                    what, (unsigned long long)s.frames, (unsigned long long)s.plansMade, (unsigned long long)s.pilots,
                    (unsigned long long)s.traces, (unsigned long long)s.resolvesOnly);
    };
    line("reuse", renderer.reuseStats());
    if (draft.initialised())
        line("reuse (draft, while moving)", draft.reuseStats());
}

void FlareHook::destroy() {
    if (familyOn)
        family.destroy();
    familyOn = false;
    composite.destroy();
    draft.destroy();
    renderer.destroy();
    enabled = false;
    solo = -1;
}

} // namespace fl::app
