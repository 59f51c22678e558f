#pragma once
// Screen-space ghosts for every bright light (the cheap path, paraxial_ghosts.h): per visible source and
// per ghost and wavelength, one additive sprite of the aperture (flare::apertureField as an R32F texture)
// centred at centerRatio * (the light's NDC), half size 1.25 * r_stop * |scale| in frame mm -> NDC,
// point-mirrored for a negative scale, value g_k * weight_k * E_source * 4N^2/pi (docs/FLARE.md: equivalent
// radiance of an irradiance ratio); plus one halo ring per source. Culling: a ghost whose peak value
// (max channel) is below cullThreshold is not drawn; a source none of whose ghosts pass is skipped.
// The sun is skipped unless includeSun (the ray-traced ghosts draw it). Hidden lights: LightVisibility.
//
//   ScreenGhostPass sg; sg.init(ctx, lens, settings);
//   per frame: vis.record(cmd, info, frame); sg.record(cmd, info, frame, vis, timer);   (scope "screen flares")

#include "flare/aperture.h"
#include "flare_family/paraxial_ghosts.h"
#include "flare_family/visibility.h"
#include "gpu/timestamps.h"

#include <array>

namespace fl::flare_family {

struct ScreenGhostSettings {
    flare::ApertureSettings aperture;
    int wavelengths = 3;            // 0: flare::chooseWavelengthCount
    double cullThreshold = 1e-3;    // display units (as FlareConfig::cullThreshold)
    bool includeSun = false;        // also draw the sun's ghosts this way (the comparison, a cheap mode)
    double haloStrength = 0.02;     // halo ring peak as a fraction of the source's brightest ghost; 0: none
    double haloRadius = 0.6;        // ring radius in units of the frame's half height
    double haloWidth = 0.04;
    int apertureTextureSize = 256;
    int maxSprites = 8192;
};

class ScreenGhostPass {
public:
    void init(const gpu::Context& ctx, const optics::Lens& lens, const ScreenGhostSettings& settings);
    void destroy();
    void record(VkCommandBuffer cmd, const render::HdrPassInfo& info, const FlareFamilyFrame& frame,
                const LightVisibility& visibility, gpu::GpuTimer& timer);
    const ParaxialGhostSet& ghosts() const { return ghosts_; }
    uint32_t spritesDrawn() const { return spriteCount_; }
    // The sprites of the last recorded frame (tests: NaN checks, placement).
    std::vector<gpu::GpuFlareSprite> lastSprites() const;

    // The sprites one source gives (CPU; the same placement record() uploads).
    void appendSprites(const FlareSource& source, uint32_t sourceIndex, const FlareFamilyFrame& frame,
                       std::vector<gpu::GpuFlareSprite>& out) const;

private:
    const gpu::Context* ctx_ = nullptr;
    ScreenGhostSettings settings_;
    ParaxialGhostSet ghosts_;
    gpu::Image field_, dummyStarburst_;
    VkSampler sampler_ = VK_NULL_HANDLE;
    gpu::Pipeline draw_;
    std::array<gpu::Buffer, 2> sprites_;
    uint32_t slot_ = 0, spriteCount_ = 0;
};

} // namespace fl::flare_family
