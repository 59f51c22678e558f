// `flarelab view`: the window, its frame loop, and the options it shares with `capture` (cross-section,
// reference comparison).
#include "viewer.h"
#include "viewer_camera.h"
#include "viewer_state.h"

#include "capture_script.h"
#include "cli_checks.h"
#include "commands.h"

#include "capture/image_io.h"
#include "core/error.h"
#include "core/paths.h"
#include "core/text_file.h"
#include "optics/lens_catalogue.h"
#include "scene/exposure.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <thread>

namespace fl::app {

void addViewerExtras(CLI::App* cmd, ViewerExtras& x) {
    cmd->add_flag("--cross-section", x.crossSection, "Show the lens cross-section panel with the rays of the "
                                                     "selected ghost (or the direct path)");
    cmd->add_option("--reference", x.reference, "Reference EXR (pre-exposed linear, as capture writes) to compare "
                                                "the frame with")
        ->check(CLI::ExistingFile);
    cmd->add_option("--reference-layer", x.referenceLayer, "Layer of the reference EXR (default: its default layer)");
    cmd->add_option("--compare", x.compare, "Comparison with --reference: off, side-by-side, wipe or difference "
                                            "(default side-by-side; M cycles in the viewer)")
        ->check(CLI::IsMember({"off", "side-by-side", "wipe", "difference"}));
    cmd->add_option("--wipe", x.wipe, "Split of the wipe, 0..1 of the frame width")
        ->check(finiteNumber())
        ->check(CLI::Range(0.0, 1.0));
}

void CaptureExtras::load(const ViewerExtras& x) {
    if (!x.reference.empty())
        reference = render::readReferenceLayer(x.reference, x.referenceLayer, referenceWidth, referenceHeight);
}

void CaptureExtras::attach(HeadlessFrame& frame, const ViewerExtras& x) {
    if (x.crossSection) {
        if (!frame.flare.enabled)
            throwUserError("--cross-section needs a lens (--lens FILE)");
        drawCrossSection(overlay, frame.settings, frame.flare, std::nullopt, frame.session.presenter().extent());
        frame.session.renderer().setOverlay(&overlay);
    }
    if (!x.reference.empty()) {
        compare.init(frame.session.context(), frame.session.presenter().format(), referenceWidth, referenceHeight,
                     reference);
        settings.mode = render::parseCompareMode(x.compare.empty() ? "side-by-side" : x.compare, "--compare");
        settings.wipeFraction = x.wipe;
        placeCompareLegend(settings, frame.session.presenter().extent());
        drawCompareLabels(overlay, settings, frame.session.presenter().extent());
        frame.session.renderer().setOverlay(&overlay);
        frame.session.renderer().setDisplayPass(compare.pass(&settings));
    }
}

void CaptureExtras::detach(HeadlessFrame& frame) {
    frame.session.frameLoop().waitIdle();
    frame.session.renderer().setOverlay(nullptr);
    frame.session.renderer().setDisplayPass({});
    compare.destroy();
}

namespace {

struct ViewArgs {
    FrameOptions options;
    ViewerExtras extras;
    uint32_t maxFrames = 0;
    bool noVsync = false, noOverlay = false;
    std::string screenshot, keys, script, lensDir;
};

// The mean wall time between the last 16 frames (the overlay's frame line).
class FrameWallClock {
public:
    void tick() {
        const auto now = std::chrono::steady_clock::now();
        if (started_) {
            intervalsMs_[next_ % kFrames] = std::chrono::duration<double, std::milli>(now - last_).count();
            ++next_;
        }
        started_ = true;
        last_ = now;
    }
    double meanMs() const {
        const size_t n = std::min(next_, kFrames);
        double sum = 0.0;
        for (size_t i = 0; i < n; ++i) sum += intervalsMs_[i];
        return n > 0 ? sum / double(n) : 0.0;
    }

private:
    static constexpr size_t kFrames = 16;
    std::array<double, kFrames> intervalsMs_{};
    size_t next_ = 0;
    bool started_ = false;
    std::chrono::steady_clock::time_point last_;
};

// Sets the flare up again from `o` (a new lens, or changed options); on a mistake (a lens file being edited,
// an f-number the lens cannot reach) says so in the overlay and goes back to `previous` (or no flare).
void setUpFlare(FrameOptions& o, const FrameOptions& previous, bool sameLens, ViewState& st, render::Session& session,
                render::FrameSettings& settings, FlareHook& flare) {
    const flare::FlareView view = flare.view;
    session.frameLoop().waitIdle();
    flare.destroy();
    const float fov = settings.camera.verticalFovDeg;
    // Any failure (a user's mistake, or a shader or pipeline the flare cannot build: std::runtime_error) is
    // shown and the viewer goes on: the user's scene and view are not lost to an edit in progress.
    try {
        flare.init(o, session, settings);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "flarelab: %s\n", e.what());
        st.message = e.what();
        flare.destroy();
        o = previous;
        try {
            if (sameLens)
                flare.init(o, session, settings);
        } catch (const std::exception&) {
            flare.destroy();
        }
        if (!flare.enabled) {
            FlareHook::detach(session);
            settings.camera.verticalFovDeg = fov;
            return;
        }
    }
    if (!sameLens) {
        st.browser = {};
        std::fprintf(stderr, "flarelab: lens %s\n", o.flare.lens.c_str());
        return;
    }
    flare.view = view == flare::FlareView::Ghost ? flare::FlareView::Beauty : view;
    if (st.browser.selected && st.browser.isolate) {
        const auto& list = flare.renderer.upload().ghostList;
        auto it = std::find(list.begin(), list.end(), *st.browser.selected);
        if (it != list.end()) {
            flare.solo = int(it - list.begin());
            flare.view = flare::FlareView::Ghost;
        }
    }
    flare.attach(session);
}

// The lens file `step` (+1 or -1) after `current` among the lens files of `folder` ("" : lenses/), in a loop.
std::string nextLensOf(const std::string& current, const std::string& folder, int step) {
    const std::vector<std::string> lenses = optics::lensFilesIn(folder.empty() ? dataDir() / "lenses" : std::filesystem::path(folder));
    if (lenses.empty())
        return current;
    const auto it = std::find(lenses.begin(), lenses.end(), current);
    const long n = long(lenses.size());
    const long at = it == lenses.end() ? (step > 0 ? -1 : 0) : long(it - lenses.begin());
    return lenses[size_t(((at + step) % n + n) % n)];
}

void installCallbacks(GLFWwindow* window, ViewState* state) {
    glfwSetWindowUserPointer(window, state);
    glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int mods) {
        auto* st = static_cast<ViewState*>(glfwGetWindowUserPointer(w));
        if (action == GLFW_PRESS || action == GLFW_REPEAT)
            st->pending.push_back({key, mods});
    });
    glfwSetCursorPosCallback(window, [](GLFWwindow* w, double x, double y) {
        auto* st = static_cast<ViewState*>(glfwGetWindowUserPointer(w));
        if (st->leftDown || st->rightDown || st->middleDown) {
            st->dragX += x - st->mouseX;
            st->dragY += y - st->mouseY;
        }
        st->mouseX = x;
        st->mouseY = y;
    });
    glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int button, int action, int mods) {
        auto* st = static_cast<ViewState*>(glfwGetWindowUserPointer(w));
        const bool down = action == GLFW_PRESS;
        if (button == GLFW_MOUSE_BUTTON_LEFT)
            st->leftDown = down;
        else if (button == GLFW_MOUSE_BUTTON_RIGHT)
            st->rightDown = down;
        else if (button == GLFW_MOUSE_BUTTON_MIDDLE)
            st->middleDown = down;
        if (down)
            st->buttonMods = mods;
    });
}

