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
// Per frame: pack (frame -> three complex grids nx x ny, nx >= 2 w and ny >= 2 h so that a kernel of reach
// one frame each way does not wrap around; the 5 x 5 core by direct convolution) -> VkFFT forward ->
// times the kernel's spectrum -> VkFFT inverse -> unpack (core + real part) into the HDR target.
// Rebuilt (kernel on the CPU, its FFT once) when the frame size, the field of view or the starburst's
// aperture changes. GpuTimer scope "diffraction".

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

    // The padded grid for a frame: the smallest sizes >= 2 w, 2 h whose factors are 2, 3, 5, 7 (VkFFT's radices).
    static VkExtent2D paddedExtent(VkExtent2D frame);
    VkExtent2D grid() const { return grid_; }
    glm::dvec3 kernelIntegral() const { return kernelIntegral_; }
    // For tests: the real part of one channel's grid after the inverse transform (the tails, nx x ny).
    std::vector<float> readTails(int channel) const;
    // The normalised kernel's core taps ((2 R + 1)^2, RGBA, row-major from offset (-R, -R)).
    const std::vector<glm::vec4>& coreTaps() const { return core_; }

private:
    void ensure(const render::HdrPassInfo& info, const FlareFamilyFrame& frame, const StarburstPass& starburst);
    void buildKernel(const FlareFamilyFrame& frame, const StarburstPass& starburst);
    void destroyBuffers();
    const gpu::Context* ctx_ = nullptr;
    gpu::Pipeline pack_, multiply_, unpack_;
    // One plan per channel grid: VkFFT binds a plan's buffer in its descriptor sets, so a plan handed another
    // buffer at launch rewrites them, which would retarget transforms already recorded in the frame.
    std::array<FftPlan2D, 3> plans_;
    VkExtent2D frame_{}, grid_{};
    std::array<gpu::Buffer, 3> grids_, kernels_;
    gpu::Buffer coreImage_, coreTaps_;
    std::vector<glm::vec4> core_;
    glm::dvec3 kernelIntegral_{0.0};
    struct Key {
        uint32_t w = 0, h = 0;
        double tanX = 0.0, tanY = 0.0, halfAngle = 0.0, peak = 0.0;
        glm::dvec3 far{0.0};
        bool operator==(const Key&) const = default;
    } key_;
};

} // namespace fl::flare_family
