#include "flare_family/diffraction.h"

#include "core/error.h"
#include "diffraction_shared.h"
#include "gpu/barriers.h"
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
    psf.smoothingRad = starburst.smoothingRad();
    const std::vector<float>& table = starburst.boundaryTable();
    const int b = int(table.size()) - 1;
    const double binRad = 2.0 * std::numbers::pi / b;
    psf.c.assign(table.begin(), table.end());
    psf.cc.assign(table.size(), 0.0);
    for (int i = 1; i <= b; ++i) // trapezoids of the piecewise linear C, as the starburst's texture holds them
        psf.cc[size_t(i)] = psf.cc[size_t(i) - 1] + 0.5 * (psf.c[size_t(i) - 1] + psf.c[size_t(i)]) * binRad;
    return psf;
}

// One level's grid for a frame of w x h whose kernel reaches `reach` pixels each way: the smallest sizes
// >= w + reach, h + reach whose factors are 2, 3, 5, 7 (VkFFT's radices).
VkExtent2D gridFor(VkExtent2D frame, VkExtent2D reach) {
    return {smoothAtLeast(frame.width + reach.width), smoothAtLeast(frame.height + reach.height)};
}

} // namespace

void DiffractionPass::init(const gpu::Context& ctx) {
    ctx_ = &ctx;
    const auto cs = VK_SHADER_STAGE_COMPUTE_BIT;
    auto buffers = [&](uint32_t first, uint32_t count) {
        std::vector<VkDescriptorSetLayoutBinding> b;
        for (uint32_t i = 0; i < count; ++i) b.push_back(gpu::binding(first + i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs));
        return b;
    };
    auto withImage = [&](std::vector<VkDescriptorSetLayoutBinding> b) {
        b.insert(b.begin(), gpu::binding(0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, cs));
        return b;
    };
    std::string error;
    const uint32_t push = sizeof(gpu::GpuDiffractionPush);
    if (!gpu::createComputePipeline(ctx, "diffraction_pack.comp", withImage(buffers(1, 5)), push, pack_, error) ||
        !gpu::createComputePipeline(ctx, "diffraction_downsample.comp", withImage(buffers(1, 3)), push, downsample_,
                                    error) ||
        !gpu::createComputePipeline(ctx, "diffraction_multiply.comp", buffers(0, 6), push, multiply_, error) ||
        !gpu::createComputePipeline(ctx, "diffraction_unpack.comp", withImage(buffers(1, 7)), push, unpack_, error))
        throw std::runtime_error(error);
}

void DiffractionPass::destroyLevel(Level& level) {
    for (FftPlan2D& p : level.plans) p.destroy();
    for (gpu::Buffer& b : level.grids) gpu::destroyBuffer(*ctx_, b);
    for (gpu::Buffer& b : level.kernels) gpu::destroyBuffer(*ctx_, b);
    level.frame = level.grid = {};
}

void DiffractionPass::destroyBuffers() {
    destroyLevel(near_);
    destroyLevel(far_);
    gpu::destroyBuffer(*ctx_, coreImage_);
    gpu::destroyBuffer(*ctx_, coreTaps_);
    frame_ = {};
    key_ = {};
}

void DiffractionPass::destroy() {
    if (!ctx_) return;
    destroyBuffers();
    gpu::destroyPipeline(*ctx_, pack_);
    gpu::destroyPipeline(*ctx_, downsample_);
    gpu::destroyPipeline(*ctx_, multiply_);
    gpu::destroyPipeline(*ctx_, unpack_);
    ctx_ = nullptr;
}

void DiffractionPass::allocate(Level& level, VkExtent2D frame, VkExtent2D grid) {
    level.frame = frame;
    level.grid = grid;
    const VkDeviceSize bytes = VkDeviceSize(grid.width) * grid.height * 2 * sizeof(float);
    const VkBufferUsageFlags usage =
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    for (int c = 0; c < 3; ++c) {
        level.grids[size_t(c)] = gpu::createBuffer(*ctx_, bytes, usage, gpu::MemoryKind::HostVisible);
        level.kernels[size_t(c)] = gpu::createBuffer(*ctx_, bytes, usage, gpu::MemoryKind::HostVisible);
    }
    for (int c = 0; c < 3; ++c) level.plans[size_t(c)].create(*ctx_, level.grids[size_t(c)], grid.width, grid.height);
}

