// `flarelab capture` (headless, a folder of frames) and `flarelab render` (headless, one file); `flarelab view`
// (the same frame in a window) is app/viewer.cpp.
#include "cli_checks.h"
#include "commands.h"
#include "frame_options.h"
#include "frame_session.h"
#include "capture_script.h"
#include "viewer.h"

#include "capture/image_io.h"
#include "overlay/overlay.h"
#include "core/error.h"
#include "core/paths.h"
#include "core/text_file.h"
#include "flare/flare_camera.h"
#include "flare/flare_composite.h"
#include "optics/lens_io.h"
#include "optics/paraxial.h"
#include "render/scene_setup.h"
#include "render/session.h"
#include "scene/exposure.h"

#include <algorithm>
#include <optional>
#include <chrono>
#include <cmath>
#include <map>
#include <cstdio>
#include <filesystem>

namespace fl::app {

void addFrameOptions(CLI::App* cmd, FrameOptions& o, bool withSize) {
    cmd->add_option("scene", o.scene, "glTF 2.0 scene (.gltf or .glb), or for capture a script (.json); default: the "
                                      "built-in demo scene")
        ->check(CLI::ExistingFile);
    if (withSize) {
        cmd->add_option("--width", o.width, "Frame width in pixels")->check(CLI::Range(16u, 16384u));
        cmd->add_option("--height", o.height, "Frame height in pixels")->check(CLI::Range(16u, 16384u));
    }
    cmd->add_option("--device", o.device, "Vulkan device: index or part of its name (see `flarelab devices`)");
    cmd->add_flag("--validate", o.validate, "Enable the Khronos validation layer (also FLARELAB_VALIDATE=1)");
    o.ev100Option = cmd->add_option("--exposure-ev100", o.ev100, "Camera exposure as EV100 (default: the scene's "
                                                                 "flarelab_ev100, else 15: sunny 16)")
        ->check(finiteNumber())
        ->check(CLI::Range(-10.0, 30.0));
    cmd->add_option("--shutter-s", o.shutterSeconds, "Shutter time in seconds: with --iso and --f-number (default "
                                                     "16) gives EV100 = log2(N^2 / t * 100 / ISO)")
        ->check(finiteNumber())
        ->check(CLI::Range(1e-6, 3600.0));
    cmd->add_option("--iso", o.iso, "Sensitivity (ISO) for the EV100 of --shutter-s")
        ->check(finiteNumber())
        ->check(CLI::Range(1.0, 1e6));
    cmd->add_option("--tonemap", o.tonemap, "Tone mapper: pbr-neutral (Khronos PBR Neutral), aces (Narkowicz "
                                            "ACES fit) or clamp")
        ->check(CLI::IsMember({"pbr-neutral", "aces", "clamp"}));
    cmd->add_option("--camera", o.camera, "Index of the scene's camera (default: its first)")
        ->check(CLI::Range(0, 1 << 20));
    cmd->add_option("--environment", o.environment, "Equirectangular environment map (.hdr or .exr) for ambient light")
        ->check(CLI::ExistingFile);
    cmd->add_option("--environment-nits", o.environmentNits, "Luminance in nits of one unit of the environment map")
        ->check(finiteNumber())
        ->check(CLI::PositiveNumber);
    cmd->add_option("--ambient", o.ambient, "Image-based ambient light: auto (on when the scene has a sun or an "
                                            "environment is given), on or off")
        ->check(CLI::IsMember({"auto", "on", "off"}));
    cmd->add_option("--falloff", o.falloff, "Point and spot distance falloff: physical 1/d^2 or a games-era clamped "
                                            "1/(d+e)^2")
        ->check(CLI::IsMember({"physical", "clamped"}));
    cmd->add_option("--falloff-epsilon", o.clampedEpsilonMeters, "e of the clamped falloff, in metres")
        ->check(finiteNumber())
        ->check(CLI::PositiveNumber);
    cmd->add_flag("--no-shadows", o.noShadows, "Turn off the sun's shadow map");
    cmd->add_option("--multiscatter", o.multiscatter, "GGX multiple-scattering energy compensation: on or off")
        ->check(CLI::IsMember({"on", "off"}));
    cmd->add_flag("--timings", o.timings, "Print GPU timings per pass (median of 5 frames after a warm-up)");
    cmd->add_flag("--profile", o.profile, "Submit every pass on its own and wait for it: wall-clock ms per pass "
                                          "(the honest split on lavapipe, whose timestamps do not wait for compute)");
    FlareOptions& f = o.flare;
    cmd->add_option("--lens", f.lens, "Lens file (.lens, .zmx, .dat, .csv): draw its ray-traced ghosts over the "
                                      "scene; the camera's field of view follows the lens")
        ->check(CLI::ExistingFile);
    cmd->add_option("--config", f.config, "Zemax configuration of the lens")->check(CLI::PositiveNumber);
    cmd->add_option("--sun-deg", f.sunDeg, "Sun angles X,Y in degrees from the optical axis (default: the scene's sun)");
    cmd->add_option("--grid", f.grid, "Fixed ray grid N x N per ghost (0: adaptive)")->check(CLI::Range(0, 256));
    cmd->add_option("--adaptive-grid", f.adaptiveGrid, "Grid per ghost from its deformation: on or off (off: 64)")
        ->check(CLI::IsMember({"on", "off"}));
    cmd->add_option("--wavelengths", f.wavelengths, "Wavelengths traced (0: 1 for a lens without dispersion data and "
                                                    "coatings, else 3)")
        ->check(CLI::Range(0, FL_FLARE_MAX_WAVELENGTHS));
    cmd->add_option("--view", f.view, "beauty, flare, reldist, area, aperture, grid or ghost:A,B");
    cmd->add_option("--aperture-blades", f.apertureBlades, "Aperture blades (0: circular, else 3..64)")
        ->check(CLI::Range(0, 64));
    cmd->add_option("--aperture-rotation", f.apertureRotationDeg, "Rotation of the first blade corner, degrees")
        ->check(finiteNumber());
    cmd->add_option("--aperture-rounding", f.apertureRounding, "Corner rounding 0 (sharp) .. 1")->check(finiteNumber());
    cmd->add_option("--aperture-curvature", f.apertureCurvature, "Blade bulge in stop radii (-0.5..0.5)")
        ->check(finiteNumber());
    cmd->add_option("--aperture-ripple", f.apertureRipple, "Sine ripple along each blade in stop radii (-0.2..0.2)")
        ->check(finiteNumber());
    cmd->add_option("--aperture-softness", f.apertureSoftness, "Soft aperture edge in stop radii (0..0.5)")
        ->check(finiteNumber());
    cmd->add_option("--aperture-image", f.apertureImage, "PNG replacing the procedural aperture (white = open)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--f-number", f.fNumber, "Open or close the stop to this f-number (0: the lens's own)")
        ->check(finiteNumber());
    cmd->add_option("--cull-threshold", f.cullThreshold, "Skip the dimmest ghosts whose peaks sum below this "
                                                         "(display white = 1; 0: off)")
        ->check(finiteNumber())
        ->check(CLI::Range(0.0, 1.0));
    cmd->add_option("--ghost-raster", f.ghostRaster, "How the ghosts' beauty is drawn: splat (compute, exact "
                                                     "coverage) or triangles (the rasteriser, the same image)")
        ->check(CLI::IsMember({"splat", "triangles"}));
    cmd->add_option("--ghost-sun-disc", f.ghostSunDisc, "Ghosts of the sun's disc (on: each ghost's image blurred by "
                                                       "the disc as that ghost images it) or of a point sun (off)")
        ->check(CLI::IsMember({"on", "off"}));
    cmd->add_option("--flare-quality", f.quality, "Ghost quality preset: draft, default or quality (docs/FLARE.md; "
                                                  "--wavelengths and --grid override its own)")
        ->check(CLI::IsMember({"draft", "default", "quality"}));
    cmd->add_flag("--flare-layers", f.layers, "EXR: also write the flare, reldist, area, aperture and grid views");
    cmd->add_flag("--flare-stats", f.stats, "Print the plan of every ghost (grid, energy, peak, culled)");
    cmd->add_option("--flare", f.parts, "Flare parts, comma separated: ghosts (ray-traced, the sun), starburst, "
                                        "screen (cheap ghosts of the other lights), anamorphic, diffraction (the whole "
                                        "frame convolved with the aperture's PSF); or auto");
    cmd->add_option("--coating-offset-nm", f.coatingOffsetNm, "Added to the thickness of every coating layer (nm)")
        ->check(finiteNumber())
        ->check(CLI::Range(-500.0, 500.0));
    cmd->add_option("--coatings", f.coatings, "Lens coatings: auto (the file's, else a typical multilayer on every "
                                              "glass-air surface), none (bare), single (quarter-wave MgF2) or multi")
        ->check(CLI::IsMember({"auto", "none", "single", "multi", "on", "off"}));
    cmd->add_option("--flare-resolution", f.resolutionDivisor,
                    "Draw the ghosts at 1/N of the frame size and upsample (1, 2, 4 or 8; default 4)")
        ->check(CLI::IsMember({1, 2, 4, 8}));
}

render::Tonemapper parseTonemapper(const std::string& name) {
    if (name == "aces")
        return render::Tonemapper::AcesFit;
    if (name == "clamp")
        return render::Tonemapper::Clamp;
    return render::Tonemapper::PbrNeutral;
}

void applyFrameOptions(const FrameOptions& o, const render::LoadedScene& loaded, render::FrameSettings& s) {
    const bool sceneHasSun = loaded.sun.present;
    double ev = o.ev100;
    const bool evGiven = o.ev100Option && o.ev100Option->count() > 0;
    if (!evGiven && (o.shutterSeconds > 0.0 || o.iso > 0.0)) {
        // The physical camera: the lens's f-number (the one the flare uses too), shutter and ISO.
        scene::PhysicalCamera camera;
        if (o.flare.fNumber > 0.0)
            camera.fNumber = float(o.flare.fNumber);
        if (o.shutterSeconds > 0.0)
            camera.shutterSeconds = float(o.shutterSeconds);
        if (o.iso > 0.0)
            camera.iso = float(o.iso);
        ev = scene::ev100FromCamera(camera);
    } else if (!evGiven && loaded.cpu.hasSuggestedEv100) {
        ev = loaded.cpu.suggestedEv100;
    }
    s.ev100 = ev;
    s.exposure = scene::exposureFromEv100(float(ev));
    s.tonemapper = parseTonemapper(o.tonemap);
    s.falloff = o.falloff == "clamped" ? render::Falloff::Clamped : render::Falloff::Physical;
    s.clampedEpsilonMeters = o.clampedEpsilonMeters;
    s.shadows = !o.noShadows;
    s.multiscatter = o.multiscatter == "on";
    s.ambient = o.ambient == "on" || (o.ambient == "auto" && (sceneHasSun || !o.environment.empty()));
    s.sky = sceneHasSun || o.scene.empty() || !o.environment.empty();
}

namespace {

void printTimings(const gpu::FrameLoop& loop) {
    for (const gpu::GpuTimer::Scope& s : loop.lastTimings())
        std::printf("  gpu %-10s %8.3f ms\n", s.name.c_str(), s.milliseconds);
}

// Medians per pass over a few frames after the first (warm-up) frame, for stable numbers; with --profile the
// passes are wall-clock times and their sum is set against the frame's own wall time.
void printMedianTimings(HeadlessFrame& frame, int frames, bool profile) {
    std::vector<std::string> order;
    std::map<std::string, std::vector<double>> samples;
    std::vector<double> wall, sums;
    for (int i = 0; i < frames; ++i) {
        const auto start = std::chrono::steady_clock::now();
        frame.draw();
        wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        double sum = 0.0;
        for (const gpu::GpuTimer::Scope& s : frame.session.frameLoop().lastTimings()) {
            if (!samples.count(s.name))
                order.push_back(s.name);
            samples[s.name].push_back(s.milliseconds);
            sum += s.milliseconds;
        }
        sums.push_back(sum);
    }
    auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v.empty() ? 0.0 : v[v.size() / 2];
    };
    std::printf("%s, median of %d frames:\n", profile ? "profile (wall clock per pass)" : "gpu timings", frames);
    for (const std::string& name : order)
        std::printf("  %s %-18s %9.3f ms\n", profile ? "wall" : "gpu", name.c_str(), median(samples[name]));
    if (profile)
        std::printf("  passes sum %.3f ms, frame wall %.3f ms (%.1f%%)\n", median(sums), median(wall),
                    100.0 * median(sums) / std::max(median(wall), 1e-9));
}

void runCapture(const FrameOptions& o, const ViewerExtras& extras) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(o.out, ec);
    if (!fs::is_directory(o.out))
        throwUserError(o.out, 0, "--out: cannot create this folder");
    auto start = std::chrono::steady_clock::now();
    CaptureExtras overlayAndCompare;
    overlayAndCompare.load(extras);
    HeadlessFrame frame(o);
    overlayAndCompare.attach(frame, extras);
    frame.draw();
    std::vector<float> hdr = frame.session.renderer().readbackHdr();
    std::vector<uint8_t> ldr = frame.session.presenter().readbackRgba8(frame.target);
    overlayAndCompare.detach(frame);
    checkFinite(hdr, o.out);
    std::string exrPath = (fs::path(o.out) / "frame_0000.exr").string();
    std::string pngPath = (fs::path(o.out) / "frame_0000.png").string();
    writeExr(exrPath, int(o.width), int(o.height), {{"", hdr.data()}},
             frameAttributes(o, frame.settings, frame.scene->name));
    writePng(pngPath, int(o.width), int(o.height), ldr);
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("wrote %s and %s (%ux%u, %.2f s)\n", exrPath.c_str(), pngPath.c_str(), o.width, o.height, seconds);
    if (o.timings)
        printTimings(frame.session.frameLoop());
    commandExitCode() = frame.finish();
}

