#pragma once
// 2D complex FFTs on the GPU by VkFFT (libvkfft-dev, Vulkan backend, kernels compiled at run time
// through glslang's C interface). The only translation unit that includes vkFFT.h is fft_vkfft.cpp.

#include "gpu/resources.h"

#include <memory>

namespace fl::flare_family {

// In place over `buffer`: n x n interleaved complex floats (row-major), unnormalised
// F(k) = sum_x f(x) exp(-2 pi i k.x / n). Records, submits and waits (once per aperture change).
// Throws std::runtime_error with VkFFT's error code when it fails.
void fftForward2D(const gpu::Context& ctx, const gpu::Buffer& buffer, uint32_t n);

// A plan kept for many transforms of the same size (its kernels are compiled once, at create): in place
// over any buffer of nx x ny interleaved complex floats (row-major, x fastest). forward: unnormalised as
// above; inverse: normalised by 1 / (nx ny), so inverse(forward(f)) = f. record() appends the dispatches
// to `cmd` with a compute-to-compute barrier before and after. Throws std::runtime_error (VkFFT's code).
class FftPlan2D {
public:
    FftPlan2D();
    ~FftPlan2D();
    FftPlan2D(const FftPlan2D&) = delete;
    FftPlan2D& operator=(const FftPlan2D&) = delete;
    void create(const gpu::Context& ctx, const gpu::Buffer& anyBuffer, uint32_t nx, uint32_t ny);
    void destroy();
    void record(VkCommandBuffer cmd, const gpu::Buffer& buffer, bool inverse) const;
    bool created() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace fl::flare_family