void DiffractionPass::ensure(const render::HdrPassInfo& info, const FlareFamilyFrame& frame,
                             const StarburstPass& starburst) {
    const double smoothingRad = starburst.smoothingRad();
    const Key key{info.extent.width, info.extent.height, frame.tanHalfFovX, frame.tanHalfFovY,
                  starburst.halfAngleRad(), starburst.boundaryPeak(), smoothingRad, starburst.farFieldCoefficient()};
    if (key == key_) return;
    VK_CHECK(vkDeviceWaitIdle(ctx_->device));
    // The near reach R (pixels): past the texture's part of the PSF (the far field alone from BLEND_END of its
    // radius on), and where a spike, widened by the spiral's rotation to r * smoothing / sqrt(3) rms at r
    // pixels, is at least as wide as the coarse level's blur (s / sqrt(12) for the block sum and s / sqrt(6)
    // for the bilinear upsampling: s / 2 rms). No rotation: spikes stay a pixel wide, one level.
    const VkExtent2D extent = info.extent;
    const double s = FL_DIFFRACTION_FAR_SCALE;
    const double pxRad = std::min(2.0 * frame.tanHalfFovX / extent.width, 2.0 * frame.tanHalfFovY / extent.height);
    const double texturePx = FL_STARBURST_BLEND_END * std::tan(starburst.halfAngleRad()) / pxRad;
    const double blurInnerPx = smoothingRad > 0.0 ? std::sqrt(3.0) * 0.5 * s / smoothingRad : 1e30;
    const double reachPx = std::max(1.25 * texturePx, blurInnerPx) + FL_DIFFRACTION_TAPER_PX;
    const bool two = reachPx < 0.5 * std::max(extent.width, extent.height);
    VkExtent2D nearGrid, farFrame{}, farGrid{};
    if (two) {
        const uint32_t r = uint32_t(std::ceil(reachPx));
        nearGrid = gridFor(extent, {r, r});
        farFrame = {uint32_t(std::ceil(extent.width / s)), uint32_t(std::ceil(extent.height / s))};
        farGrid = gridFor(farFrame, farFrame);
    } else {
        nearGrid = gridFor(extent, extent);
    }
    if (extent.width != frame_.width || extent.height != frame_.height || nearGrid.width != near_.grid.width ||
        nearGrid.height != near_.grid.height || farGrid.width != far_.grid.width || farGrid.height != far_.grid.height) {
        destroyBuffers();
        const VkDeviceSize nearBytes = VkDeviceSize(nearGrid.width) * nearGrid.height * 2 * sizeof(float);
        const VkDeviceSize farBytes = VkDeviceSize(farGrid.width) * farGrid.height * 2 * sizeof(float);
        const VkDeviceSize coreBytes = VkDeviceSize(extent.width) * extent.height * 4 * sizeof(float);
        const VkDeviceSize limit = ctx_->properties.limits.maxStorageBufferRange;
        if (std::max({nearBytes, farBytes, coreBytes}) > limit)
            throwUserError("--flare diffraction: a " + std::to_string(extent.width) + "x" +
                           std::to_string(extent.height) + " frame needs an FFT grid of " +
                           std::to_string(nearGrid.width) + "x" + std::to_string(nearGrid.height) + " (" +
                           std::to_string(nearBytes >> 20) + " MiB each) and a core buffer of " +
                           std::to_string(coreBytes >> 20) + " MiB, past this device's maxStorageBufferRange (" +
                           std::to_string(limit >> 20) + " MiB): use a smaller --width/--height");
        frame_ = extent;
        allocate(near_, extent, nearGrid);
        if (two) allocate(far_, farFrame, farGrid);
        const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                                         VK_BUFFER_USAGE_TRANSFER_DST_BIT;
        coreImage_ = gpu::createBuffer(*ctx_, coreBytes, usage, gpu::MemoryKind::DeviceLocal);
        coreTaps_ = gpu::createBuffer(*ctx_, FL_DIFFRACTION_CORE_TAPS * sizeof(glm::vec4), usage,
                                      gpu::MemoryKind::HostVisible);
    }
    nearReachPx_ = two ? reachPx : double(std::max(extent.width, extent.height));
    buildKernel(frame, starburst);
    key_ = key;
}

