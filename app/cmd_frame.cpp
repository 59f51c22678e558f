// `flarelab capture` (headless, a folder of frames), `flarelab render` (headless, one file) and
// `flarelab view` (window): the same frame through two presenters.
#include "cli_checks.h"
#include "commands.h"
#include "frame_options.h"
#include "frame_session.h"
#include "capture_script.h"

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

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <optional>
#include <chrono>
#include <cmath>
#include <map>
#include <cstdio>
#include <filesystem>

namespace fl::app {

void addFrameOptions(CLI::App* cmd, FrameOptions& o) {
    cmd->add_option("scene", o.scene, "glTF 2.0 scene (.gltf or .glb), or for capture a script (.json); default: the "
                                      "built-in demo scene")
        ->check(CLI::ExistingFile);
    cmd->add_option("--width", o.width, "Frame width in pixels")->check(CLI::Range(16u, 16384u));
    cmd->add_option("--height", o.height, "Frame height in pixels")->check(CLI::Range(16u, 16384u));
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
    cmd->add_option("--falloff", o.falloff, "Point and spot distance falloff: physical 1/d^2 or the blog's clamped "
                                            "1/(d+e)^2")
        ->check(CLI::IsMember({"physical", "clamped"}));
    cmd->add_option("--falloff-epsilon", o.clampedEpsilonMeters, "e of the clamped falloff, in metres")
        ->check(finiteNumber())
        ->check(CLI::PositiveNumber);
    cmd->add_flag("--no-shadows", o.noShadows, "Turn off the sun's shadow map");
    cmd->add_option("--multiscatter", o.multiscatter, "GGX multiple-scattering energy compensation: on or off")
        ->check(CLI::IsMember({"on", "off"}));
    cmd->add_flag("--timings", o.timings, "Print GPU timings per pass (median of 5 frames after a warm-up)");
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
    cmd->add_flag("--flare-layers", f.layers, "EXR: also write the flare, reldist, area, aperture and grid views");
    cmd->add_flag("--flare-stats", f.stats, "Print the plan of every ghost (grid, energy, peak, culled)");
    cmd->add_option("--flare", f.parts, "Flare parts, comma separated: ghosts (ray-traced, the sun), starburst, "
                                        "screen (cheap ghosts of the other lights), anamorphic; or auto");
    cmd->add_option("--coating-offset-nm", f.coatingOffsetNm, "Added to the thickness of every coating layer (nm)")
        ->check(finiteNumber())
        ->check(CLI::Range(-500.0, 500.0));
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

// Medians per pass over a few frames after the first (warm-up) frame, for stable numbers.
void printMedianTimings(HeadlessFrame& frame, int frames) {
    std::vector<std::string> order;
    std::map<std::string, std::vector<double>> samples;
    for (int i = 0; i < frames; ++i) {
        frame.draw();
        for (const gpu::GpuTimer::Scope& s : frame.session.frameLoop().lastTimings()) {
            if (!samples.count(s.name))
                order.push_back(s.name);
            samples[s.name].push_back(s.milliseconds);
        }
    }
    std::printf("gpu timings, median of %d frames:\n", frames);
    for (const std::string& name : order) {
        std::vector<double>& v = samples[name];
        std::sort(v.begin(), v.end());
        std::printf("  gpu %-14s %9.3f ms\n", name.c_str(), v[v.size() / 2]);
    }
}

void runCapture(const FrameOptions& o) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(o.out, ec);
    if (!fs::is_directory(o.out))
        throwUserError(o.out, 0, "--out: cannot create this folder");
    auto start = std::chrono::steady_clock::now();
    HeadlessFrame frame(o);
    frame.draw();
    std::vector<float> hdr = frame.session.renderer().readbackHdr();
    std::vector<uint8_t> ldr = frame.session.presenter().readbackRgba8(frame.target);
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
    if (o.timings)
        printMedianTimings(frame, 5);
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

struct ViewState {
    bool reloadRequested = false;
    bool screenshotRequested = false;
    bool help = false;
    bool overlay = true;
    bool nextLens = false;
    std::string shaderError; // the last failed shader reload, shown in the overlay until a reload works
    std::vector<std::pair<int, int>> pending; // key presses (key, mods) since the last frame
};

// Keys of the viewer (also the help panel's text).
const char* kViewerHelp[] = {
    "H / F1   this help",        "O        overlay on/off",
    "V        next debug view",  "N        next ghost alone (B: all ghosts)",
    "arrows   move the sun",     "+ / -    exposure +-0.5 EV",
    "T        next tone mapper", "L        next lens of lenses/",
    "R        reload shaders",
    "P        screenshot (PNG)", "Esc      quit",
};

int keyFromName(const std::string& name) {
    static const std::map<std::string, int> names = {
        {"V", GLFW_KEY_V},         {"N", GLFW_KEY_N},     {"B", GLFW_KEY_B},         {"H", GLFW_KEY_H},
        {"O", GLFW_KEY_O},         {"T", GLFW_KEY_T},     {"R", GLFW_KEY_R},         {"P", GLFW_KEY_P},
        {"Left", GLFW_KEY_LEFT},   {"Right", GLFW_KEY_RIGHT}, {"Up", GLFW_KEY_UP},   {"Down", GLFW_KEY_DOWN},
        {"L", GLFW_KEY_L}, {"Plus", GLFW_KEY_EQUAL},  {"Minus", GLFW_KEY_MINUS}, {"F1", GLFW_KEY_F1},   {"Escape", GLFW_KEY_ESCAPE}};
    auto it = names.find(name);
    if (it == names.end())
        throwUserError("--keys: unknown key '" + name + "' (V N B H O T R P Left Right Up Down Plus Minus F1 Escape)");
    return it->second;
}

void buildViewerOverlay(overlay::OverlayBuilder& ov, const ViewState& st, const render::FrameSettings& settings,
                        const FlareHook& flare, const std::vector<gpu::GpuTimer::Scope>& timings, VkExtent2D extent) {
    ov.clear();
    if (!st.overlay)
        return;
    const glm::vec4 white(1.0f), dim(0.0f, 0.0f, 0.0f, 0.6f), accent(1.0f, 0.8f, 0.3f, 1.0f);
    std::vector<std::string> lines;
    char line[256];
    if (flare.enabled) {
        glm::dvec2 sun = flare::sunAnglesDeg(flare::lightDirectionLens(settings));
        std::snprintf(line, sizeof(line), "%s  f %.1f mm  N %.2f", flare.renderer.lens().name.c_str(), flare.camera.eflMm,
                      flare.camera.workingFNumber);
        lines.push_back(line);
        std::snprintf(line, sizeof(line), "sun %.1f, %.1f deg (visible %.0f%%)  view %s%s", sun.x, sun.y,
                      100.0 * flare.sunVisibility, flare::flareViewName(flare.view),
                      flare.solo >= 0 ? (" ghost " + optics::ghostLabel(flare.renderer.upload().ghostList[size_t(flare.solo)])).c_str() : "");
        lines.push_back(line);
    }
    std::snprintf(line, sizeof(line), "EV100 %.1f  exposure %.3g", settings.ev100, settings.exposure);
    lines.push_back(line);
    double total = 0.0;
    std::string passes;
    for (const gpu::GpuTimer::Scope& t : timings) {
        total += t.milliseconds;
        char p[96];
        std::snprintf(p, sizeof(p), "%s %.1f  ", t.name.c_str(), t.milliseconds);
        passes += p;
    }
    std::snprintf(line, sizeof(line), "GPU %.1f ms", total);
    lines.push_back(line);
    if (!passes.empty())
        lines.push_back(passes);
    lines.push_back("H: help");
    float y = 8.0f, width = 0.0f;
    for (const std::string& l : lines)
        width = std::max(width, overlay::OverlayBuilder::textSize(l, 2.0f).x);
    ov.rect(4.0f, 4.0f, width + 12.0f, float(lines.size()) * 22.0f + 8.0f, dim);
    for (const std::string& l : lines) {
        ov.text(10.0f, y, l, white, 2.0f);
        y += 22.0f;
    }
    if (!st.shaderError.empty()) {
        // The compiler's first lines, in red along the bottom: the old shaders keep running meanwhile.
        std::vector<std::string> errorLines{"shader reload failed (old shaders kept):"};
        std::string rest = st.shaderError;
        while (!rest.empty() && errorLines.size() < 6) {
            size_t nl = rest.find('\n');
            errorLines.push_back(rest.substr(0, nl));
            rest = nl == std::string::npos ? "" : rest.substr(nl + 1);
        }
        float ey = float(extent.height) - 22.0f * float(errorLines.size()) - 8.0f;
        ov.rect(0.0f, ey - 4.0f, float(extent.width), 22.0f * float(errorLines.size()) + 12.0f,
                glm::vec4(0.25f, 0.0f, 0.0f, 0.85f));
        for (const std::string& l : errorLines) {
            ov.text(8.0f, ey, l, glm::vec4(1.0f, 0.45f, 0.4f, 1.0f), 2.0f);
            ey += 22.0f;
        }
    }
    if (st.help) {
        const float h = 50.0f + 22.0f * float(std::size(kViewerHelp));
        float hx = float(extent.width) * 0.5f - 230.0f, hy = float(extent.height) * 0.5f - h * 0.5f;
        ov.rect(hx, hy, 460.0f, h, glm::vec4(0.0f, 0.0f, 0.0f, 0.8f));
        ov.text(hx + 12.0f, hy + 10.0f, "flarelab viewer keys", accent, 2.0f);
        for (size_t i = 0; i < std::size(kViewerHelp); ++i)
            ov.text(hx + 12.0f, hy + 40.0f + float(i) * 22.0f, kViewerHelp[i], white, 2.0f);
    }
}

// Applies one key press to the viewer's state.
void handleKey(int key, int mods, ViewState& st, render::Session& session, render::FrameSettings& settings,
               FlareHook& flare, render::LoadedScene& scene) {
    switch (key) {
    case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(session.window(), GLFW_TRUE); break;
    case GLFW_KEY_R: st.reloadRequested = true; break;
    case GLFW_KEY_P: st.screenshotRequested = true; break;
    case GLFW_KEY_H:
    case GLFW_KEY_F1: st.help = !st.help; break;
    case GLFW_KEY_O: st.overlay = !st.overlay; break;
    case GLFW_KEY_L: st.nextLens = true; break;
    case GLFW_KEY_T:
        settings.tonemapper = render::Tonemapper((int(settings.tonemapper) + 1) % 3);
        break;
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD:
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT: {
        settings.ev100 += (key == GLFW_KEY_MINUS || key == GLFW_KEY_KP_SUBTRACT) ? 0.5 : -0.5; // brighter on +
        settings.exposure = scene::exposureFromEv100(float(settings.ev100));
        break;
    }
    case GLFW_KEY_V:
        if (flare.enabled) {
            static const flare::FlareView order[] = {flare::FlareView::Beauty, flare::FlareView::Flare,
                                                     flare::FlareView::Reldist, flare::FlareView::Area,
                                                     flare::FlareView::Aperture, flare::FlareView::Grid};
            size_t i = 0;
            while (i < std::size(order) && order[i] != flare.view)
                ++i;
            flare.view = order[(i + 1) % std::size(order)];
            flare.attach(session);
        }
        break;
    case GLFW_KEY_N:
    case GLFW_KEY_B:
        if (flare.enabled) {
            const int count = int(flare.renderer.upload().ghostList.size());
            flare.solo = key == GLFW_KEY_B ? -1 : (flare.solo + 1) % std::max(count, 1);
            flare.view = flare.solo >= 0 ? flare::FlareView::Ghost : flare::FlareView::Beauty;
            flare.attach(session);
        }
        break;
    case GLFW_KEY_LEFT:
    case GLFW_KEY_RIGHT:
    case GLFW_KEY_UP:
    case GLFW_KEY_DOWN: {
        // Turn the sun about the camera's up or right axis by 1 degree (5 with Shift).
        const double step = glm::radians((mods & GLFW_MOD_SHIFT) ? 5.0 : 1.0);
        glm::dvec3 forward = glm::normalize(glm::dvec3(settings.camera.targetWorld - settings.camera.positionWorld));
        glm::dvec3 up(settings.camera.upWorld);
        glm::dvec3 right = glm::normalize(glm::cross(forward, up));
        glm::dvec3 axis = (key == GLFW_KEY_LEFT || key == GLFW_KEY_RIGHT) ? glm::cross(right, forward) : right;
        double angle = (key == GLFW_KEY_LEFT || key == GLFW_KEY_DOWN) ? step : -step;
        if (key == GLFW_KEY_UP || key == GLFW_KEY_DOWN)
            angle = -angle;
        glm::dvec3 d(settings.sun.directionToSunWorld);
        d = d * std::cos(angle) + glm::cross(axis, d) * std::sin(angle) + axis * glm::dot(axis, d) * (1 - std::cos(angle));
        settings.sun.directionToSunWorld = glm::vec3(glm::normalize(d));
        if (scene.gpu && settings.sunLight >= 0)
            scene.gpu->lights[size_t(settings.sunLight)].directionWorld = -settings.sun.directionToSunWorld;
        break;
    }
    default: break;
    }
}

void runView(const FrameOptions& options, uint32_t maxFrames, bool noVsync, const std::string& screenshot,
             const std::string& keys, bool noOverlay, const std::string& scriptPath) {
    // A capture script previewed in the window: its scene, lens and size, its frames in a loop.
    std::optional<CaptureScript> script;
    if (!scriptPath.empty())
        script = loadCaptureScript(scriptPath);
    FrameOptions o = script ? optionsFor(*script, options) : options;
    std::vector<int> scriptedKeys;
    for (size_t start = 0; !keys.empty() && start <= keys.size();) {
        size_t end = keys.find(',', start);
        scriptedKeys.push_back(keyFromName(trim(keys.substr(start, end == std::string::npos ? std::string::npos : end - start))));
        if (end == std::string::npos)
            break;
        start = end + 1;
    }
    render::SessionOptions so = sessionOptions(o, true);
    so.vsync = !noVsync;
    render::Session session;
    session.init(so);
    render::FrameSettings settings;
    render::SceneSetupOptions setup;
    setup.scenePath = o.scene;
    setup.cameraIndex = o.camera;
    setup.environmentPath = o.environment;
    setup.environmentNits = o.environmentNits;
    std::unique_ptr<render::LoadedScene> scene =
        render::setUpScene(session.context(), session.renderer(), setup, settings);
    applyFrameOptions(o, *scene, settings);
    if (script && script->ev100) {
        settings.ev100 = *script->ev100;
        settings.exposure = scene::exposureFromEv100(float(settings.ev100));
    }
    const render::Camera sceneCamera = settings.camera;
    FlareHook flareHook;
    flareHook.occluders = &scene->cpu;
    flareHook.lights = scene->gpu ? &scene->gpu->lights : nullptr;
    flareHook.init(o, session, settings);
    FrameOptions lensOptions = o; // the viewer's current lens (L cycles it)
    std::error_code lensError;
    auto lensTime = lensOptions.flare.lens.empty() ? std::filesystem::file_time_type{}
                                                   : std::filesystem::last_write_time(lensOptions.flare.lens, lensError);

    ViewState state;
    state.overlay = !noOverlay;
    glfwSetWindowUserPointer(session.window(), &state);
    glfwSetKeyCallback(session.window(), [](GLFWwindow* w, int key, int, int action, int mods) {
        auto* st = static_cast<ViewState*>(glfwGetWindowUserPointer(w));
        if (action == GLFW_PRESS || action == GLFW_REPEAT)
            st->pending.push_back({key, mods});
    });
    overlay::OverlayBuilder overlayBuilder;
    session.renderer().setOverlay(&overlayBuilder);

    uint32_t frames = 0;
    gpu::PresentTarget last;
    bool haveLast = false;
    while (session.presenter().pollEvents()) {
        // Simulated key presses (--keys): one a frame from the second frame on, as a user would type them.
        if (frames >= 1 && !scriptedKeys.empty() && frames - 1 < scriptedKeys.size())
            state.pending.push_back({scriptedKeys[frames - 1], 0});
        if (script)
            applyScriptFrame(evaluateFrame(*script, int(frames % uint32_t(script->frameCount))), sceneCamera, lensOptions,
                             session, settings, flareHook, *scene);
        for (const auto& [key, mods] : state.pending)
            handleKey(key, mods, state, session, settings, flareHook, *scene);
        state.pending.clear();
        // The lens: the next one of lenses/ on L, and the same one again when its file changed on disk.
        std::error_code ec;
        const bool changed = !lensOptions.flare.lens.empty() &&
                             std::filesystem::last_write_time(lensOptions.flare.lens, ec) != lensTime && !ec;
        if (state.nextLens || changed) {
            if (state.nextLens) {
                std::vector<std::string> lenses;
                for (const auto& e : std::filesystem::directory_iterator(dataDir() / "lenses", ec))
                    if (e.path().extension() == ".lens")
                        lenses.push_back(e.path().string());
                std::sort(lenses.begin(), lenses.end());
                if (!lenses.empty()) {
                    auto it = std::find(lenses.begin(), lenses.end(), lensOptions.flare.lens);
                    lensOptions.flare.lens = (it == lenses.end() || it + 1 == lenses.end()) ? lenses.front() : *(it + 1);
                }
            }
            state.nextLens = false;
            session.frameLoop().waitIdle();
            flareHook.destroy();
            try {
                flareHook.init(lensOptions, session, settings);
                std::fprintf(stderr, "flarelab: lens %s\n", lensOptions.flare.lens.c_str());
            } catch (const UserError& e) {
                // A lens file with a mistake (being edited): say so and keep running without flare.
                std::fprintf(stderr, "flarelab: %s\n", e.what());
                FlareHook::detach(session);
            }
            lensTime = std::filesystem::last_write_time(lensOptions.flare.lens, ec);
        }
        if (state.reloadRequested) {
            state.reloadRequested = false;
            std::string log, error;
            bool compiled = gpu::recompileShaders(log);
            if (!compiled || !session.renderer().reloadPipelines(error)) {
                std::string message = compiled ? error : log;
                std::fprintf(stderr, "flarelab: shader reload failed, keeping the old shaders:\n%s\n", message.c_str());
                glfwSetWindowTitle(session.window(), "flarelab - shader error (see terminal)");
                state.shaderError = message;
            } else {
                std::fprintf(stderr, "flarelab: shaders reloaded\n");
                glfwSetWindowTitle(session.window(), so.title.c_str());
                state.shaderError.clear();
            }
        }
        buildViewerOverlay(overlayBuilder, state, settings, flareHook, session.frameLoop().lastTimings(),
                           session.presenter().extent());
        bool drawn = session.frameLoop().runFrame(
            [&](VkCommandBuffer cmd, const gpu::PresentTarget& t, gpu::GpuTimer& timer) {
                session.renderer().record(cmd, t, timer, settings);
            },
            &last);
        if (!drawn) {
            glfwWaitEventsTimeout(0.05);
            continue;
        }
        haveLast = true;
        ++frames;
        if (state.screenshotRequested) {
            state.screenshotRequested = false;
            std::vector<uint8_t> pixels = session.presenter().readbackRgba8(last);
            writePng("flarelab-screenshot.png", int(last.extent.width), int(last.extent.height), pixels);
            std::fprintf(stderr, "flarelab: wrote flarelab-screenshot.png\n");
        }
        if (maxFrames && frames >= maxFrames)
            break;
    }
    session.frameLoop().waitIdle();
    if (!screenshot.empty() && haveLast) {
        std::vector<uint8_t> pixels = session.presenter().readbackRgba8(last);
        writePng(screenshot, int(last.extent.width), int(last.extent.height), pixels);
        std::printf("wrote %s after %u frames\n", screenshot.c_str(), frames);
    }
    session.renderer().setOverlay(nullptr);
    flareHook.destroy();
    render::tearDownScene(session.context(), session.renderer(), *scene);
    commandExitCode() = finish(session);
}

} // namespace

void registerFrameCommands(CLI::App& app) {
    static FrameOptions captureOptions;
    CLI::App* capture = app.add_subcommand("capture", "Render headless and write the frame as EXR and PNG");
    addFrameOptions(capture, captureOptions);
    capture->add_option("--out", captureOptions.out, "Output folder")->required();
    static std::string captureFrames;
    static bool captureResume = false;
    capture->add_option("--frames", captureFrames, "Capture scripts: render only frames A-B (e.g. 0-11)");
    capture->add_flag("--resume", captureResume, "Capture scripts: skip frames whose files are already there");
    capture->callback([] {
        if (std::filesystem::path(captureOptions.scene).extension() == ".json")
            runScriptCapture(captureOptions.scene, captureOptions, captureFrames, captureResume);
        else
            runCapture(captureOptions);
    });

    static FrameOptions renderOptions;
    static bool termLayers = false;
    CLI::App* render = app.add_subcommand("render", "Render one frame of a scene headless into one EXR or PNG");
    addFrameOptions(render, renderOptions);
    render->add_option("--out", renderOptions.out, "Output file (.exr: linear HDR; .png: tone mapped)")->required();
    render->add_flag("--layers", termLayers, "EXR: also write the direct_diffuse, direct_specular, emission and "
                                             "ambient terms as layers");
    render->callback([] { runRender(renderOptions, termLayers); });

    static FrameOptions viewOptions;
    static uint32_t maxFrames = 0;
    static bool noVsync = false;
    static std::string screenshot;
    static bool viewNoOverlay = false;
    CLI::App* view = app.add_subcommand("view", "Open the viewer window");
    addFrameOptions(view, viewOptions);
    view->add_option("--frames", maxFrames, "Quit after this many frames (0: run until closed)");
    view->add_flag("--no-vsync", noVsync, "Present without waiting for vertical sync");
    view->add_option("--screenshot", screenshot, "Write the last frame as PNG when the viewer quits");
    static std::string viewScript;
    view->add_option("--script", viewScript, "Preview a capture script (scripts/README.md) in a loop")
        ->check(CLI::ExistingFile);
    static std::string keys;
    view->add_option("--keys", keys, "Simulated key presses, one a frame, e.g. V,V,Right,N (for scripted checks)");
    view->add_flag("--no-overlay", viewNoOverlay, "Start with the overlay hidden (O toggles it)");
    view->callback([] { runView(viewOptions, maxFrames, noVsync, screenshot, keys, viewNoOverlay, viewScript); });

}

} // namespace fl::app
