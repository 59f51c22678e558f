// `flarelab capture` (headless) and `flarelab view` (window): the same frame, two presenters.
#include "cli_checks.h"
#include "commands.h"
#include "frame_options.h"

#include "capture/image_io.h"
#include "core/error.h"
#include "render/demo_scene.h"
#include "render/exposure.h"
#include "render/session.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

namespace fl::app {

void addFrameOptions(CLI::App* cmd, FrameOptions& o) {
    cmd->add_option("--width", o.width, "Frame width in pixels")->check(CLI::Range(16u, 16384u));
    cmd->add_option("--height", o.height, "Frame height in pixels")->check(CLI::Range(16u, 16384u));
    cmd->add_option("--device", o.device, "Vulkan device: index or part of its name (see `flarelab devices`)");
    cmd->add_flag("--validate", o.validate, "Enable the Khronos validation layer (also FLARELAB_VALIDATE=1)");
    cmd->add_option("--exposure-ev100", o.ev100, "Camera exposure as EV100 (default 15: sunny 16)")
        ->check(finiteNumber())
        ->check(CLI::Range(-10.0, 30.0));
    cmd->add_option("--tonemap", o.tonemap, "Tone mapper: pbr-neutral (Khronos PBR Neutral), aces (Narkowicz "
                                            "ACES fit) or clamp")
        ->check(CLI::IsMember({"pbr-neutral", "aces", "clamp"}));
}

render::Tonemapper parseTonemapper(const std::string& name) {
    if (name == "aces")
        return render::Tonemapper::AcesFit;
    if (name == "clamp")
        return render::Tonemapper::Clamp;
    return render::Tonemapper::PbrNeutral;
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
            {"flarelab.ev100", std::to_string(o.ev100)},
            {"flarelab.exposure", exposure},
            {"flarelab.units", "pre-exposed linear Rec.709: radiance in nits times flarelab.exposure"},
            {"flarelab.tonemap", o.tonemap}};
}

void runCapture(const FrameOptions& o) {
    namespace fs = std::filesystem;
    if (o.out.empty())
        throwUserError("capture: --out DIR is required");
    std::error_code ec;
    fs::create_directories(o.out, ec);
    if (!fs::is_directory(o.out))
        throwUserError(o.out, 0, "--out: cannot create this folder");
    auto start = std::chrono::steady_clock::now();
    render::Session session;
    session.init(sessionOptions(o, false));
    render::FrameSettings settings;
    render::buildDemoScene(session.context(), session.renderer(), settings);
    settings.exposure = render::exposureFromEv100(o.ev100);
    settings.tonemapper = parseTonemapper(o.tonemap);
    gpu::PresentTarget target;
    session.frameLoop().runFrame(
        [&](VkCommandBuffer cmd, const gpu::PresentTarget& t, gpu::GpuTimer& timer) {
            session.renderer().record(cmd, t, timer, settings);
        },
        &target);
    session.frameLoop().waitIdle();
    std::vector<float> hdr = session.renderer().readbackHdr();
    std::vector<uint8_t> ldr = session.presenter().readbackRgba8(target);
    std::string exrPath = (fs::path(o.out) / "frame_0000.exr").string();
    std::string pngPath = (fs::path(o.out) / "frame_0000.png").string();
    writeExr(exrPath, int(o.width), int(o.height), {{"", hdr.data()}}, frameAttributes(o, settings, "demo"));
    writePng(pngPath, int(o.width), int(o.height), ldr);
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("wrote %s and %s (%ux%u, %.2f s", exrPath.c_str(), pngPath.c_str(), o.width, o.height, seconds);
    for (const gpu::GpuTimer::Scope& s : session.frameLoop().lastTimings())
        std::printf(", %s %.2f ms", s.name.c_str(), s.milliseconds);
    std::printf(")\n");
    commandExitCode() = finish(session);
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
    render::buildDemoScene(session.context(), session.renderer(), settings);
    settings.exposure = render::exposureFromEv100(o.ev100);
    settings.tonemapper = parseTonemapper(o.tonemap);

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
        if (state.screenshotRequested && haveLast) {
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
    commandExitCode() = finish(session);
}

} // namespace

void registerFrameCommands(CLI::App& app) {
    static FrameOptions captureOptions;
    CLI::App* capture = app.add_subcommand("capture", "Render headless and write the frame as EXR and PNG");
    addFrameOptions(capture, captureOptions);
    capture->add_option("--out", captureOptions.out, "Output folder")->required();
    capture->callback([] { runCapture(captureOptions); });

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
