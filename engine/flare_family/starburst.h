#pragma once
// Starburst by Fraunhofer diffraction at the aperture (docs/FLARE_FAMILY.md):
//   once per aperture change (init / setAperture):
//     transmission t = clamp(0.5 - field / edge, 0, 1) of flare::apertureField on (n / padding)^2 over 2.5
//     pupil radii, zero-padded to n x n -> VkFFT forward 2D (fft.h) -> starburst_spectrum.comp: sum over K
//     wavelengths of |F|^2 with the frequency coordinate scaled exactly with lambda (bin angle =
//     lambda / (padding * 1.25 D): the grid spans padding * 1.25 D at the pupil), weighted per
//     wavelength by optics::spectralRgbWeights (CIE 1931 -> linear Rec.709, white = equal energy), normalised
//     by Parseval so each wavelength's pattern integrates to 1 sr^-1 * sr -> starburst_filter.comp (spiral).
//   per frame (record): one sprite per visible source above the threshold, centred at its image, value =
//     texture (sr^-1) * pre-exposed irradiance (lux * exposure) * intensity, additively into the HDR target.
// Pixels and angles: the texture spans +-halfAngleRad() around the source; a frame of horizontal half field
// tanHalfFovX maps it to a sprite of half width tan(halfAngle) / tanHalfFovX in NDC.
//
// No edge: the sprite is as large as the source's brightness needs. Beyond a fraction of the texture
// (FL_STARBURST_BLEND_START..END of its half angle, smoothly blended) the pattern is the asymptotic far
// field of the aperture's boundary (docs/FACTS.md, "Far field of an aperture edge"):
//     I(theta, phi) = lambda c(phi) / (4 pi^2 A R theta^3)   [sr^-1 of a unit irradiance]
// with A the open area and R the pupil radius (A in units of R^2), c(phi) the boundary length (units of R)
// per radian of normal direction whose outward normal is +-(cos phi, sin phi): a straight blade edge of
// length L is a spike c = L delta(phi - phi_edge), whose power across it falls as L lambda / (4 pi^2 A R
// theta^2). c comes from the aperture itself (a procedural one walked exactly along its edge, an image from
// its grid's gradient), averaged over the spiral filter's rotation convolved with the pixel's angular width;
// lambda per channel is the weighted mean wavelength. The sprite ends where the brightest direction falls to
// `threshold` (plus 10 %), capped at 4 x the frame's half field.
//
// Installing it (the lead):
//   StarburstPass sb; sb.init(ctx, settings, entrancePupilDiameterMm); vis.init(ctx);
//   renderer.setHdrPasses({..., [&](cmd, info, timer) { vis.record(cmd, info, frame); sb.record(cmd, info,
//       frame, vis, timer); }});       (or flareFamilyHdrPass in flare_family.h, which does all parts)
// GpuTimer scope "starburst".

#include "flare/aperture.h"
#include "flare_family/visibility.h"
#include "gpu/timestamps.h"

#include <array>
#include <functional>
#include <numbers>
#include <vector>

namespace fl::flare_family {

struct StarburstSettings {
    flare::ApertureSettings aperture;
    int fftSize = 512;             // n: the FFT grid (power of two)
    int padding = 2;               // zero padding: the aperture's 2.5 radii take n / padding samples, so
                                   // the pattern is sampled padding times finer than the Airy core
    int textureSize = 1024;        // m: the starburst texture
    int wavelengths = 16;          // K equal bins over 380..780 nm
    std::vector<double> wavelengthsNm; // given: these instead (tests), equal weights per channel
    double sizeScale = 1.0;        // 1: the physical (Fraunhofer) angular size; > 1 enlarges, energy kept
    double intensity = 1.0;        // fraction of the source's energy drawn (1: all, the physical PSF)
    double spiralRotationDeg = 1.5; // filter: rotation half range
    double spiralScaleSpread = 0.03; // filter: radial scale half range
    int spiralTaps = 12;           // 1: no filter
    double threshold = 1e-3;       // draw a source whose pattern at the ring (reference) is above this
    bool operator==(const StarburstSettings&) const = default;
};

class StarburstPass {
public:
    // Throws UserError for bad aperture settings, std::runtime_error for shaders or VkFFT.
    void init(const gpu::Context& ctx, const StarburstSettings& settings, double entrancePupilDiameterMm);
    void destroy();
    // Recomputes the texture (FFT, spectrum, filter) when the aperture or pupil changed.
    void setAperture(const StarburstSettings& settings, double entrancePupilDiameterMm);
    void record(VkCommandBuffer cmd, const render::HdrPassInfo& info, const FlareFamilyFrame& frame,
                const LightVisibility& visibility, gpu::GpuTimer& timer);

