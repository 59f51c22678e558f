// `flarelab capture SCRIPT.json --out DIR [--frames A-B] [--part I/N] [--resume] [--plan]`: a capture script
// rendered headless, frame by frame with a fixed time step (scripts/README.md).
#include "capture_script.h"
#include "commands.h"

#include "capture/background_writer.h"
#include "capture/contact_sheet.h"
#include "capture/frame_range.h"
#include "capture/image_io.h"
#include "capture/script.h"
#include "core/error.h"
#include "flare/flare_camera.h"
#include "frame_session.h"
#include "optics/paraxial.h"
#include "overlay/overlay.h"
#include "render/hdr_snapshot.h"
#include "scene/exposure.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

namespace fl::app {
namespace {

namespace fs = std::filesystem;

} // namespace

FrameOptions optionsFor(const CaptureScript& s, const FrameOptions& base) {
    FrameOptions o = base;
    o.scene = s.scenePath;
    o.width = uint32_t(s.width);
    o.height = uint32_t(s.height);
    o.camera = s.gltfCamera ? *s.gltfCamera : -1;
    o.flare.lens = s.lensPath;
    o.flare.config = s.lensConfig;
    if (!s.lensCoatings.empty())
        o.flare.coatings = s.lensCoatings;
    o.flare.view = "beauty";
    return o;
}

namespace {

void drawOverlay(overlay::OverlayBuilder& ov, const CaptureScript& s, const ScriptFrame& f,
                 const render::FrameSettings& settings, const FlareHook& flare) {
    ov.clear();
    glm::vec4 white(1.0f), dim(0.0f, 0.0f, 0.0f, 0.55f);
    char line[256];
    std::vector<std::string> lines;
    std::snprintf(line, sizeof(line), "frame %d  t %.3f s  EV100 %.1f  view %s", f.index, f.timeS, settings.ev100,
                  f.view.c_str());
    lines.push_back(line);
    if (flare.enabled) {
        glm::dvec2 sun = flare::sunAnglesDeg(flare::lightDirectionLens(settings));
        std::snprintf(line, sizeof(line), "%s  f %.1f mm  N %.1f  sun %.1f, %.1f deg", flare.renderer.lens().name.c_str(),
                      flare.camera.eflMm, flare.camera.workingFNumber, sun.x, sun.y);
        lines.push_back(line);
    }
    float y = 10.0f;
    for (const std::string& l : lines) {
        glm::vec2 size = overlay::OverlayBuilder::textSize(l, 2.0f);
        ov.rect(6.0f, y - 4.0f, size.x + 8.0f, size.y + 6.0f, dim);
        ov.text(10.0f, y, l, white, 2.0f);
        y += size.y + 10.0f;
    }
    (void)s;
}

} // namespace

void applyScriptFrame(const ScriptFrame& f, const render::Camera& sceneCamera, FrameOptions& o,
                      render::Session& session, render::FrameSettings& st, FlareHook& flare,
                      render::LoadedScene& scene) {
    st.camera = sceneCamera;
    if (f.cameraPosition) {
        st.camera.positionWorld = glm::vec3(*f.cameraPosition);
        st.camera.targetWorld = glm::vec3(*f.cameraTarget);
        st.camera.upWorld = {0.0f, 1.0f, 0.0f};
        if (!flare.enabled)
            st.camera.verticalFovDeg = float(*f.cameraFovDeg);
    }
    if (flare.enabled)
        st.camera.verticalFovDeg = float(flare.camera.verticalFovDeg); // the lens sets the field
    if (f.directionToSun) {
        st.sun.directionToSunWorld = glm::vec3(*f.directionToSun);
        if (scene.gpu && st.sunLight >= 0)
            scene.gpu->lights[size_t(st.sunLight)].directionWorld = -glm::vec3(*f.directionToSun);
    }
    if (flare.enabled && f.fNumber &&
        (*f.fNumber != o.flare.fNumber || *f.blades != o.flare.apertureBlades ||
         *f.coatingOffsetNm != o.flare.coatingOffsetNm)) {
        // A changed aperture or coating: the flare is set up again (aperture texture, reflectance tables).
        session.frameLoop().waitIdle();
        flare.destroy();
        o.flare.fNumber = *f.fNumber;
        o.flare.apertureBlades = *f.blades;
        o.flare.coatingOffsetNm = *f.coatingOffsetNm;
        flare.init(o, session, st);
    }
}

namespace {

// What a run would do, as NAME=value lines for scripts (`scripts/slurm_capture.sh --assemble` reads fps and name).
void printPlan(const CaptureScript& script, const FrameRange& range) {
    std::printf("script=%s\nframes=%d\nfps=%.17g\nname=%s\npng=%d\nexr=%d\nwidth=%d\nheight=%d\n",
                script.path.c_str(), script.frameCount, script.fps, script.outputPattern.c_str(),
                int(script.writePng), int(script.writeExr), script.width, script.height);
    std::printf("first=%d\nlast=%d\ncount=%d\n", range.first, range.last, range.count());
}

} // namespace

void runScriptCapture(const std::string& scriptPath, const FrameOptions& base, const ScriptRunOptions& run) {
    const CaptureScript script = loadCaptureScript(scriptPath); // every mistake reported before any frame
    FrameRange range = parseFrameRange(run.frames, script.frameCount);
    if (!run.part.empty()) {
        int part = 0, parts = 1;
        parsePart(run.part, part, parts);
        range = splitFrames(range, part, parts);
    }
    if (run.plan) {
        printPlan(script, range);
        return;
    }
    if (range.empty()) {
        std::printf("part %s of frames %s: no frames to render\n", run.part.c_str(),
                    run.frames.empty() ? "(all)" : run.frames.c_str());
        return;
    }
    const int first = range.first, last = range.last;
    std::error_code ec;
    fs::create_directories(base.out, ec);
    if (!fs::is_directory(base.out, ec))
        throwUserError(base.out, 0, "--out: cannot create this folder" + (ec ? " (" + ec.message() + ")" : std::string()));

    // A run killed while writing leaves its temporary file (".NAME.tmpPID.ext", engine/capture/atomic_file.cpp)
    // and never a truncated one under the final name: remove such leftovers of this run's frames only, since
    // other parts of a split capture may be writing theirs into the same folder right now.
    std::set<std::string> leftoverPrefixes;
    for (int i = first; i <= last; ++i)
        leftoverPrefixes.insert("." + fs::path(evaluateFrame(script, i).outputStem).filename().string() + ".tmp");
    // A folder that cannot be listed (no read permission) is the user's to fix, before any frame is drawn.
    fs::directory_iterator entries(base.out, ec);
    if (ec) throwUserError(base.out, 0, "--out: cannot read this folder (" + ec.message() + ")");
    for (const fs::directory_entry& e : entries) {
        const std::string name = e.path().filename().string();
        const size_t tmp = name.find(".tmp");
        if (name.size() > 1 && name[0] == '.' && tmp != std::string::npos &&
            leftoverPrefixes.count(name.substr(0, tmp + 4)))
            fs::remove(e.path(), ec);
    }
    FrameOptions o = optionsFor(script, base);
    HeadlessFrame frame(o);
    std::printf("device: %s\n", frame.session.context().properties.deviceName); // farm logs say where it ran
    std::fflush(stdout);
    if (script.ev100) {
        frame.settings.ev100 = *script.ev100;
        frame.settings.exposure = scene::exposureFromEv100(float(*script.ev100));
    }
    // Views that need the lens (ghost:A,B names two of its surfaces) are checked before the first frame too.
    std::vector<std::string> views = script.layers;
    for (const Shot& shot : script.shots)
        views.push_back(shot.view);
    for (const std::string& v : views) {
        if (v == "scene" || v == "beauty" || v == "flare")
            continue;
        if (!frame.flare.enabled)
            throwUserError(scriptPath, 0, "view or layer \"" + v + "\" needs a lens, and the script names none");
        std::string ghostText;
        if (flare::parseFlareView(v, ghostText) == flare::FlareView::Ghost)
            optics::parseGhost(frame.flare.renderer.lens(), ghostText);
    }
    overlay::OverlayBuilder overlayBuilder;
    const render::Camera sceneCamera = frame.settings.camera;
    const auto start = std::chrono::steady_clock::now();
    int rendered = 0, skipped = 0;
    // Each frame's files are encoded and written while the next frame renders (the encoding is a third of a
    // frame's time: the EXR's ZIP and the PNG's filters).
    BackgroundWriter writer;
    // The "scene" layer (and the "flare" layer's subtrahend) copied from the beauty's own frame before its flare
    // is drawn over it, instead of a second draw of the frame (the demo 3.5-3.6 -> 4.0-4.1 frames/s).
    const bool sceneLayer = std::find(script.layers.begin(), script.layers.end(), "scene") != script.layers.end() ||
                            std::find(script.layers.begin(), script.layers.end(), "flare") != script.layers.end();
    render::HdrSnapshot sceneSnapshot;
    sceneSnapshot.init(frame.session.context());
    for (int i = first; i <= last; ++i) {
        const ScriptFrame f = evaluateFrame(script, i);
        const std::string stem = (fs::path(base.out) / f.outputStem).string();
        const bool havePng = !script.writePng || fs::exists(stem + ".png", ec);
        const bool haveExr = !script.writeExr || fs::exists(stem + ".exr", ec);
        if (run.resume && havePng && haveExr) {
            ++skipped;
            continue;
        }
        applyScriptFrame(f, sceneCamera, o, frame.session, frame.settings, frame.flare, *frame.scene);
        // Layers: each is its own draw of the frame but the scene, copied from the beauty's where it is drawn.
        std::vector<std::pair<std::string, std::vector<float>>> layers;
        // The HDR frames drawn, by view. The PNG's view is drawn first (with the overlay, which does not touch the
        // HDR target): its HDR frame is reused when that view is also an EXR layer.
        std::map<std::string, std::vector<float>> drawn;
        auto drawView = [&](const std::string& view) {
            const bool snapshot = script.writeExr && sceneLayer && view == "beauty" && frame.flare.enabled &&
                                  !drawn.count("scene");
            if (view == "scene" || !frame.flare.enabled) {
                FlareHook::detach(frame.session);
            } else {
                std::string ghostText;
                frame.flare.view = flare::parseFlareView(view == "beauty" ? "beauty" : view, ghostText);
                frame.flare.solo = -1;
                if (frame.flare.view == flare::FlareView::Ghost) {
                    const optics::Ghost g = optics::parseGhost(frame.flare.renderer.lens(), ghostText);
                    const auto& list = frame.flare.renderer.upload().ghostList;
                    frame.flare.solo = int(std::find(list.begin(), list.end(), g) - list.begin());
                }
                frame.flare.attach(frame.session);
                if (snapshot) {
                    std::vector<render::HdrPass> passes = frame.session.renderer().hdrPasses();
                    passes.insert(passes.begin(), sceneSnapshot.pass());
                    frame.session.renderer().setHdrPasses(std::move(passes));
                }
            }
            frame.draw();
            if (snapshot) {
                drawn["scene"] = sceneSnapshot.pixels();
                checkFinite(drawn["scene"], scriptPath);
            }
        };
        std::vector<uint8_t> png;
        if (script.writePng) {
            if (f.overlay)
                drawOverlay(overlayBuilder, script, f, frame.settings, frame.flare);
            frame.session.renderer().setOverlay(f.overlay ? &overlayBuilder : nullptr);
            drawView(f.view);
            frame.session.renderer().setOverlay(nullptr);
            png = frame.session.presenter().readbackRgba8(frame.target);
            if (script.writeExr)
                drawn[f.view] = frame.session.renderer().readbackHdr();
        }
        auto layerPixels = [&](const std::string& view) -> const std::vector<float>& {
            auto it = drawn.find(view);
            if (it == drawn.end()) {
                drawView(view);
                it = drawn.emplace(view, frame.session.renderer().readbackHdr()).first;
                checkFinite(it->second, scriptPath);
            }
            return it->second;
        };
        if (script.writeExr) {
            for (const std::string& layer : script.layers) {
                if (layer != "flare") {
                    layers.emplace_back(layer, layerPixels(layer));
                    continue;
                }
                // The flare alone: the beauty minus the scene drawn without flare.
                const std::vector<float>& withFlare = layerPixels("beauty");
                const std::vector<float>& without = layerPixels("scene");
                std::vector<float> flareOnly(withFlare.size());
                for (size_t k = 0; k < withFlare.size(); ++k)
                    flareOnly[k] = (k % 4 == 3) ? 1.0f : std::max(0.0f, withFlare[k] - without[k]);
                layers.emplace_back("flare", std::move(flareOnly));
            }
        }
        auto attributes = frameAttributes(o, frame.settings, script.scenePath);
        attributes["flarelab.script"] = scriptPath;
        attributes["flarelab.frame"] = std::to_string(i);
        writer.submit([&script, stem, png = std::move(png), layers = std::move(layers), attributes = std::move(attributes)] {
            if (script.writePng) writePng(stem + ".png", script.width, script.height, png);
            if (!script.writeExr) return;
            std::vector<ExrLayer> exrLayers;
            for (const auto& [name, pixels] : layers)
                exrLayers.push_back({name == "beauty" ? "" : name, pixels.data()});
            writeExr(stem + ".exr", script.width, script.height, exrLayers, attributes);
        });
        ++rendered;
        double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        int done = i - first + 1, total = last - first + 1;
        double fps = rendered / std::max(seconds, 1e-9);
        double eta = (total - done) / std::max(fps, 1e-9);
        int filled = int(30.0 * done / total);
        std::fprintf(stderr, "\r[%s%s] %d/%d  %.2f frames/s  ETA %.0f s   ", std::string(size_t(filled), '#').c_str(),
                     std::string(size_t(30 - filled), '.').c_str(), done, total, fps, eta);
    }
    writer.finish(); // the last frame's files are written before the rate is stated
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "\n");
    std::printf("captured %d frame(s) of frames %d-%d of %s into %s in %.1f s (%.3f frames/s)%s\n", rendered, first,
                last, scriptPath.c_str(), base.out.c_str(), seconds, rendered / std::max(seconds, 1e-9),
                skipped ? (", " + std::to_string(skipped) + " already there").c_str() : "");
    // A contact sheet once every frame of the script is there (a range split across machines makes it when
    // the last part completes, or on a final --resume).
    if (script.writePng) {
        std::vector<std::string> pngs;
        for (int i = 0; i < script.frameCount; ++i)
            pngs.push_back((fs::path(base.out) / evaluateFrame(script, i).outputStem).string() + ".png");
        auto there = [](const std::string& p) { std::error_code e; return fs::exists(p, e); };
        if (std::all_of(pngs.begin(), pngs.end(), there)) {
            std::string sheet = (fs::path(base.out) / "contact_sheet.png").string();
            writeContactSheet(pngs, sheet);
            std::printf("wrote %s\n", sheet.c_str());
        }
    }
    sceneSnapshot.destroy(); // before the device goes
    commandExitCode() = frame.finish();
}

} // namespace fl::app