void DiffractionPass::buildKernel(const FlareFamilyFrame& frame, const StarburstPass& starburst) {
    const Psf psf = psfOf(starburst);
    const double pxX = 2.0 * frame.tanHalfFovX / frame_.width, pxY = 2.0 * frame.tanHalfFovY / frame_.height;
    const double texel = 2.0 * psf.textureTan / psf.m;
    const int r = FL_DIFFRACTION_CORE_RADIUS;
    const bool two = twoLevels();
    // The integral of I over the box (bx x by, tan units) centred on (tx, ty): supersampled (spacing at most a
    // texel) where the box reaches the texture, else one sample (the far field convolves itself with the
    // box's width).
    auto boxIntegral = [&](double tx, double ty, double bx, double by) {
        const double nearest = std::hypot(std::max(0.0, std::abs(tx) - 0.5 * bx), std::max(0.0, std::abs(ty) - 0.5 * by));
        if (nearest >= psf.textureTan) return psf.value(tx, ty, bx) * (bx * by);
        const int sx = std::clamp(int(std::ceil(bx / texel)), 1, 256), sy = std::clamp(int(std::ceil(by / texel)), 1, 256);
        const double ex = bx / sx, ey = by / sy;
        glm::dvec3 w(0.0);
        for (int b = 0; b < sy; ++b)
            for (int a = 0; a < sx; ++a)
                w += psf.value(tx + (a + 0.5) * ex - 0.5 * bx, ty + (b + 0.5) * ey - 0.5 * by, ex);
        return w * (ex * ey);
    };
    // The near level's share of the kernel at `rPx` pixels: 1 inside, falling to 0 over the taper to R.
    const double reach = nearReachPx_;
    auto nearShare = [&](double rPx) {
        return two ? 1.0 - smoothstep(reach - FL_DIFFRACTION_TAPER_PX, reach, rPx) : 1.0;
    };
    // Filled into each level's grid (the plan's own buffer), transformed there, then copied to its place.
    std::array<float*, 3> nearK, farK{};
    for (int c = 0; c < 3; ++c) {
        nearK[size_t(c)] = static_cast<float*>(near_.grids[size_t(c)].mapped);
        std::memset(nearK[size_t(c)], 0, near_.grids[size_t(c)].size);
        if (two) {
            farK[size_t(c)] = static_cast<float*>(far_.grids[size_t(c)].mapped);
            std::memset(farK[size_t(c)], 0, far_.grids[size_t(c)].size);
        }
    }
    core_.assign(FL_DIFFRACTION_CORE_TAPS, glm::vec4(0.0f));
    glm::dvec3 sum(0.0);
    const int nx = int(near_.grid.width), ny = int(near_.grid.height);
    // Offsets over the whole grid (one level: index i is offset i, or i - n from n / 2 on), or to R (two: the
    // window is 0 past it; the grid holds w + R, so no offset wraps onto the frame).
    const int reachInt = int(std::ceil(reach));
    const int x0 = two ? -std::min(reachInt, nx / 2 - 1) : nx / 2 - nx, x1 = two ? -x0 : nx / 2 - 1;
    const int y0 = two ? -std::min(reachInt, ny / 2 - 1) : ny / 2 - ny, y1 = two ? -y0 : ny / 2 - 1;
    for (int dy = y0; dy <= y1; ++dy)
        for (int dx = x0; dx <= x1; ++dx) {
            const double share = nearShare(std::hypot(double(dx), double(dy)));
            if (share <= 0.0) continue;
            // Frame rows run down, the lens's y up.
            const glm::dvec3 w = boxIntegral(dx * pxX, -dy * pxY, pxX, pxY) * share;
            sum += w;
            if (std::abs(dx) <= r && std::abs(dy) <= r) {
                core_[size_t((dy + r) * (2 * r + 1) + dx + r)] = glm::vec4(glm::vec3(w), 0.0f);
                continue;
            }
            const size_t i = size_t((dy + ny) % ny) * size_t(nx) + size_t((dx + nx) % nx);
            for (int c = 0; c < 3; ++c) nearK[size_t(c)][2 * i] = float(w[c]);
        }
    if (two) {
        const double s = FL_DIFFRACTION_FAR_SCALE;
        const int fx = int(far_.grid.width), fy = int(far_.grid.height);
        for (int j = 0; j < fy; ++j) {
            const int by = j < fy / 2 ? j : j - fy;
            for (int i = 0; i < fx; ++i) {
                const int bx = i < fx / 2 ? i : i - fx;
                const double share = 1.0 - nearShare(s * std::hypot(double(bx), double(by)));
                if (share <= 0.0) continue;
                const glm::dvec3 w = boxIntegral(bx * s * pxX, -by * s * pxY, s * pxX, s * pxY) * share;
                sum += w;
                for (int c = 0; c < 3; ++c) farK[size_t(c)][2 * (size_t(j) * fx + size_t(i))] = float(w[c]);
            }
        }
    }
    kernelIntegral_ = sum;
    // Normalised per channel over both levels: energy is conserved (the PSF's part past the grid,
    // kernelIntegral's shortfall, is spread over the grid's).
    const glm::dvec3 norm(sum.x > 0 ? 1.0 / sum.x : 0.0, sum.y > 0 ? 1.0 / sum.y : 0.0, sum.z > 0 ? 1.0 / sum.z : 0.0);
    for (glm::vec4& t : core_) t = glm::vec4(glm::dvec3(t) * norm, 0.0f);
    std::memcpy(coreTaps_.mapped, core_.data(), core_.size() * sizeof(glm::vec4));
    auto scale = [&](const Level& level, const std::array<float*, 3>& k) {
        const size_t n = size_t(level.grid.width) * level.grid.height;
        for (int c = 0; c < 3; ++c)
            for (size_t i = 0; i < n; ++i) k[size_t(c)][2 * i] = float(k[size_t(c)][2 * i] * norm[c]);
    };
    scale(near_, nearK);
    if (two) scale(far_, farK);
    gpu::submitNow(*ctx_, [&](VkCommandBuffer cmd) {
        for (const Level* level : {&near_, &far_}) {
            if (level->grid.width == 0) continue;
            for (int c = 0; c < 3; ++c) {
                level->plans[size_t(c)].record(cmd, level->grids[size_t(c)], false);
                gpu::memoryBarrier(cmd, gpu::MemoryUse::ComputeWrite, gpu::MemoryUse::TransferRead);
                const VkBufferCopy copy{0, 0, level->grids[size_t(c)].size};
                vkCmdCopyBuffer(cmd, level->grids[size_t(c)].buffer, level->kernels[size_t(c)].buffer, 1, &copy);
            }
        }
        gpu::memoryBarrier(cmd, gpu::MemoryUse::TransferWrite, gpu::MemoryUse::ComputeRead);
    });
}

