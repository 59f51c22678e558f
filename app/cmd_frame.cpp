// `flarelab capture` (headless, a folder of frames), `flarelab render` (headless, one file) and
// `flarelab view` (window): the same frame through two presenters.
#include "cli_checks.h"
#include "commands.h"
#include "frame_options.h"

#include "capture/image_io.h"
#include "core/error.h"
#include "render/scene_setup.h"
#include "render/session.h"
#include "scene/exposure.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace fl::app {

void addFrameOptions(CLI::App* cmd, FrameOptions& o) {
    cmd->add_option("scene", o.scene, "glTF 2.0 scene (.gltf or .glb); default: the built-in demo scene")
        ->check(CLI::ExistingFile);
    cmd->add_option("--width", o.width, "Frame width in pixels")->check(CLI::Range(16u, 16384u));
    cmd->add_option("--height", o.height, "Frame height in pixels")->check(CLI::Range(16u, 16384u));
    cmd->add_option("--device", o.device, "Vulkan device: index or part of its name (see `flarelab devices`)");
    cmd->add_flag("--validate", o.validate, "Enable the Khronos validation layer (also FLARELAB_VALIDATE=1)");
    o.ev100Option = cmd->add_option("--exposure-ev100", o.ev100, "Camera exposure as EV100 (default: the scene's "
                                                                 "flarelab_ev100, else 15: sunny 16)")
        ->check(finiteNumber())
        ->check(CLI::Range(-10.0, 30.0));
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
    cmd->add_flag("--timings", o.timings, "Print GPU timings per pass");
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
    if (o.ev100Option && o.ev100Option->count() == 0 && loaded.cpu.hasSuggestedEv100)
        ev = loaded.cpu.suggestedEv100;
    s.ev100 = ev;
    s.exposure = scene::exposureFromEv100(float(ev));
    s.tonemapper = parseTonemapper(o.tonemap);
    s.falloff = o.falloff == "clamped" ? render::Falloff::Clamped : render::Falloff::Physical;
    s.clampedEpsilonMeters = o.clampedEpsilonMeters;
    s.shadows = !o.noShadows;
    s.multiscatter = o.multiscatter == "on";
    s.ambient = o.ambient == "on" || (o.ambient == "auto" && (sceneHasSun || !o.environment.empty()));
    s.sky = sceneHasSun || o.scene.empty();
}

namespace {

render::SessionOptions sessionOptions(const FrameOptions& o, bool window) {
    render::SessionOptions s;
    s.window = window;
    s.width = o.width;
    s.height = o.height;
    s.validate = o.validate;
    s.device = o.device;
    return s;
}

int finish(render::Session& session) {
    uint32_t messages = session.shutdown();
    if (messages > 0) {
        std::fprintf(stderr, "flarelab: %u validation message(s): failing\n", messages);
        return kExitValidation;
    }
    return kExitOk;
}

std::map<std::string, std::string> frameAttributes(const FrameOptions& o, const render::FrameSettings& s,
                                                   const std::string& scene) {
    char camera[256];
    std::snprintf(camera, sizeof(camera), "position %.4f %.4f %.4f target %.4f %.4f %.4f vfov_deg %.3f",
                  s.camera.positionWorld.x, s.camera.positionWorld.y, s.camera.positionWorld.z,
                  s.camera.targetWorld.x, s.camera.targetWorld.y, s.camera.targetWorld.z, s.camera.verticalFovDeg);
    char exposure[128];
    std::snprintf(exposure, sizeof(exposure), "%.9g", s.exposure);
    return {{"flarelab.version", FLARELAB_VERSION},
            {"flarelab.scene", scene},
            {"flarelab.camera", camera},
            {"flarelab.ev100", std::to_string(s.ev100)},
            {"flarelab.exposure", exposure},
            {"flarelab.units", "pre-exposed linear Rec.709: radiance in nits times flarelab.exposure"},
            {"flarelab.falloff", o.falloff},
            {"flarelab.tonemap", o.tonemap}};
}

// A headless session with the scene of `o` loaded and settings ready.
struct HeadlessFrame {
    render::Session session;
    std::unique_ptr<render::LoadedScene> scene;
    render::FrameSettings settings;
    gpu::PresentTarget target;

