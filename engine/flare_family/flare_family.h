#pragma once
// The flare family in one place for the command line: starburst, screen-space ghosts and anamorphic
// streaks, each switchable, sharing one visibility probe per frame (docs/FLARE_FAMILY.md).
//
//   FlareFamily fam; fam.init(ctx, lens, settings, entrancePupilMm);
//   renderer.setHdrPasses({ghostPass, flareFamilyHdrPass(fam, [&](const HdrPassInfo& info) {
//       return flareFamilyFrame(settings, scene.lights, info.extent, cam.frameWidthMm, cam.frameHeightMm,
//                               cam.workingFNumber); })});
// Timer scopes: "starburst", "screen flares", "anamorphic" (and the probe's
// scope "flare visibility"). One part alone over black (`--view starburst|screen|anamorphic`): settings.solo;
// the anamorphic view still reads the scene's highlights, then clears the frame before adding the streak.

#include "flare_family/anamorphic.h"
#include "flare_family/diffraction.h"
#include "flare_family/screen_ghosts.h"
#include "flare_family/starburst.h"

#include <functional>

namespace fl::flare_family {

enum class FamilyPart { All, Starburst, Screen, Anamorphic };
// "starburst", "screen", "anamorphic" set `part` and return true; any other text returns false.
bool parseFamilyView(const std::string& text, FamilyPart& part);

struct FlareFamilySettings {
    bool starburst = true, screenGhosts = true, anamorphic = false;
    // The whole frame convolved with the aperture's PSF (diffraction.h), first, before the other parts. It
    // replaces the sprite of every source the frame holds as pixels (the sun's disc); the lights that have no
    // pixels (point, spot, directional) keep their starburst sprite, drawn after it, so each source gets its
    // pattern once. On implies the starburst pass (its PSF), whether `starburst` is on or not.
    bool diffraction = false;
    FamilyPart solo = FamilyPart::All; // not All: only this part is drawn (switched on), over black
    StarburstSettings starburstSettings;
    ScreenGhostSettings screenSettings;
    AnamorphicSettings anamorphicSettings;
};

struct FlareFamily {
    FlareFamilySettings settings;
    LightVisibility visibility;
    StarburstPass starburst;
    DiffractionPass diffraction;
    ScreenGhostPass screen;
    AnamorphicPass anamorphic;

    void init(const gpu::Context& ctx, const optics::Lens& lens, const FlareFamilySettings& s, double entrancePupilMm);
    void destroy();
    void record(VkCommandBuffer cmd, const render::HdrPassInfo& info, const FlareFamilyFrame& frame,
                gpu::GpuTimer& timer);
};

render::HdrPass flareFamilyHdrPass(FlareFamily& family,
                                   std::function<FlareFamilyFrame(const render::HdrPassInfo&)> frame);

} // namespace fl::flare_family
