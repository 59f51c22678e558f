#pragma once
// Diffraction of the whole frame (docs/FLARE_FAMILY.md, "Diffraction of the whole frame"): the HDR frame
// convolved with the aperture's point-spread function, so every highlight (a glint, an emissive window, a
// specular sphere, the sun's disc) gets its starburst and glow, not only the lights the scene lists.
//
// The PSF is the starburst's (starburst.h): its filtered FFT texture near the source, blended into the far
// field of the aperture's edges, per channel a pattern I (sr^-1) that integrates to 1 over solid angle.
// The kernel of pixel offset d is the integral of I over that pixel (supersampled where the texture's fine
// core lies inside it, the far field's own pixel box elsewhere), so a pixel of irradiance E spreads E * I
// exactly as the starburst sprite of a source of irradiance E draws it, away from the core, where the
// sprite point-samples a core far narrower than a pixel. The kernel is then normalised to sum 1 per
// channel over the grid (energy conserved; kernelIntegral() is its sum before, the part of the PSF the
// grid holds).
//
// Two levels (docs/FLARE_FAMILY.md, "Diffraction of the whole frame"): the kernel out to the near reach R
// at full resolution, the rest (the far tails) at 1/FL_DIFFRACTION_FAR_SCALE of it, blended by a radial window
// that falls from 1 to 0 over the last FL_DIFFRACTION_TAPER_PX pixels of R. R is where the coarse level's own
// blur (its box and bilinear upsampling, about half a coarse pixel rms) is no wider than the far field's spike
// at that distance (the spiral filter's rotation widens a spike in proportion to its distance), and past the
// texture's part of the PSF. Where R would reach half the frame, one full-resolution level carries everything.
//
// Per frame: pack (frame -> three complex grids, one per channel, at least w + R by h + R so that a kernel of
// reach R does not wrap around; the 5 x 5 core by direct convolution), and the frame's s x s block sums into
// three coarse grids of at least twice the coarse frame (a far kernel of reach one frame) -> VkFFT forward ->
// times the kernel's spectrum -> VkFFT inverse -> unpack (core + near real part + the coarse real part,
// bilinearly upsampled) into the HDR target. Rebuilt (kernels on the CPU, their FFTs once) when the frame size,
// the field of view or the starburst's aperture changes. GpuTimer scope "diffraction".

#include "flare_family/fft.h"
#include "flare_family/starburst.h"

namespace fl::flare_family {

class DiffractionPass {
public:
    // Throws std::runtime_error for shaders.
    void init(const gpu::Context& ctx);
    void destroy();
    // Throws UserError when the padded grid does not fit the device's maxStorageBufferRange.
    void record(VkCommandBuffer cmd, const render::HdrPassInfo& info, const FlareFamilyFrame& frame,
                const StarburstPass& starburst, gpu::GpuTimer& timer);
    // The same without a timer (tests): the HDR image in COLOR_ATTACHMENT_OPTIMAL before and after.
    void recordConvolution(VkCommandBuffer cmd, const render::HdrPassInfo& info, const FlareFamilyFrame& frame,
                           const StarburstPass& starburst);

    VkExtent2D grid() const { return near_.grid; }        // the full-resolution grid
    VkExtent2D farGrid() const { return far_.grid; }      // the coarse grid ({0, 0} with one level)
    VkExtent2D farFrame() const { return far_.frame; }    // the frame's blocks on the coarse level
    double nearReachPx() const { return nearReachPx_; }   // R (the whole frame with one level)
    bool twoLevels() const { return far_.grid.width > 0; }
    glm::dvec3 kernelIntegral() const { return kernelIntegral_; }
    // For tests: the light each channel's grids hold past the frame (the full-resolution grid's real part
    // outside the frame, plus the coarse grid's outside the coarse frame), after a convolution.
    double lightPastFrame(int channel) const;
    // The normalised kernel's core taps ((2 R + 1)^2, RGBA, row-major from offset (-R, -R)).
    const std::vector<glm::vec4>& coreTaps() const { return core_; }

private:
    // One level's grids: per channel the frame's (or its blocks') complex grid and the kernel's spectrum, and a
    // plan. One plan per channel grid: VkFFT binds a plan's buffer in its descriptor sets, so a plan handed
    // another buffer at launch rewrites them, which would retarget transforms already recorded in the frame.
    struct Level {
        VkExtent2D frame{}, grid{};
        std::array<gpu::Buffer, 3> grids, kernels;
        std::array<FftPlan2D, 3> plans;
    };
    struct Key {
        uint32_t w = 0, h = 0;
        double tanX = 0.0, tanY = 0.0, halfAngle = 0.0, peak = 0.0, smoothing = 0.0;
        glm::dvec3 far{0.0};
        bool operator==(const Key&) const = default;
    };
    void ensure(const render::HdrPassInfo& info, const FlareFamilyFrame& frame, const StarburstPass& starburst);
    void allocate(Level& level, VkExtent2D frame, VkExtent2D grid);
    void buildKernel(const FlareFamilyFrame& frame, const StarburstPass& starburst);
    void destroyLevel(Level& level);
    void destroyBuffers();
    void recordLevel(VkCommandBuffer cmd, const Level& level, bool inverse) const;
    const gpu::Context* ctx_ = nullptr;
    gpu::Pipeline pack_, downsample_, multiply_, unpack_;
    VkExtent2D frame_{};
    Level near_, far_;
    double nearReachPx_ = 0.0;
    gpu::Buffer coreImage_, coreTaps_;
    std::vector<glm::vec4> core_;
    glm::dvec3 kernelIntegral_{0.0};
    Key key_;
};

} // namespace fl::flare_family
