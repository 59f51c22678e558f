#pragma once
// What the frame commands share: a headless session with the scene and the lens flare of FrameOptions
// loaded, drawn and torn down in order (capture, render, capture scripts, the benchmark).

#include "frame_options.h"

#include "flare/flare_camera.h"
#include "flare/flare_composite.h"
#include "flare/flare_renderer.h"
#include "flare_family/flare_family.h"
#include "core/text_file.h"
#include "core/error.h"
#include "optics/coating.h"
#include "optics/paraxial.h"
#include "optics/ghosts.h"
#include "optics/lens_io.h"
#include "render/scene_setup.h"
#include "render/session.h"
#include "render/sun_visibility.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

namespace fl::app {

render::SessionOptions sessionOptions(const FrameOptions& o, bool window);
// Shuts the session down; kExitValidation when the validation layer spoke.
int finish(render::Session& session);
std::map<std::string, std::string> frameAttributes(const FrameOptions& o, const render::FrameSettings& s,
                                                   const std::string& scene);
void parseSunPair(const std::string& text, double& x, double& y);
// Throws when a frame holds NaN or Inf (nothing is written then).
void checkFinite(const std::vector<float>& pixels, const std::string& what);

// The lens flare of a frame: reads the lens, fits the camera to it, and draws its ghosts as an HDR pass.
struct FlareHook {
    flare::FlareRenderer renderer;
    flare::FlareComposite composite;
    flare::LensCamera camera;
    flare::FlareView view = flare::FlareView::Beauty;
    int solo = -1;
    bool enabled = false;
    const scene::Scene* occluders = nullptr; // the scene's geometry hides the sun (nullptr: never hidden)
    const std::vector<scene::Light>* lights = nullptr; // the scene's lights, for the cheap flares
    flare_family::FlareFamily family;
    bool ghosts = true, familyOn = false;
    render::HdrPass familyPass;
    double sunVisibility = 1.0;              // of the last frame