void runRender(const FrameOptions& o, bool termLayers) {
    namespace fs = std::filesystem;
    std::string ext = fs::path(o.out).extension().string();
    if (ext != ".exr" && ext != ".png")
        throwUserError(o.out, 0, "--out must end in .exr or .png");
    HeadlessFrame frame(o);
    frame.draw();
    if (o.timings || o.profile)
        printMedianTimings(frame, 5, o.profile);
    std::vector<float> beauty = frame.session.renderer().readbackHdr();
    checkFinite(beauty, o.out);
    frame.flare.printSummary(frame.settings, o.flare.stats);
    if (ext == ".png") {
        writePng(o.out, int(o.width), int(o.height), frame.session.presenter().readbackRgba8(frame.target));
    } else {
        std::vector<std::pair<std::string, std::vector<float>>> layers;
        if (termLayers) {
            const std::pair<const char*, render::SceneLayer> terms[] = {
                {"direct_diffuse", render::SceneLayer::DirectDiffuse},
                {"direct_specular", render::SceneLayer::DirectSpecular},
                {"emission", render::SceneLayer::Emission},
                {"ambient", render::SceneLayer::Ambient}};
            for (const auto& [name, layer] : terms) {
                frame.settings.layer = layer;
                frame.draw();
                layers.emplace_back(name, frame.session.renderer().readbackHdr());
                checkFinite(layers.back().second, o.out);
            }
        }
        if (frame.flare.enabled && o.flare.layers) {
            const flare::FlareView keep = frame.flare.view;
            for (flare::FlareView v : {flare::FlareView::Flare, flare::FlareView::Reldist, flare::FlareView::Area,
                                       flare::FlareView::Aperture, flare::FlareView::Grid}) {
                frame.flare.view = v;
                frame.draw();
                layers.emplace_back(std::string("flare_") + flare::flareViewName(v),
                                    frame.session.renderer().readbackHdr());
                checkFinite(layers.back().second, o.out);
            }
            frame.flare.view = keep;
        }
        std::vector<ExrLayer> exrLayers{{"", beauty.data()}};
        for (const auto& [name, pixels] : layers)
            exrLayers.push_back({name, pixels.data()});
        writeExr(o.out, int(o.width), int(o.height), exrLayers, frameAttributes(o, frame.settings, frame.scene->name),
                 ExrPixelType::Float);
    }
    std::printf("wrote %s\n", o.out.c_str());
    commandExitCode() = frame.finish();
}

} // namespace

