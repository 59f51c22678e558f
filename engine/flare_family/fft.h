#pragma once
// A forward 2D complex FFT on the GPU by VkFFT (libvkfft-dev, Vulkan backend, kernels compiled at run time
// through glslang's C interface). The only translation unit that includes vkFFT.h is fft_vkfft.cpp.

#include "gpu/resources.h"

namespace fl::flare_family {

// In place over `buffer`: n x n interleaved complex floats (row-major), unnormalised
// F(k) = sum_x f(x) exp(-2 pi i k.x / n). Records, submits and waits (once per aperture change).
// Throws std::runtime_error with VkFFT's error code when it fails.
void fftForward2D(const gpu::Context& ctx, const gpu::Buffer& buffer, uint32_t n);

} // namespace fl::flare_family
