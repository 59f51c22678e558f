#include "flare_family/flare_family.h"

#include "gpu/resources.h"

namespace fl::flare_family {

bool parseFamilyView(const std::string& text, FamilyPart& part) {
    if (text == "starburst") part = FamilyPart::Starburst;
    else if (text == "screen") part = FamilyPart::Screen;
    else if (text == "anamorphic") part = FamilyPart::Anamorphic;
    else return false;
    return true;
}

void FlareFamily::init(const gpu::Context& ctx, const optics::Lens& lens, const FlareFamilySettings& given,
                       double pupilMm) {
    FlareFamilySettings s = given;
    if (s.solo != FamilyPart::All) {
        s.starburst = s.solo == FamilyPart::Starburst;
        s.screenGhosts = s.solo == FamilyPart::Screen;
        s.anamorphic = s.solo == FamilyPart::Anamorphic;
        s.diffraction = false;
    }
    if (s.diffraction) s.starburst = true;
    settings = s;
    if (s.starburst || s.screenGhosts) visibility.init(ctx);
    if (s.starburst) starburst.init(ctx, s.starburstSettings, pupilMm);
    if (s.screenGhosts) screen.init(ctx, lens, s.screenSettings);
    if (s.anamorphic) anamorphic.init(ctx, s.anamorphicSettings);
    if (s.diffraction) diffraction.init(ctx);
    starburst.drawSourcesInFrame(!s.diffraction);
}

void FlareFamily::destroy() {
    visibility.destroy();
    starburst.destroy();
    diffraction.destroy();
    screen.destroy();
    anamorphic.destroy();
}

void FlareFamily::record(VkCommandBuffer cmd, const render::HdrPassInfo& info, const FlareFamilyFrame& frame,
                         gpu::GpuTimer& timer) {
    if (settings.diffraction) diffraction.record(cmd, info, frame, starburst, timer);
    if (settings.starburst || settings.screenGhosts) {
        timer.begin(cmd, "flare visibility");
        visibility.record(cmd, info, frame);
        timer.end(cmd);
    }
    if (settings.solo == FamilyPart::Starburst || settings.solo == FamilyPart::Screen) {
        // The part alone: over black (opaque, as the ghost debug views).
        gpu::beginColorRendering(cmd, info.hdrView, info.extent, VK_ATTACHMENT_LOAD_OP_CLEAR);
        vkCmdEndRendering(cmd);
    }
    if (settings.starburst) starburst.record(cmd, info, frame, visibility, timer);
    if (settings.screenGhosts) screen.record(cmd, info, frame, visibility, timer);
    if (settings.anamorphic) anamorphic.record(cmd, info, timer, settings.solo == FamilyPart::Anamorphic);
}

render::HdrPass flareFamilyHdrPass(FlareFamily& family, std::function<FlareFamilyFrame(const render::HdrPassInfo&)> frame) {
    return [&family, frame](VkCommandBuffer cmd, const render::HdrPassInfo& info, gpu::GpuTimer& timer) {
        family.record(cmd, info, frame(info), timer);
    };
}

} // namespace fl::flare_family
