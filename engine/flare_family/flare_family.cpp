#include "flare_family/flare_family.h"

namespace fl::flare_family {

void FlareFamily::init(const gpu::Context& ctx, const optics::Lens& lens, const FlareFamilySettings& s,
                       double pupilMm) {
    settings = s;
    if (s.starburst || s.screenGhosts) visibility.init(ctx);
    if (s.starburst) starburst.init(ctx, s.starburstSettings, pupilMm);
    if (s.screenGhosts) screen.init(ctx, lens, s.screenSettings);
    if (s.anamorphic) anamorphic.init(ctx, s.anamorphicSettings);
}

void FlareFamily::destroy() {
    visibility.destroy();
    starburst.destroy();
    screen.destroy();
    anamorphic.destroy();
}

void FlareFamily::record(VkCommandBuffer cmd, const render::HdrPassInfo& info, const FlareFamilyFrame& frame,
                         gpu::GpuTimer& timer) {
    if (settings.starburst || settings.screenGhosts) {
        timer.begin(cmd, "flare visibility");
        visibility.record(cmd, info, frame);
        timer.end(cmd);
    }
    if (settings.starburst) starburst.record(cmd, info, frame, visibility, timer);
    if (settings.screenGhosts) screen.record(cmd, info, frame, visibility, timer);
    if (settings.anamorphic) anamorphic.record(cmd, info, timer);
}

render::HdrPass flareFamilyHdrPass(FlareFamily& family, std::function<FlareFamilyFrame(const render::HdrPassInfo&)> frame) {
    return [&family, frame](VkCommandBuffer cmd, const render::HdrPassInfo& info, gpu::GpuTimer& timer) {
        family.record(cmd, info, frame(info), timer);
    };
}

} // namespace fl::flare_family