    double halfAngleRad() const { return halfAngleRad_; } // the texture spans [-h, h]^2 around the source
    // The spiral filter's rotation half range (radians; 0 without the filter): how far it spreads a spike.
    double smoothingRad() const {
        return settings_.spiralTaps > 1 ? settings_.spiralRotationDeg * std::numbers::pi / 180.0 : 0.0;
    }
    // The far field's coefficient lambda / (4 pi^2 A R) per channel (sr^-1 rad^3 per unit of c), the
    // cumulative boundary table (kBoundaryBins + 1 values over phi = 0..2 pi) and its peak, averaged over
    // the spiral's rotation (what sizes the sprite).
    static constexpr int kBoundaryBins = 2048;
    glm::dvec3 farFieldCoefficient() const { return farCoefficient_; }
    const std::vector<float>& boundaryTable() const { return boundaryCumulative_; }
    double boundaryPeak() const { return boundaryPeak_; }
    // Half angle of the sprite of a source of this colour (pre-exposed irradiance * intensity): where the far
    // field's brightest direction falls to the threshold, at least the blend's end.
    double spriteHalfAngleRad(const glm::dvec3& color) const;
    // The pattern's value (sr^-1) on the ring at a quarter of halfAngleRad (threshold reference).
    double ringValue() const { return ringValue_; }
    uint32_t spritesDrawn() const { return sprites_; }
    // Off: no sprite for a source whose pixels the frame holds (the sun's disc, frame.sunDiscInFrame), which
    // the whole-frame diffraction (diffraction.h) already spreads; the sprite would count it twice.
    void drawSourcesInFrame(bool on) { drawSourcesInFrame_ = on; }
    // Wall time of the last aperture change's work: the FFT (VkFFT plan and transform) and the spectrum and
    // filter dispatches, each submitted and waited for.
    double fftMs() const { return fftMs_; }
    double spectrumFilterMs() const { return spectrumFilterMs_; }
    // For tests: |F|^2 (n x n, unshifted, as VkFFT wrote it), the transmission, the raw and filtered texture.
    std::vector<float> readPowerSpectrum() const;
    const std::vector<float>& transmission() const { return transmission_; }
    std::vector<float> readTexture(bool filtered) const; // RGBA, m x m, row 0 at -halfAngle (y)
    int fftSize() const { return settings_.fftSize; }
    const StarburstSettings& settings() const { return settings_; }
    int textureSize() const { return settings_.textureSize; }

private:
    void build();
    void buildBoundaryTable(int na, int offset, double texelRadii);
    const gpu::Context* ctx_ = nullptr;
    StarburstSettings settings_;
    double pupilMm_ = 0.0, halfAngleRad_ = 0.0, ringValue_ = 0.0, fftMs_ = 0.0, spectrumFilterMs_ = 0.0;
    glm::dvec3 farCoefficient_{0.0};
    std::vector<float> boundaryCumulative_;
    double boundaryPeak_ = 0.0;
    gpu::Image boundary_;
    std::vector<float> transmission_;
    gpu::Buffer fft_;
    gpu::Image raw_, filtered_;
    VkSampler sampler_ = VK_NULL_HANDLE;
    gpu::Pipeline spectrum_, filter_, draw_;
    std::array<gpu::Buffer, 2> sprites_buf_;
    uint32_t slot_ = 0, sprites_ = 0;
    bool drawSourcesInFrame_ = true;
};

// A rendering of additive sprites into the HDR target, shared by the starburst and the screen ghosts.
void drawSprites(const gpu::Context& ctx, VkCommandBuffer cmd, const render::HdrPassInfo& info,
                 const gpu::Pipeline& pipeline, const gpu::Buffer& sprites, uint32_t count,
                 const LightVisibility& visibility, VkImageView apertureField, VkImageView starburst,
                 VkSampler sampler);
bool createSpritePipeline(const gpu::Context& ctx, gpu::Pipeline& out, std::string& error);
VkSampler createClampSampler(const gpu::Context& ctx);


} // namespace fl::flare_family