// Mouse drags since the last frame: the sun (Shift + left, or middle), orbit (left), look around (right),
// the wipe's split (Ctrl).
void applyMouse(ViewState& st, GLFWwindow* window, VkExtent2D extent, render::FrameSettings& settings,
                render::LoadedScene& scene) {
    const double radiansPerPixel = 0.005;
    const bool ctrl = glfwGetKey(window, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS ||
                      glfwGetKey(window, GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS;
    if (ctrl && st.compare.mode == render::CompareMode::Wipe && extent.width > 0)
        st.compare.wipeFraction = std::clamp(st.mouseX / double(extent.width), 0.0, 1.0);
    else if ((st.leftDown && (st.buttonMods & GLFW_MOD_SHIFT)) || st.middleDown)
        setSunDirection(directionThroughPixel(settings.camera, st.mouseX, st.mouseY, extent.width, extent.height),
                        settings, scene);
    else if (st.leftDown && (st.dragX != 0.0 || st.dragY != 0.0))
        orbitCamera(settings.camera, st.dragX * radiansPerPixel, st.dragY * radiansPerPixel);
    else if (st.rightDown && (st.dragX != 0.0 || st.dragY != 0.0))
        lookAround(settings.camera, st.dragX * radiansPerPixel, st.dragY * radiansPerPixel);
    st.dragX = st.dragY = 0.0;
}

void writeScreenshot(render::Session& session, const gpu::PresentTarget& last, const FrameOptions& o,
                     const render::FrameSettings& settings) {
    std::vector<uint8_t> pixels = session.presenter().readbackRgba8(last);
    writePng("flarelab-screenshot.png", int(last.extent.width), int(last.extent.height), pixels);
    std::vector<float> hdr = session.renderer().readbackHdr();
    const VkExtent2D e = session.renderer().hdrExtent();
    writeExr("flarelab-screenshot.exr", int(e.width), int(e.height), {{"", hdr.data()}},
             frameAttributes(o, settings, o.scene));
    std::fprintf(stderr, "flarelab: wrote flarelab-screenshot.png and flarelab-screenshot.exr\n");
}

void runView(const ViewArgs& args) {
    // A capture script previewed in the window: its scene, lens and size, its frames in a loop.
    std::optional<CaptureScript> script;
    if (!args.script.empty())
        script = loadCaptureScript(args.script);
    FrameOptions o = script ? optionsFor(*script, args.options) : args.options;
    std::vector<std::pair<int, int>> scriptedKeys;
    for (size_t start = 0; !args.keys.empty() && start <= args.keys.size();) {
        size_t end = args.keys.find(',', start);
        scriptedKeys.push_back(
            keyFromName(trim(args.keys.substr(start, end == std::string::npos ? std::string::npos : end - start))));
        if (end == std::string::npos)
            break;
        start = end + 1;
    }
    int referenceWidth = 0, referenceHeight = 0;
    std::vector<float> reference;
    if (!args.extras.reference.empty())
        reference = render::readReferenceLayer(args.extras.reference, args.extras.referenceLayer, referenceWidth,
                                               referenceHeight);
    render::SessionOptions so = sessionOptions(o, true);
    so.vsync = !args.noVsync;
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
    flareHook.progressive = true; // the draft while the sun moves, the chosen quality once it is still
    flareHook.init(o, session, settings);
    FrameOptions lensOptions = o; // the viewer's current lens and flare options (keys change them)
    lensOptions.flare.sunDeg.clear(); // the sun of the command line applies once, not at every new set-up
    if (flareHook.view == flare::FlareView::Ghost)
        lensOptions.flare.view = "beauty";
    std::error_code lensError;
    auto lensTime = lensOptions.flare.lens.empty() ? std::filesystem::file_time_type{}
                                                   : std::filesystem::last_write_time(lensOptions.flare.lens, lensError);

    ViewState state;
    state.overlay = !args.noOverlay;
    state.crossSection = args.extras.crossSection;
    render::ImageCompare imageCompare;
    if (!args.extras.reference.empty()) {
        imageCompare.init(session.context(), session.presenter().format(), referenceWidth, referenceHeight, reference);
        state.hasReference = true;
        state.compare.mode =
            render::parseCompareMode(args.extras.compare.empty() ? "side-by-side" : args.extras.compare, "--compare");
        state.compare.wipeFraction = args.extras.wipe;
        session.renderer().setDisplayPass(imageCompare.pass(&state.compare));
    }
    installCallbacks(session.window(), &state);
    overlay::OverlayBuilder overlayBuilder;
    FrameWallClock frameWall;
    session.renderer().setOverlay(&overlayBuilder);

    std::vector<std::string> timingOrder; // --timings: every pass's GPU times, for medians at the end
    std::map<std::string, std::vector<double>> timingSamples;
    uint32_t frames = 0;
    gpu::PresentTarget last;
    bool haveLast = false;
    while (session.presenter().pollEvents()) {
        // Simulated key presses (--keys): one a frame from the second frame on, as a user would type them.
        if (frames >= 1 && frames - 1 < scriptedKeys.size()) {
            if (scriptedKeys[frames - 1].first == kWaitKey)
                std::this_thread::sleep_for(std::chrono::duration<double>(kWaitSeconds));
            else
                state.pending.push_back(scriptedKeys[frames - 1]);
        }
        // The ghosts ranked by energy: every 8 frames from the plan of a frame two frames back (read without
        // waiting for the device); before keys are handled from the last frame's (the keys act on what is
        // shown, so then the device is waited for). Not while one ghost is drawn alone (the plan marks the
        // others culled then).
        if (flareHook.enabled && flareHook.solo < 0 && frames >= 1) {
            if (!state.pending.empty()) {
                session.frameLoop().waitIdle();
                state.browser.update(flareHook.renderer.readStats());
            } else if (frames % 8 == 1 && !flareHook.renderer.lateStats().ghosts.empty()) {
                state.browser.update(flareHook.renderer.lateStats());
            }
        }
        if (script)
            applyScriptFrame(evaluateFrame(*script, int(frames % uint32_t(script->frameCount))), sceneCamera, lensOptions,
                             session, settings, flareHook, *scene);
        for (const auto& [key, mods] : state.pending)
            handleKey(key, mods, state, session, settings, flareHook, *scene, lensOptions);
        state.pending.clear();
        applyMouse(state, session.window(), session.presenter().extent(), settings, *scene);
        // The lens: the next one of lenses/ on L, and the same one again when its file changed on disk.
        std::error_code ec;
        const bool changed = !lensOptions.flare.lens.empty() &&
                             std::filesystem::last_write_time(lensOptions.flare.lens, ec) != lensTime && !ec;
        if (state.nextLens || changed || state.reinitFlare) {
            const FrameOptions previous = lensOptions;
            if (state.nextLens)
                lensOptions.flare.lens = nextLensOf(lensOptions.flare.lens, args.lensDir, state.lensStep);
            setUpFlare(lensOptions, previous, !state.nextLens, state, session, settings, flareHook);
            state.nextLens = state.reinitFlare = false;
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
                state.reinitFlare = flareHook.enabled; // the flare's and the flare family's pipelines too
                glfwSetWindowTitle(session.window(), so.title.c_str());
                state.shaderError.clear();
            }
        }
        const VkExtent2D extent = session.presenter().extent();
        placeCompareLegend(state.compare, extent);
        OverlayContent content;
        content.panel = state.overlay;
        content.help = state.help;
        content.crossSection = state.crossSection;
        content.browser = &state.browser;
        content.graph = &state.graph;
        content.compare = state.hasReference ? &state.compare : nullptr;
        content.message = state.message;
        content.shaderError = state.shaderError;
        content.frameWallMs = frameWall.meanMs();
        buildViewerOverlay(overlayBuilder, content, settings, flareHook, session.frameLoop().lastTimings(), extent);
        frameWall.tick();
        bool drawn = session.frameLoop().runFrame(
            [&](VkCommandBuffer cmd, const gpu::PresentTarget& t, gpu::GpuTimer& timer) {
                session.renderer().record(cmd, t, timer, settings);
            },
            &last);
        if (!drawn) {
            glfwWaitEventsTimeout(0.05);
            continue;
        }
        std::vector<std::pair<std::string, double>> times;
        for (const gpu::GpuTimer::Scope& s : session.frameLoop().lastTimings()) {
            times.emplace_back(s.name, s.milliseconds);
            if (o.timings && frames >= 2) { // after two warm-up frames
                if (!timingSamples.count(s.name))
                    timingOrder.push_back(s.name);
                timingSamples[s.name].push_back(s.milliseconds);
            }
        }
        state.graph.push(times);
        haveLast = true;
        ++frames;
        if (state.screenshotRequested) {
            state.screenshotRequested = false;
            writeScreenshot(session, last, lensOptions, settings);
        }
        if (args.maxFrames && frames >= args.maxFrames)
            break;
    }
    session.frameLoop().waitIdle();
    if (o.flare.stats)
        flareHook.printReuse();
    if (o.timings && !timingOrder.empty()) {
        std::printf("gpu timings at %ux%u, median of %zu frames:\n", session.presenter().extent().width,
                    session.presenter().extent().height, timingSamples[timingOrder.front()].size());
        for (const std::string& name : timingOrder) {
            std::vector<double>& v = timingSamples[name];
            std::sort(v.begin(), v.end());
            std::printf("  gpu %-14s %9.3f ms\n", name.c_str(), v[v.size() / 2]);
        }
    }
    if (!args.screenshot.empty() && haveLast) {
        std::vector<uint8_t> pixels = session.presenter().readbackRgba8(last);
        writePng(args.screenshot, int(last.extent.width), int(last.extent.height), pixels);
        std::printf("wrote %s after %u frames\n", args.screenshot.c_str(), frames);
    }
    session.renderer().setOverlay(nullptr);
    session.renderer().setDisplayPass({});
    imageCompare.destroy();
    flareHook.destroy();
    render::tearDownScene(session.context(), session.renderer(), *scene);
    commandExitCode() = finish(session);
}

} // namespace

void registerViewCommand(CLI::App& app) {
    static ViewArgs a;
    CLI::App* view = app.add_subcommand("view", "Open the viewer window");
    addFrameOptions(view, a.options);
    addViewerExtras(view, a.extras);
    view->add_option("--frames", a.maxFrames, "Quit after this many frames (0: run until closed)");
    view->add_flag("--no-vsync", a.noVsync, "Present without waiting for vertical sync");
    view->add_option("--screenshot", a.screenshot, "Write the last frame as PNG when the viewer quits");
    view->add_option("--script", a.script, "Preview a capture script (scripts/README.md) in a loop")
        ->check(CLI::ExistingFile);
    view->add_option("--keys", a.keys, "Simulated key presses, one a frame, e.g. V,V,Right,N,Shift+N,C (for scripted "
                                       "checks; H in the viewer lists every key; Wait: no key, 0.5 s still)");
    view->add_flag("--no-overlay", a.noOverlay, "Start with the overlay hidden (O toggles it)");
    view->add_option("--lens-dir", a.lensDir, "Folder of lens files the L / Shift+L keys walk (default lenses/)")
        ->check(CLI::ExistingDirectory);
    view->callback([] { runView(a); });
}

} // namespace fl::app
