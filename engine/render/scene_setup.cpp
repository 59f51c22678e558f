#include "render/scene_setup.h"

#include "capture/image_io.h"
#include "core/error.h"
#include "render/demo_scene.h"
#include "scene/environment.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace fl::render {
namespace {

scene::EnvironmentMap loadEnvironment(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    if (ext == ".hdr")
        return scene::loadEnvironmentHdr(path);
    if (ext == ".exr") {
        ExrImage exr = readExr(path);
        scene::EnvironmentMap env;
        env.width = uint32_t(exr.width);
        env.height = uint32_t(exr.height);
        const std::vector<float>& rgba = exr.rgba[exr.layers.empty() ? "" : exr.layers.front()];
        env.rgb.resize(size_t(env.width) * env.height * 3);
        for (size_t i = 0; i < size_t(env.width) * env.height; ++i)
            for (int c = 0; c < 3; ++c) {
                float v = rgba[i * 4 + c];
                if (!std::isfinite(v) || v < 0.0f)
                    throwUserError(path, 0, "environment map has negative or non-finite values");
                env.rgb[i * 3 + c] = v;
            }
        return env;
    }
    throwUserError(path, 0, "environment map must be an equirectangular .hdr or .exr");
}

void cameraFromScene(const scene::Scene& s, FrameSettings& settings, LoadedScene& loaded) {
    glm::vec3 c = s.bounds.empty() ? glm::vec3(0.0f) : s.bounds.center();
    float r = s.bounds.empty() ? 1.0f : std::max(0.5f * glm::length(s.bounds.max - s.bounds.min), 0.01f);
    loaded.orbitTarget = c;
    loaded.orbitDistance = r / std::sin(glm::radians(22.5f)) * 1.1f;
    if (s.activeCamera >= 0) {
        const scene::Camera& cam = s.cameras[s.activeCamera];
        glm::vec3 position(cam.worldFromCamera[3]);
        glm::vec3 forward = -glm::normalize(glm::vec3(cam.worldFromCamera[2]));
        glm::vec3 up = glm::normalize(glm::vec3(cam.worldFromCamera[1]));
        settings.camera.positionWorld = position;
        settings.camera.targetWorld = position + forward;
        settings.camera.upWorld = up;
        settings.camera.verticalFovDeg = glm::degrees(cam.yfovRad);
        settings.camera.nearMeters = std::max(cam.znear, 1e-4f);
        loaded.orbitDistance = std::max(glm::length(c - position), 0.1f);
        return;
    }
    // No camera in the file: an orbit camera framing the bounds from the front, slightly above.
    glm::vec3 dir = glm::normalize(glm::vec3(0.0f, 0.35f, 1.0f));
    settings.camera.positionWorld = c + dir * loaded.orbitDistance;
    settings.camera.targetWorld = c;
    settings.camera.upWorld = {0.0f, 1.0f, 0.0f};
    settings.camera.verticalFovDeg = 45.0f;
    settings.camera.nearMeters = std::max(loaded.orbitDistance * 1e-3f, 1e-3f);
}

} // namespace

std::unique_ptr<LoadedScene> setUpScene(const gpu::Context& ctx, Renderer& renderer, const SceneSetupOptions& o,
                                        FrameSettings& settings) {
    auto loaded = std::make_unique<LoadedScene>();
    if (o.scenePath.empty()) {
        buildDemoScene(ctx, renderer, settings);
        loaded->demo = true;
        loaded->name = "demo";
        return loaded;
    }
    scene::LoadOptions loadOptions;
    loadOptions.cameraIndex = o.cameraIndex;
    loaded->cpu = scene::loadGltf(o.scenePath, loadOptions);
    loaded->name = o.scenePath;
    if (loaded->cpu.lights.empty() && o.defaultLightWhenNone) {
        // A file without lights would render black: light it as a viewer does, with a 100,000 lx sun from
        // above, behind the camera's left shoulder, and say so.
        scene::Light sun;
        sun.name = "flarelab default sun";
        sun.type = scene::LightType::Directional;
        sun.intensity = 100000.0f;
        sun.directionWorld = glm::normalize(glm::vec3(0.4f, -0.8f, -0.45f));
        sun.markedSun = true;
        loaded->cpu.lights.push_back(sun);
        loaded->cpu.warnings.push_back("the scene has no lights: added a 100000 lx default sun");
    }
    for (const std::string& w : loaded->cpu.warnings)
        std::fprintf(stderr, "flarelab: warning: %s: %s\n", o.scenePath.c_str(), w.c_str());
    cameraFromScene(loaded->cpu, settings, *loaded);
    loaded->sun = scene::findSun(loaded->cpu, float(settings.sun.angularDiameterDeg));
    if (loaded->sun.present) {
        settings.sun.directionToSunWorld = loaded->sun.directionToSun;
        settings.sun.illuminanceLux = loaded->sun.illuminanceLux;
        settings.sun.colorLinear = loaded->sun.colorLinear;
        settings.sunLight = loaded->sun.light;
        // The procedural sky's luminance is set for a 100,000 lx sun; scale it with the scene's sun so a dim
        // "sun" (a 500 lx key light) does not sit under a daylight sky.
        float skyScale = loaded->sun.illuminanceLux / 100000.0f;
        settings.sun.zenithRadianceNits *= skyScale;
        settings.sun.horizonRadianceNits *= skyScale;
    } else {
        settings.sun.illuminanceLux = 0.0; // no sun: no disc in the sky
        settings.sunLight = -1;
    }
    scene::EnvironmentMap env;
    EnvironmentSource source;
    source.skyZenithNits = settings.sun.zenithRadianceNits;
    source.skyHorizonNits = settings.sun.horizonRadianceNits;
    if (!o.environmentPath.empty()) {
        env = loadEnvironment(o.environmentPath);
        source.map = &env;
        source.scale = o.environmentNits;
    }
    loaded->gpu = std::make_unique<GpuScene>();
    uploadScene(ctx, loaded->cpu, source, *loaded->gpu);
    renderer.setScene(loaded->gpu.get());
    return loaded;
}

void tearDownScene(const gpu::Context& ctx, Renderer& renderer, LoadedScene& scene) {
    renderer.setScene(nullptr);
    if (scene.gpu)
        destroyGpuScene(ctx, *scene.gpu);
    scene.gpu.reset();
}

} // namespace fl::render