void registerFrameCommands(CLI::App& app) {
    static FrameOptions captureOptions;
    CLI::App* capture = app.add_subcommand("capture", "Render headless and write the frame as EXR and PNG");
    addFrameOptions(capture, captureOptions);
    capture->add_option("--out", captureOptions.out, "Output folder")->required();
    static ScriptRunOptions scriptRun;
    static ViewerExtras captureExtras;
    addViewerExtras(capture, captureExtras);
    capture->add_option("--frames", scriptRun.frames, "Capture scripts: render only frames A-B (e.g. 0-11)");
    capture->add_option("--part", scriptRun.part, "Capture scripts: render only part I of N (from 0) of those "
                                                  "frames, e.g. a render farm's array task (scripts/slurm_capture.sh)");
    capture->add_flag("--resume", scriptRun.resume, "Capture scripts: skip frames whose files are already there");
    capture->add_flag("--plan", scriptRun.plan, "Capture scripts: print the frame count, rate, file names and the "
                                                "frames this run would render (NAME=value lines), render nothing");
    capture->callback([] {
        if (std::filesystem::path(captureOptions.scene).extension() == ".json") {
            if (captureExtras.crossSection || !captureExtras.reference.empty())
                throwUserError("--cross-section and --reference: for one frame, not for capture scripts");
            runScriptCapture(captureOptions.scene, captureOptions, scriptRun);
        } else {
            if (!scriptRun.frames.empty() || !scriptRun.part.empty() || scriptRun.resume || scriptRun.plan)
                throwUserError("--frames, --part, --resume and --plan: for capture scripts (.json), not for one scene");
            runCapture(captureOptions, captureExtras);
        }
    });

    static FrameOptions renderOptions;
    static bool termLayers = false;
    CLI::App* render = app.add_subcommand("render", "Render one frame of a scene headless into one EXR or PNG");
    addFrameOptions(render, renderOptions);
    render->add_option("--out", renderOptions.out, "Output file (.exr: linear HDR; .png: tone mapped)")->required();
    render->add_flag("--layers", termLayers, "EXR: also write the direct_diffuse, direct_specular, emission and "
                                             "ambient terms as layers");
    render->callback([] { runRender(renderOptions, termLayers); });

    registerViewCommand(app);

}

} // namespace fl::app
