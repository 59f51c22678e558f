#pragma once
// Renders a small glTF scene headless (validation on) with the flare family installed as the HDR pass, and
// returns the HDR frame, the visibility samples and the sprites of the screen ghosts.
#include "flare_family/flare_family.h"
#include "gpu/scene_render.h"
#include "optics/lens_io.h"
#include "render/session.h"

#include <filesystem>
#include <functional>

namespace fl::test {

struct FamilyRender {
    std::vector<float> hdr;
    std::vector<uint32_t> visibility;
    std::vector<gpu::GpuFlareSprite> sprites;
    flare_family::FlareFamilyFrame frame;
    uint32_t starbursts = 0;
    uint32_t validationMessages = 0;
};

inline FamilyRender renderFamily(const std::string& scenePath, uint32_t w, uint32_t h,
                                 const std::function<void(render::FrameSettings&)>& adjust,
                                 flare_family::FlareFamilySettings fs, bool offscreen = false) {
    FamilyRender out;
    render::Session session;
    render::SessionOptions options;
    options.width = w;
    options.height = h;
    options.validate = true;
    session.init(options);
    render::SceneSetupOptions setup;
    setup.scenePath = scenePath;
    render::FrameSettings settings;
    std::unique_ptr<render::LoadedScene> scene = render::setUpScene(session.context(), session.renderer(), setup, settings);
    settings.exposure = 1.0;
    settings.ambient = false;
    settings.sky = false;
    settings.shadows = false;
    settings.sun.illuminanceLux = 0.0;
    if (adjust) adjust(settings);
    const optics::Lens lens = optics::readLens(std::string(FLARELAB_REPO_DIR) + "/lenses/nikon-28-75mm.lens");
    {
        flare_family::FlareFamily family;
        family.init(session.context(), lens, fs, 20.0);
        session.renderer().setHdrPasses({flare_family::flareFamilyHdrPass(family, [&](const render::HdrPassInfo& info) {
            out.frame = flare_family::flareFamilyFrame(settings, scene->gpu->lights, info.extent, 36.0,
                                                       36.0 * info.extent.height / info.extent.width, 2.8);
            out.frame.offscreenLights = offscreen;
            return out.frame;
        })});
        session.frameLoop().runFrame([&](VkCommandBuffer cmd, const gpu::PresentTarget& t, gpu::GpuTimer& timer) {
            session.renderer().record(cmd, t, timer, settings);
        });
        session.frameLoop().waitIdle();
        out.hdr = session.renderer().readbackHdr();
        if (fs.starburst || fs.screenGhosts) out.visibility = family.visibility.readVisibility();
        if (fs.screenGhosts) out.sprites = family.screen.lastSprites();
        if (fs.starburst) out.starbursts = family.starburst.spritesDrawn();
        session.renderer().setHdrPasses({});
        family.destroy();
    }
    render::tearDownScene(session.context(), session.renderer(), *scene);
    out.validationMessages = session.shutdown();
    return out;
}

// A ground plane (y = 0) seen from y = 1 looking along -Z; point lights at the given positions.
inline std::string sceneWithLights(const std::string& name, const std::vector<glm::dvec3>& lights,
                                   double intensityCd = 2000.0) {
    TestScene s;
    s.materials.push_back({{"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.5, 0.5, 1.0}}, {"metallicFactor", 0.0}}}});
    for (size_t i = 0; i < lights.size(); ++i) {
        s.lights.push_back({{"type", "point"}, {"intensity", intensityCd}, {"color", {1.0, 1.0, 1.0}}});
        s.extraNodes.push_back({{"translation", {lights[i].x, lights[i].y, lights[i].z}},
                                {"extensions", {{"KHR_lights_punctual", {{"light", int(i)}}}}}});
    }
    const std::string dir = std::filesystem::temp_directory_path() / ("flarelab_ff_" + name);
    std::filesystem::create_directories(dir);
    return writeTestScene(dir, s);
}

inline void lookAlongMinusZ(render::FrameSettings& s) {
    s.camera.positionWorld = {0.0f, 1.0f, 0.0f};
    s.camera.targetWorld = {0.0f, 1.0f, -10.0f};
    s.camera.upWorld = {0.0f, 1.0f, 0.0f};
    s.camera.verticalFovDeg = 40.0f;
}

inline flare_family::FlareFamilySettings nothing() {
    flare_family::FlareFamilySettings fs;
    fs.starburst = fs.screenGhosts = fs.anamorphic = false;
    return fs;
}

inline flare_family::FlareFamilySettings screenOnly() {
    flare_family::FlareFamilySettings fs;
    fs.starburst = false;
    fs.screenGhosts = true;
    fs.screenSettings.cullThreshold = 1e-6;
    return fs;
}

} // namespace fl::test
