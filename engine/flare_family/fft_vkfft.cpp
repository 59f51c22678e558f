// The one translation unit that compiles VkFFT (libvkfft-dev 1.2.26, Vulkan backend, kernels compiled at
// run time by glslang's C interface). VkFFT 1.2.26 initialises a glslang_resource_t positionally for an
// older glslang (93 ints, then `limits`); glslang 12 (Debian 12) has more mesh-shader fields before
// `limits`, so that initialiser does not compile in C++. The shim below takes VkFFT's initialiser in its
// own layout and hands glslang the library's own defaults (glslang_default_resource) where VkFFT takes
// the address. Warnings are off for this file only (engine/flare_family/CMakeLists.txt).
#include "flare_family/fft.h"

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