    void init(const FrameOptions& o, render::Session& session, render::FrameSettings& settings) {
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
                else
                    throwUserError("--flare: unknown part '" + part + "' (ghosts, starburst, screen, anamorphic)");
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
        config.fNumber = f.fNumber;
        config.aperture.blades = f.apertureBlades;
        config.aperture.rotationDeg = f.apertureRotationDeg;
        config.aperture.cornerRounding = f.apertureRounding;
        config.aperture.bladeCurvature = f.apertureCurvature;
        config.aperture.rippleAmplitude = f.apertureRipple;
        config.aperture.softness = f.apertureSoftness;
        config.aperture.imagePath = f.apertureImage;
        config.targetFormat = render::Renderer::kHdrFormat;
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
        renderer.init(session.context(), lens, config);
        composite.init(session.context(), f.resolutionDivisor);
        familyOn = familySettings.starburst || familySettings.screenGhosts || familySettings.anamorphic;
        if (familyOn) {
            familySettings.starburstSettings.aperture = config.aperture;
            family.init(session.context(), renderer.lens(), familySettings,
                        optics::analyseParaxial(renderer.lens()).entrancePupilDiameterMm);
            familyPass = flare_family::flareFamilyHdrPass(family, [this, &settings](const render::HdrPassInfo& info) {
                static const std::vector<scene::Light> none;
                return flare_family::flareFamilyFrame(settings, lights ? *lights : none, info.extent,
                                                      camera.frameWidthMm, camera.frameHeightMm,
                                                      camera.workingFNumber);
            });
        }
        if (view == flare::FlareView::Ghost) {
            const optics::Ghost g = optics::parseGhost(renderer.lens(), ghostText);
            const auto& list = renderer.upload().ghostList;
            solo = int(std::find(list.begin(), list.end(), g) - list.begin());
            std::printf("flare: ghost %s: reflections at surface %d then %d%s\n", optics::ghostLabel(g).c_str(),
                        g.a + 1, g.b + 1, optics::crossesStopThrice(renderer.lens(), g) ? " (crosses the stop thrice)" : "");
        }
        camera = flare::lensCamera(renderer.lens(), o.width, o.height);
        settings.camera.verticalFovDeg = float(camera.verticalFovDeg);
        if (!f.sunDeg.empty()) {
            double x = 0.0, y = 0.0;
            parseSunPair(f.sunDeg, x, y);
            settings.sun.directionToSunWorld = flare::sunWorldFromAngles(settings.camera, x, y);
        }
        enabled = true;
        pass = [this, &settings](VkCommandBuffer cmd, const render::HdrPassInfo& info, gpu::GpuTimer& timer) {
            flare::FlareFrameInput in = flare::flareFrameInput(camera, settings);
            sunVisibility = occluders ? render::sunVisibleFraction(*occluders, settings.camera.positionWorld,
                                                                   settings.sun.directionToSunWorld,
                                                                   settings.sun.angularDiameterDeg)
                                      : 1.0;
            in.sunScale *= sunVisibility;
            in.view = view;
            in.soloGhost = solo;
            in.clearTarget = view != flare::FlareView::Beauty;
            composite.record(cmd, info, renderer, in, timer);
        };
        attach(session);
    }
    render::HdrPass pass;
    // The flare on or off for the next frames (the "scene" layer of a capture is drawn detached).
    void attach(render::Session& session) const {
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
    static void detach(render::Session& session) { session.renderer().setHdrPasses({}); }
    void printSummary(const render::FrameSettings& settings, bool perGhost) const {
        if (!enabled)
            return;
        const flare::FlareStats st = renderer.readStats();
        const glm::dvec2 sun = flare::sunAnglesDeg(flare::lightDirectionLens(settings));
        std::printf("flare: %s, EFL %.2f mm, N %.2f, vfov %.2f deg, sun %.2f,%.2f deg, %d wavelength(s)\n",
                    renderer.lens().name.c_str(), camera.eflMm, camera.workingFNumber, camera.verticalFovDeg, sun.x,
                    sun.y, renderer.wavelengthCount());
        std::printf("flare: %zu ghosts, %u traced and drawn, %u culled (cut %.3g, culled peaks sum %.3g), %u "
                    "vertices, %u grids lowered, %u fold vertices\n",
                    st.ghosts.size(), st.drawn, st.culled, st.cutLevel, st.culledPeakSum, st.vertices, st.lowered,
                    st.folds);
        if (familyOn && family.settings.starburst)
            std::printf("flare: starburst spectrum once per aperture: FFT %.1f ms, spectrum + filter %.1f ms (wall)\n",
                        family.starburst.fftMs(), family.starburst.spectrumFilterMs());
        if (!perGhost)
            return;
        std::printf("%8s %5s %6s %12s %12s %10s %8s\n", "ghost", "grid", "drawn", "energy_mm2", "peak_display",
                    "variation", "folds");
        for (const flare::GhostPlanInfo& g : st.ghosts)
            std::printf("%8s %5d %6s %12.4g %12.4g %10.3f %8u\n", optics::ghostLabel(g.ghost).c_str(), g.grid,
                        g.drawn ? "yes" : "no", g.energyMm2, g.peakDisplay, g.variation, g.folds);
    }
    void destroy() {
        if (familyOn)
            family.destroy();
        familyOn = false;
        composite.destroy();
        renderer.destroy();
        enabled = false;
        solo = -1;
    }
};

// A headless session with the scene of `o` loaded and settings ready.
struct HeadlessFrame {
    render::Session session;
    std::unique_ptr<render::LoadedScene> scene;
    render::FrameSettings settings;
    gpu::PresentTarget target;
    FlareHook flare;

    explicit HeadlessFrame(const FrameOptions& o) {
        session.init(sessionOptions(o, false));
        render::SceneSetupOptions so;
        so.scenePath = o.scene;
        so.cameraIndex = o.camera;
        so.environmentPath = o.environment;
        so.environmentNits = o.environmentNits;
        scene = render::setUpScene(session.context(), session.renderer(), so, settings);
        applyFrameOptions(o, *scene, settings);
        flare.occluders = &scene->cpu;
        flare.lights = scene->gpu ? &scene->gpu->lights : nullptr;
        flare.init(o, session, settings);
    }
    void draw() {
        session.frameLoop().runFrame(
            [&](VkCommandBuffer cmd, const gpu::PresentTarget& t, gpu::GpuTimer& timer) {
                session.renderer().record(cmd, t, timer, settings);
            },
            &target);
        session.frameLoop().waitIdle();
    }
    int finish() {
        session.frameLoop().waitIdle();
        flare.destroy();
        render::tearDownScene(session.context(), session.renderer(), *scene);
        return app::finish(session);
    }
};


} // namespace fl::app
