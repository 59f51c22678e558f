#pragma once
// Renders a small glTF scene headless (validation on) with the flare family installed as the HDR pass, and
// returns the HDR frame, the visibility samples and the sprites of the screen ghosts.
#include "flare_family/flare_family.h"
#include "gpu/scene_render.h"
#include "optics/lens_io.h"
#include "render/session.h"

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

} // namespace fl::test