void DiffractionPass::record(VkCommandBuffer cmd, const render::HdrPassInfo& info, const FlareFamilyFrame& frame,
                             const StarburstPass& starburst, gpu::GpuTimer& timer) {
    ensure(info, frame, starburst); // before the scope: rebuilding waits for the device
    timer.begin(cmd, "diffraction");
    recordConvolution(cmd, info, frame, starburst);
    timer.end(cmd);
}

void DiffractionPass::recordLevel(VkCommandBuffer cmd, const Level& level, bool inverse) const {
    if (level.grid.width == 0) return;
    for (int c = 0; c < 3; ++c) level.plans[size_t(c)].record(cmd, level.grids[size_t(c)], inverse);
}

void DiffractionPass::recordConvolution(VkCommandBuffer cmd, const render::HdrPassInfo& info,
                                        const FlareFamilyFrame& frame, const StarburstPass& starburst) {
    ensure(info, frame, starburst);
    const gpu::Context& ctx = *ctx_;
    const bool two = twoLevels();
    const glm::uvec4 farSize(far_.frame.width, far_.frame.height, far_.grid.width, far_.grid.height);
    const gpu::GpuDiffractionPush push{glm::uvec4(frame_.width, frame_.height, near_.grid.width, near_.grid.height),
                                       farSize};
    const gpu::GpuDiffractionPush farPush{glm::uvec4(frame_.width, frame_.height, far_.grid.width, far_.grid.height),
                                          farSize};
    auto whole = [](const gpu::Buffer& b) { return VkDescriptorBufferInfo{b.buffer, 0, VK_WHOLE_SIZE}; };
    auto three = [&](const std::array<gpu::Buffer, 3>& b) {
        return std::array<VkDescriptorBufferInfo, 3>{whole(b[0]), whole(b[1]), whole(b[2])};
    };
    const auto g = three(near_.grids), kr = three(near_.kernels);
    // With one level the unpack's far bindings hold the near grids (not read: push.far is zero).
    const auto fg = two ? three(far_.grids) : g, fk = three(far_.kernels);
    const VkDescriptorBufferInfo core = whole(coreImage_), taps = whole(coreTaps_);
    const VkDescriptorImageInfo hdr{VK_NULL_HANDLE, info.hdrView, VK_IMAGE_LAYOUT_GENERAL};
    const auto sb = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    // The grids and the core are reused every frame: the last frame's reads come before these writes.
    const gpu::MemoryUses compute = gpu::MemoryUse::ComputeRead | gpu::MemoryUse::ComputeWrite;
    gpu::memoryBarrier(cmd, compute, compute);
    gpu::transitionImage(cmd, info.hdrImage, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pack_.pipeline);
    gpu::pushDescriptors(ctx, cmd, pack_,
                         {gpu::writeImage(0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, &hdr), gpu::writeBuffer(1, sb, &g[0]),
                          gpu::writeBuffer(2, sb, &g[1]), gpu::writeBuffer(3, sb, &g[2]), gpu::writeBuffer(4, sb, &core),
                          gpu::writeBuffer(5, sb, &taps)});
    vkCmdPushConstants(cmd, pack_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
    vkCmdDispatch(cmd, (near_.grid.width + 7) / 8, (near_.grid.height + 7) / 8, 1);
    if (two) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, downsample_.pipeline);
        gpu::pushDescriptors(ctx, cmd, downsample_,
                             {gpu::writeImage(0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, &hdr), gpu::writeBuffer(1, sb, &fg[0]),
                              gpu::writeBuffer(2, sb, &fg[1]), gpu::writeBuffer(3, sb, &fg[2])});
        vkCmdPushConstants(cmd, downsample_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
        vkCmdDispatch(cmd, (far_.grid.width + 7) / 8, (far_.grid.height + 7) / 8, 1);
    }
    recordLevel(cmd, near_, false);
    recordLevel(cmd, far_, false);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, multiply_.pipeline);
    auto multiply = [&](const std::array<VkDescriptorBufferInfo, 3>& grids,
                        const std::array<VkDescriptorBufferInfo, 3>& kernels, const gpu::GpuDiffractionPush& p) {
        gpu::pushDescriptors(ctx, cmd, multiply_,
                             {gpu::writeBuffer(0, sb, &grids[0]), gpu::writeBuffer(1, sb, &grids[1]),
                              gpu::writeBuffer(2, sb, &grids[2]), gpu::writeBuffer(3, sb, &kernels[0]),
                              gpu::writeBuffer(4, sb, &kernels[1]), gpu::writeBuffer(5, sb, &kernels[2])});
        vkCmdPushConstants(cmd, multiply_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(p), &p);
        vkCmdDispatch(cmd, uint32_t((uint64_t(p.size.z) * p.size.w + 255) / 256), 1, 1);
    };
    multiply(g, kr, push);
    if (two) multiply(fg, fk, farPush);
    recordLevel(cmd, near_, true);
    recordLevel(cmd, far_, true);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, unpack_.pipeline);
    gpu::pushDescriptors(ctx, cmd, unpack_,
                         {gpu::writeImage(0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, &hdr), gpu::writeBuffer(1, sb, &g[0]),
                          gpu::writeBuffer(2, sb, &g[1]), gpu::writeBuffer(3, sb, &g[2]), gpu::writeBuffer(4, sb, &core),
                          gpu::writeBuffer(5, sb, &fg[0]), gpu::writeBuffer(6, sb, &fg[1]),
                          gpu::writeBuffer(7, sb, &fg[2])});
    vkCmdPushConstants(cmd, unpack_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
    vkCmdDispatch(cmd, (frame_.width + 7) / 8, (frame_.height + 7) / 8, 1);
    gpu::transitionImage(cmd, info.hdrImage, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
}

double DiffractionPass::lightPastFrame(int channel) const {
    double past = 0.0;
    for (const Level* level : {&near_, &far_}) {
        if (level->grid.width == 0) continue;
        const auto* c = static_cast<const float*>(level->grids[size_t(channel)].mapped);
        for (uint32_t y = 0; y < level->grid.height; ++y)
            for (uint32_t x = 0; x < level->grid.width; ++x)
                if (x >= level->frame.width || y >= level->frame.height)
                    past += c[2 * (size_t(y) * level->grid.width + x)];
    }
    return past;
}

} // namespace fl::flare_family