    explicit HeadlessFrame(const FrameOptions& o) {
        session.init(sessionOptions(o, false));
        render::SceneSetupOptions so;
        so.scenePath = o.scene;
        so.cameraIndex = o.camera;
        so.environmentPath = o.environment;
        so.environmentNits = o.environmentNits;
        scene = render::setUpScene(session.context(), session.renderer(), so, settings);
        applyFrameOptions(o, *scene, settings);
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
        render::tearDownScene(session.context(), session.renderer(), *scene);
        return app::finish(session);
    }
};

void printTimings(const gpu::FrameLoop& loop) {
    for (const gpu::GpuTimer::Scope& s : loop.lastTimings())
        std::printf("  gpu %-10s %8.3f ms\n", s.name.c_str(), s.milliseconds);
}

void checkFinite(const std::vector<float>& pixels, const std::string& what) {
    for (float v : pixels)
        if (!std::isfinite(v))
            throw std::runtime_error(what + ": the rendered frame holds NaN or Inf; nothing was written");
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
    std::vector<float> beauty = frame.session.renderer().readbackHdr();
    checkFinite(beauty, o.out);
    if (o.timings)
        printTimings(frame.session.frameLoop());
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
};

void runView(const FrameOptions& o, uint32_t maxFrames, bool noVsync, const std::string& screenshot) {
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

    ViewState state;
    glfwSetWindowUserPointer(session.window(), &state);
    glfwSetKeyCallback(session.window(), [](GLFWwindow* w, int key, int, int action, int) {
        auto* st = static_cast<ViewState*>(glfwGetWindowUserPointer(w));
        if (action != GLFW_PRESS)
            return;
        if (key == GLFW_KEY_ESCAPE)
            glfwSetWindowShouldClose(w, GLFW_TRUE);
        if (key == GLFW_KEY_R)
            st->reloadRequested = true;
        if (key == GLFW_KEY_P)
            st->screenshotRequested = true;
    });

    uint32_t frames = 0;
    gpu::PresentTarget last;
    bool haveLast = false;
    while (session.presenter().pollEvents()) {
        if (state.reloadRequested) {
            state.reloadRequested = false;
            std::string log, error;
            bool compiled = gpu::recompileShaders(log);
            if (!compiled || !session.renderer().reloadPipelines(error)) {
                std::string message = compiled ? error : log;
                std::fprintf(stderr, "flarelab: shader reload failed, keeping the old shaders:\n%s\n", message.c_str());
                glfwSetWindowTitle(session.window(), "flarelab - shader error (see terminal)");
            } else {
                std::fprintf(stderr, "flarelab: shaders reloaded\n");
                glfwSetWindowTitle(session.window(), so.title.c_str());
            }
        }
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
    render::tearDownScene(session.context(), session.renderer(), *scene);
    commandExitCode() = finish(session);
}

} // namespace

void registerFrameCommands(CLI::App& app) {
    static FrameOptions captureOptions;
    CLI::App* capture = app.add_subcommand("capture", "Render headless and write the frame as EXR and PNG");
    addFrameOptions(capture, captureOptions);
    capture->add_option("--out", captureOptions.out, "Output folder")->required();
    capture->callback([] { runCapture(captureOptions); });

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
    CLI::App* view = app.add_subcommand("view", "Open the viewer window");
    addFrameOptions(view, viewOptions);
    view->add_option("--frames", maxFrames, "Quit after this many frames (0: run until closed)");
    view->add_flag("--no-vsync", noVsync, "Present without waiting for vertical sync");
    view->add_option("--screenshot", screenshot, "Write the last frame as PNG when the viewer quits");
    view->callback([] { runView(viewOptions, maxFrames, noVsync, screenshot); });
}

} // namespace fl::app
