#pragma once
// What the frame commands share: a headless session with the scene and the lens flare of FrameOptions
// loaded, drawn and torn down in order (capture, render, capture scripts, the benchmark).

#include "flare_hook.h"
#include "frame_options.h"

#include "flare/flare_camera.h"
#include "flare/flare_composite.h"
#include "flare/flare_quality.h"
#include "flare/flare_renderer.h"
#include "flare_family/flare_family.h"
#include "core/text_file.h"
#include "core/error.h"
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
// --sun-deg X,Y. allowBehind: up to 180 degrees (a sun behind the camera); else below 89 (the reference).
void parseSunPair(const std::string& text, double& x, double& y, bool allowBehind = false);
// Throws when a frame holds NaN or Inf (nothing is written then).
void checkFinite(const std::vector<float>& pixels, const std::string& what);

// A headless session with the scene of `o` loaded and settings ready.
struct HeadlessFrame {
    render::Session session;
    std::unique_ptr<render::LoadedScene> scene;
    render::FrameSettings settings;
    gpu::PresentTarget target;
    FlareHook flare;

    explicit HeadlessFrame(const FrameOptions& o) {
        session.init(sessionOptions(o, false));
        if (o.profile)
            session.frameLoop().enableProfiling();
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
