#include "flare_family/diffraction.h"

#include "core/error.h"
#include "diffraction_shared.h"
#include "gpu/vk_check.h"
#include "screen_ghost_shared.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>

namespace fl::flare_family {

namespace {

uint32_t smoothAtLeast(uint32_t n) {
    for (uint32_t m = std::max(1u, n);; ++m) {
        uint32_t r = m;
        for (uint32_t f : {2u, 3u, 5u, 7u})
            while (r % f == 0) r /= f;
        if (r == 1) return m;
    }
}

double smoothstep(double e0, double e1, double x) {
    const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

// The starburst sprite's value (screen_ghost_sprite.frag, starburstValue) on the CPU: the filtered texture
// near the source blended into the far field of the edges, per unit irradiance (sr^-1).
struct Psf {
    std::vector<float> texture; // m x m RGBA, row 0 at -halfAngle (lens y up)
    int m = 0;
    double textureTan = 0.0;
    glm::dvec3 far{0.0};
    double smoothingRad = 0.0;
    std::vector<double> c, cc; // C(phi) and its integral at phi = 2 pi i / B, i = 0..B

    glm::dvec3 tex(double tx, double ty) const {
        const double u = (0.5 + 0.5 * tx / textureTan) * m - 0.5, v = (0.5 + 0.5 * ty / textureTan) * m - 0.5;
        const int x0 = int(std::floor(u)), y0 = int(std::floor(v));
        const double fx = u - x0, fy = v - y0;
        auto at = [&](int x, int y) {
            if (x < 0 || y < 0 || x >= m || y >= m) return glm::dvec3(0.0); // the sampler's black border
            const float* p = &texture[(size_t(y) * m + size_t(x)) * 4];
            return glm::dvec3(p[0], p[1], p[2]);
        };
        return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
               fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
    }
    // (C, CC) at any phi: whole turns as in the shader's boundaryCumulative.
    glm::dvec2 cumulative(double phi) const {
        const int b = int(c.size()) - 1;
        const double twoPi = 2.0 * std::numbers::pi;
        const double turns = std::floor(phi / twoPi), phi0 = phi - turns * twoPi;
        const double u = phi0 / twoPi * b;
        const int i = std::min(int(u), b - 1);
        const double t = u - i;
        const double cv = (1 - t) * c[size_t(i)] + t * c[size_t(i) + 1];
        const double ccv = (1 - t) * cc[size_t(i)] + t * cc[size_t(i) + 1];
        return {cv + turns * c[size_t(b)],
                ccv + turns * cc[size_t(b)] + c[size_t(b)] * (std::numbers::pi * turns * (turns - 1.0) + turns * phi0)};
    }
    double density(double phi, double r, double p) const {
        if (r < 1e-6) return (cumulative(phi + p).x - cumulative(phi - p).x) / (2.0 * p);
        return (cumulative(phi + r + p).y - cumulative(phi + r - p).y - cumulative(phi - r + p).y +
                cumulative(phi - r - p).y) / (4.0 * r * p);
    }
    // At the frame-plane offset (tx, ty) (tan of the angle, y up), sampled at spacing `pixelRad`.
    glm::dvec3 value(double tx, double ty, double pixelRad) const {
        const double len = std::hypot(tx, ty);
        const double rTex = len / textureTan;
        const glm::dvec3 t = rTex < 1.0 ? tex(tx, ty) : glm::dvec3(0.0);
        const double wFar = smoothstep(FL_STARBURST_BLEND_START, FL_STARBURST_BLEND_END, rTex);
        if (wFar <= 0.0) return t;
        const double theta = std::atan(len);
        const double cv = density(std::atan2(ty, tx), smoothingRad, 0.5 * pixelRad / theta);
        return glm::mix(t, far * (cv / (theta * theta * theta)), wFar);
    }
};

Psf psfOf(const StarburstPass& starburst) {
    Psf psf;
    psf.texture = starburst.readTexture(true);
    psf.m = starburst.textureSize();
    psf.textureTan = std::tan(starburst.halfAngleRad());
    psf.far = starburst.farFieldCoefficient();
    const StarburstSettings& s = starburst.settings();
    psf.smoothingRad = s.spiralTaps > 1 ? s.spiralRotationDeg * std::numbers::pi / 180.0 : 0.0;
    const std::vector<float>& table = starburst.boundaryTable();
    const int b = int(table.size()) - 1;
    const double binRad = 2.0 * std::numbers::pi / b;
    psf.c.assign(table.begin(), table.end());
    psf.cc.assign(table.size(), 0.0);
    for (int i = 1; i <= b; ++i) // trapezoids of the piecewise linear C, as the starburst's texture holds them
        psf.cc[size_t(i)] = psf.cc[size_t(i) - 1] + 0.5 * (psf.c[size_t(i) - 1] + psf.c[size_t(i)]) * binRad;
    return psf;
}

} // namespace

VkExtent2D DiffractionPass::paddedExtent(VkExtent2D frame) {
    return {smoothAtLeast(2 * frame.width), smoothAtLeast(2 * frame.height)};
}

void DiffractionPass::init(const gpu::Context& ctx) {
    ctx_ = &ctx;
    const auto cs = VK_SHADER_STAGE_COMPUTE_BIT;
    auto buffers = [&](uint32_t first, uint32_t count) {
        std::vector<VkDescriptorSetLayoutBinding> b;
        for (uint32_t i = 0; i < count; ++i) b.push_back(gpu::binding(first + i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs));
        return b;
    };
    std::vector<VkDescriptorSetLayoutBinding> pack = buffers(1, 5), unpack = buffers(1, 4);
    pack.insert(pack.begin(), gpu::binding(0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, cs));
    unpack.insert(unpack.begin(), gpu::binding(0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, cs));
    std::string error;
    const uint32_t push = sizeof(gpu::GpuDiffractionPush);
    if (!gpu::createComputePipeline(ctx, "diffraction_pack.comp", pack, push, pack_, error) ||
        !gpu::createComputePipeline(ctx, "diffraction_multiply.comp", buffers(0, 6), push, multiply_, error) ||
        !gpu::createComputePipeline(ctx, "diffraction_unpack.comp", unpack, push, unpack_, error))
        throw std::runtime_error(error);
}

void DiffractionPass::destroyBuffers() {
    for (FftPlan2D& p : plans_) p.destroy();
    for (gpu::Buffer& b : grids_) gpu::destroyBuffer(*ctx_, b);
    for (gpu::Buffer& b : kernels_) gpu::destroyBuffer(*ctx_, b);
    gpu::destroyBuffer(*ctx_, coreImage_);
    gpu::destroyBuffer(*ctx_, coreTaps_);
    key_ = {};
}

void DiffractionPass::destroy() {
    if (!ctx_) return;
    destroyBuffers();
    gpu::destroyPipeline(*ctx_, pack_);
    gpu::destroyPipeline(*ctx_, multiply_);
    gpu::destroyPipeline(*ctx_, unpack_);
    ctx_ = nullptr;
}

void DiffractionPass::ensure(const render::HdrPassInfo& info, const FlareFamilyFrame& frame,
                             const StarburstPass& starburst) {
    const Key key{info.extent.width, info.extent.height, frame.tanHalfFovX, frame.tanHalfFovY,
                  starburst.halfAngleRad(), starburst.boundaryPeak(), starburst.farFieldCoefficient()};
    if (key == key_) return;
    VK_CHECK(vkDeviceWaitIdle(ctx_->device));
    const bool resized = key.w != key_.w || key.h != key_.h;
    if (resized) {
        destroyBuffers();
        frame_ = info.extent;
        grid_ = paddedExtent(frame_);
        const VkDeviceSize gridBytes = VkDeviceSize(grid_.width) * grid_.height * 2 * sizeof(float);
        const VkDeviceSize coreBytes = VkDeviceSize(frame_.width) * frame_.height * 4 * sizeof(float);
        const VkDeviceSize limit = ctx_->properties.limits.maxStorageBufferRange;
        if (std::max(gridBytes, coreBytes) > limit)
            throwUserError("--flare diffraction: a " + std::to_string(frame_.width) + "x" +
                           std::to_string(frame_.height) + " frame needs FFT grids of " +
                           std::to_string(grid_.width) + "x" + std::to_string(grid_.height) + " (" +
                           std::to_string(gridBytes >> 20) + " MiB each), past this device's maxStorageBufferRange (" +
                           std::to_string(limit >> 20) + " MiB): use a smaller --width/--height");
        const VkBufferUsageFlags usage =
            VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
        for (int c = 0; c < 3; ++c) {
            grids_[size_t(c)] = gpu::createBuffer(*ctx_, gridBytes, usage, gpu::MemoryKind::HostVisible);
            kernels_[size_t(c)] = gpu::createBuffer(*ctx_, gridBytes, usage, gpu::MemoryKind::HostVisible);
        }
        coreImage_ = gpu::createBuffer(*ctx_, coreBytes, usage, gpu::MemoryKind::DeviceLocal);
        coreTaps_ = gpu::createBuffer(*ctx_, FL_DIFFRACTION_CORE_TAPS * sizeof(glm::vec4), usage,
                                      gpu::MemoryKind::HostVisible);
        for (int c = 0; c < 3; ++c) plans_[size_t(c)].create(*ctx_, grids_[size_t(c)], grid_.width, grid_.height);
    }
    buildKernel(frame, starburst);
    key_ = key;
}

void DiffractionPass::buildKernel(const FlareFamilyFrame& frame, const StarburstPass& starburst) {
    const Psf psf = psfOf(starburst);
    const double pxX = 2.0 * frame.tanHalfFovX / frame_.width, pxY = 2.0 * frame.tanHalfFovY / frame_.height;
    const double texel = 2.0 * psf.textureTan / psf.m;
    const int nx = int(grid_.width), ny = int(grid_.height), r = FL_DIFFRACTION_CORE_RADIUS;
    std::array<std::vector<float>, 3> k;
    for (auto& v : k) v.assign(size_t(nx) * ny, 0.0f);
    core_.assign(FL_DIFFRACTION_CORE_TAPS, glm::vec4(0.0f));
    glm::dvec3 sum(0.0);
    for (int j = 0; j < ny; ++j) {
        const int dy = j < ny / 2 ? j : j - ny;
        for (int i = 0; i < nx; ++i) {
            const int dx = i < nx / 2 ? i : i - nx;
            const double tx = dx * pxX, ty = -dy * pxY; // frame rows run down, the lens's y up
            // The pixel's integral of I: supersampled (spacing at most a texel) where its box reaches the
            // texture's core, else one sample (the far field convolves itself with the pixel's width).
            const double nearest = std::hypot(std::max(0.0, std::abs(tx) - 0.5 * pxX), std::max(0.0, std::abs(ty) - 0.5 * pxY));
            glm::dvec3 w(0.0);
            if (nearest < psf.textureTan) {
                const int sx = std::clamp(int(std::ceil(pxX / texel)), 1, 256), sy = std::clamp(int(std::ceil(pxY / texel)), 1, 256);
                const double ex = pxX / sx, ey = pxY / sy;
                for (int b = 0; b < sy; ++b)
                    for (int a = 0; a < sx; ++a)
                        w += psf.value(tx + (a + 0.5) * ex - 0.5 * pxX, ty + (b + 0.5) * ey - 0.5 * pxY, ex);
                w *= ex * ey;
            } else {
                w = psf.value(tx, ty, pxX) * (pxX * pxY);
            }
            sum += w;
            if (std::abs(dx) <= r && std::abs(dy) <= r)
                core_[size_t((dy + r) * (2 * r + 1) + dx + r)] = glm::vec4(glm::vec3(w), 0.0f);
            else
                for (int c = 0; c < 3; ++c) k[size_t(c)][size_t(j) * nx + size_t(i)] = float(w[c]);
        }
    }
    kernelIntegral_ = sum;
    // Normalised per channel: energy is conserved (the PSF's part past the grid, kernelIntegral's shortfall,
    // is spread over the grid's).
    const glm::dvec3 norm(sum.x > 0 ? 1.0 / sum.x : 0.0, sum.y > 0 ? 1.0 / sum.y : 0.0, sum.z > 0 ? 1.0 / sum.z : 0.0);
    for (glm::vec4& t : core_) t = glm::vec4(glm::dvec3(t) * norm, 0.0f);
    std::memcpy(coreTaps_.mapped, core_.data(), core_.size() * sizeof(glm::vec4));
    // Each kernel is transformed in its channel's grid (the plan's own buffer), then copied to its place.
    for (int c = 0; c < 3; ++c) {
        auto* out = static_cast<float*>(grids_[size_t(c)].mapped);
        for (size_t i = 0; i < k[size_t(c)].size(); ++i) {
            out[2 * i] = float(k[size_t(c)][i] * norm[c]);
            out[2 * i + 1] = 0.0f;
        }
    }
    gpu::submitNow(*ctx_, [&](VkCommandBuffer cmd) {
        for (int c = 0; c < 3; ++c) {
            plans_[size_t(c)].record(cmd, grids_[size_t(c)], false);
            VkMemoryBarrier toCopy{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
            toCopy.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
            toCopy.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
            vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1,
                                 &toCopy, 0, nullptr, 0, nullptr);
            const VkBufferCopy copy{0, 0, grids_[size_t(c)].size};
            vkCmdCopyBuffer(cmd, grids_[size_t(c)].buffer, kernels_[size_t(c)].buffer, 1, &copy);
        }
        VkMemoryBarrier toShaders{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        toShaders.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        toShaders.dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1,
                             &toShaders, 0, nullptr, 0, nullptr);
    });
}

void DiffractionPass::record(VkCommandBuffer cmd, const render::HdrPassInfo& info, const FlareFamilyFrame& frame,
                             const StarburstPass& starburst, gpu::GpuTimer& timer) {
    ensure(info, frame, starburst); // before the scope: rebuilding waits for the device
    timer.begin(cmd, "diffraction");
    recordConvolution(cmd, info, frame, starburst);
    timer.end(cmd);
}

void DiffractionPass::recordConvolution(VkCommandBuffer cmd, const render::HdrPassInfo& info,
                                        const FlareFamilyFrame& frame, const StarburstPass& starburst) {
    ensure(info, frame, starburst);
    const gpu::Context& ctx = *ctx_;
    const gpu::GpuDiffractionPush push{glm::uvec4(frame_.width, frame_.height, grid_.width, grid_.height)};
    auto whole = [](const gpu::Buffer& b) { return VkDescriptorBufferInfo{b.buffer, 0, VK_WHOLE_SIZE}; };
    const std::array<VkDescriptorBufferInfo, 3> g{whole(grids_[0]), whole(grids_[1]), whole(grids_[2])};
    const std::array<VkDescriptorBufferInfo, 3> kr{whole(kernels_[0]), whole(kernels_[1]), whole(kernels_[2])};
    const VkDescriptorBufferInfo core = whole(coreImage_), taps = whole(coreTaps_);
    const VkDescriptorImageInfo hdr{VK_NULL_HANDLE, info.hdrView, VK_IMAGE_LAYOUT_GENERAL};
    const auto sb = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    // The grids and the core are reused every frame: the last frame's reads come before these writes.
    VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    barrier.srcAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
    barrier.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1,
                         &barrier, 0, nullptr, 0, nullptr);
    gpu::transitionImage(cmd, info.hdrImage, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pack_.pipeline);
    gpu::pushDescriptors(ctx, cmd, pack_,
                         {gpu::writeImage(0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, &hdr), gpu::writeBuffer(1, sb, &g[0]),
                          gpu::writeBuffer(2, sb, &g[1]), gpu::writeBuffer(3, sb, &g[2]), gpu::writeBuffer(4, sb, &core),
                          gpu::writeBuffer(5, sb, &taps)});
    vkCmdPushConstants(cmd, pack_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
    vkCmdDispatch(cmd, (grid_.width + 7) / 8, (grid_.height + 7) / 8, 1);
    for (int c = 0; c < 3; ++c) plans_[size_t(c)].record(cmd, grids_[size_t(c)], false);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, multiply_.pipeline);
    gpu::pushDescriptors(ctx, cmd, multiply_,
                         {gpu::writeBuffer(0, sb, &g[0]), gpu::writeBuffer(1, sb, &g[1]), gpu::writeBuffer(2, sb, &g[2]),
                          gpu::writeBuffer(3, sb, &kr[0]), gpu::writeBuffer(4, sb, &kr[1]),
                          gpu::writeBuffer(5, sb, &kr[2])});
    vkCmdPushConstants(cmd, multiply_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
    vkCmdDispatch(cmd, uint32_t((uint64_t(grid_.width) * grid_.height + 255) / 256), 1, 1);
    for (int c = 0; c < 3; ++c) plans_[size_t(c)].record(cmd, grids_[size_t(c)], true);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, unpack_.pipeline);
    gpu::pushDescriptors(ctx, cmd, unpack_,
                         {gpu::writeImage(0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, &hdr), gpu::writeBuffer(1, sb, &g[0]),
                          gpu::writeBuffer(2, sb, &g[1]), gpu::writeBuffer(3, sb, &g[2]), gpu::writeBuffer(4, sb, &core)});
    vkCmdPushConstants(cmd, unpack_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
    vkCmdDispatch(cmd, (frame_.width + 7) / 8, (frame_.height + 7) / 8, 1);
    gpu::transitionImage(cmd, info.hdrImage, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
}

std::vector<float> DiffractionPass::readTails(int channel) const {
    const size_t n = size_t(grid_.width) * grid_.height;
    std::vector<float> out(n);
    const auto* c = static_cast<const float*>(grids_[size_t(channel)].mapped);
    for (size_t i = 0; i < n; ++i) out[i] = c[2 * i];
    return out;
}

} // namespace fl::flare_family
