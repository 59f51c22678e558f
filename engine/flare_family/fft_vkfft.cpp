// The one translation unit that compiles VkFFT (libvkfft-dev 1.2.26, Vulkan backend, kernels compiled at
// run time by glslang's C interface). VkFFT 1.2.26 initialises a glslang_resource_t positionally for an
// older glslang (93 ints, then `limits`); glslang 12 (Debian 12) has more mesh-shader fields before
// `limits`, so that initialiser does not compile in C++. The shim below takes VkFFT's initialiser in its
// own layout and hands glslang the library's own defaults (glslang_default_resource) where VkFFT takes
// the address. Warnings are off for this file only (engine/flare_family/CMakeLists.txt).
#include "flare_family/fft.h"

#include "gpu/barriers.h"
#include "gpu/vk_check.h"

#include <glslang/Include/glslang_c_interface.h>
#include <glslang/Public/resource_limits_c.h>

#include <stdexcept>
#include <string>

namespace {
struct VkfftResourceShim {
    int values[93];
    glslang_limits_t limits;
    const glslang_resource_t* operator&() const { return glslang_default_resource(); }
};
} // namespace

#define glslang_resource_t VkfftResourceShim
#define VKFFT_BACKEND 0
#include <vkFFT.h>
#undef glslang_resource_t

namespace fl::flare_family {

void fftForward2D(const gpu::Context& ctx, const gpu::Buffer& buffer, uint32_t n) {
    VkPhysicalDevice physical = ctx.physicalDevice;
    VkDevice device = ctx.device;
    VkQueue queue = ctx.queue;
    VkCommandPool pool = ctx.transientPool;
    VkFence fence = VK_NULL_HANDLE;
    VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VK_CHECK(vkCreateFence(device, &fi, nullptr, &fence));
    VkBuffer vkBuffer = buffer.buffer;
    uint64_t bytes = uint64_t(n) * n * 2 * sizeof(float);
    VkFFTConfiguration config{};
    config.FFTdim = 2;
    config.size[0] = n;
    config.size[1] = n;
    config.physicalDevice = &physical;
    config.device = &device;
    config.queue = &queue;
    config.commandPool = &pool;
    config.fence = &fence;
    config.buffer = &vkBuffer;
    config.bufferSize = &bytes;
    VkFFTApplication app{};
    VkFFTResult r = initializeVkFFT(&app, config);
    if (r != VKFFT_SUCCESS) {
        vkDestroyFence(device, fence, nullptr);
        throw std::runtime_error("VkFFT initialisation failed: VkFFTResult " + std::to_string(int(r)));
    }
    gpu::submitNow(ctx, [&](VkCommandBuffer cmd) {
        VkFFTLaunchParams launch{};
        launch.commandBuffer = &cmd;
        r = VkFFTAppend(&app, -1, &launch);
    });
    deleteVkFFT(&app);
    vkDestroyFence(device, fence, nullptr);
    if (r != VKFFT_SUCCESS) throw std::runtime_error("VkFFT forward transform failed: VkFFTResult " + std::to_string(int(r)));
}

} // namespace fl::flare_family

namespace fl::flare_family {

// VkFFT keeps pointers to the handles it was given: they live here, as long as the application.
struct FftPlan2D::Impl {
    const gpu::Context* ctx = nullptr;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    VkCommandPool pool = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    VkBuffer buffer = VK_NULL_HANDLE;
    uint64_t bytes = 0;
    VkFFTApplication app{};
};

FftPlan2D::FftPlan2D() = default;
FftPlan2D::~FftPlan2D() { destroy(); }
bool FftPlan2D::created() const { return impl_ != nullptr; }

void FftPlan2D::create(const gpu::Context& ctx, const gpu::Buffer& anyBuffer, uint32_t nx, uint32_t ny) {
    destroy();
    auto impl = std::make_unique<Impl>();
    impl->ctx = &ctx;
    impl->physical = ctx.physicalDevice;
    impl->device = ctx.device;
    impl->queue = ctx.queue;
    impl->pool = ctx.transientPool;
    impl->buffer = anyBuffer.buffer;
    impl->bytes = uint64_t(nx) * ny * 2 * sizeof(float);
    VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VK_CHECK(vkCreateFence(ctx.device, &fi, nullptr, &impl->fence));
    VkFFTConfiguration config{};
    config.FFTdim = 2;
    config.size[0] = nx;
    config.size[1] = ny;
    config.normalize = 1; // the inverse divides by nx ny
    config.physicalDevice = &impl->physical;
    config.device = &impl->device;
    config.queue = &impl->queue;
    config.commandPool = &impl->pool;
    config.fence = &impl->fence;
    config.buffer = &impl->buffer;
    config.bufferSize = &impl->bytes;
    const VkFFTResult r = initializeVkFFT(&impl->app, config);
    if (r != VKFFT_SUCCESS) {
        vkDestroyFence(ctx.device, impl->fence, nullptr);
        throw std::runtime_error("VkFFT plan " + std::to_string(nx) + "x" + std::to_string(ny) +
                                 " failed: VkFFTResult " + std::to_string(int(r)));
    }
    impl_ = std::move(impl);
}

void FftPlan2D::destroy() {
    if (!impl_) return;
    deleteVkFFT(&impl_->app);
    vkDestroyFence(impl_->device, impl_->fence, nullptr);
    impl_.reset();
}

void FftPlan2D::record(VkCommandBuffer cmd, const gpu::Buffer& buffer, bool inverse) const {
    const gpu::MemoryUses compute = gpu::MemoryUse::ComputeRead | gpu::MemoryUse::ComputeWrite;
    gpu::memoryBarrier(cmd, compute, compute);
    VkCommandBuffer c = cmd;
    VkBuffer b = buffer.buffer;
    VkFFTLaunchParams launch{};
    launch.commandBuffer = &c;
    launch.buffer = &b;
    const VkFFTResult r = VkFFTAppend(&impl_->app, inverse ? 1 : -1, &launch);
    if (r != VKFFT_SUCCESS) throw std::runtime_error("VkFFT transform failed: VkFFTResult " + std::to_string(int(r)));
    gpu::memoryBarrier(cmd, compute, compute);
}

} // namespace fl::flare_family
