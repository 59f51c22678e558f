#include "flare_family/starburst.h"

#include "core/error.h"
#include "flare_family/fft.h"
#include "gpu/vk_check.h"
#include "optics/spectrum.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>

namespace fl::flare_family {

namespace {
constexpr VkShaderStageFlags kGfx = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;

struct SpectrumPush {
    int32_t n, m, count;
    float texelRad, invNorm, pad0, pad1, pad2;
};
struct FilterPush {
    int32_t m, taps;
    float rotationRad, scaleSpread;
};

void imageBarrier(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to) {
    gpu::transitionImage(cmd, image, from, to);
}
} // namespace

VkSampler createClampSampler(const gpu::Context& ctx) {
    VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    si.magFilter = si.minFilter = VK_FILTER_LINEAR;
    si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER;
    si.borderColor = VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK;
    si.maxLod = 0.0f;
    VkSampler s;
    VK_CHECK(vkCreateSampler(ctx.device, &si, nullptr, &s));
    return s;
}

bool createSpritePipeline(const gpu::Context& ctx, gpu::Pipeline& out, std::string& error) {
    gpu::GraphicsPipelineDesc d;
    d.vertexShader = "screen_ghost_sprite.vert";
    d.fragmentShader = "screen_ghost_sprite.frag";
    d.colorFormats = {render::Renderer::kHdrFormat};
    d.blend = gpu::BlendMode::Additive;
    d.bindings = {gpu::binding(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT),
                  gpu::binding(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT),
                  gpu::binding(2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT),
                  gpu::binding(3, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT),
                  gpu::binding(4, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT)};
    return gpu::createGraphicsPipeline(ctx, d, out, error);
}

void drawSprites(const gpu::Context& ctx, VkCommandBuffer cmd, const render::HdrPassInfo& info,
                 const gpu::Pipeline& pipeline, const gpu::Buffer& sprites, uint32_t count,
                 const LightVisibility& visibility, VkImageView apertureField, VkImageView starburst,
                 VkSampler sampler) {
    if (count == 0) return;
    gpu::beginColorRendering(cmd, info.hdrView, info.extent);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.pipeline);
    VkDescriptorBufferInfo b0{sprites.buffer, 0, VK_WHOLE_SIZE};
    VkDescriptorBufferInfo b1{visibility.sourceBuffer().buffer, 0, VK_WHOLE_SIZE};
    VkDescriptorBufferInfo b2{visibility.visibilityBuffer().buffer, 0, VK_WHOLE_SIZE};
    VkDescriptorImageInfo i3{sampler, apertureField, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkDescriptorImageInfo i4{sampler, starburst, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    gpu::pushDescriptors(ctx, cmd, pipeline,
                         {gpu::writeBuffer(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &b0),
                          gpu::writeBuffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &b1),
                          gpu::writeBuffer(2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &b2),
                          gpu::writeImage(3, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &i3),
                          gpu::writeImage(4, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &i4)});
    vkCmdDraw(cmd, 6, count, 0, 0);
    vkCmdEndRendering(cmd);
}

void StarburstPass::init(const gpu::Context& ctx, const StarburstSettings& settings, double pupilMm) {
    flare::validateAperture(settings.aperture);
    const int n = settings.fftSize;
    if (n < 16 || n > 4096 || (n & (n - 1)) != 0) throwUserError("starburst FFT size must be a power of two 16..4096");
    if (settings.textureSize < 16 || settings.textureSize > 4096) throwUserError("starburst texture size must be 16..4096");
    if (!(pupilMm > 0.0)) throwUserError("starburst: the entrance pupil diameter must be positive");
    if (settings.padding < 1 || settings.padding > 16 || settings.fftSize % settings.padding != 0)
        throwUserError("starburst padding must be 1..16 and divide the FFT size");
    if (!(settings.sizeScale > 0.0)) throwUserError("starburst size scale must be positive");
    ctx_ = &ctx;
    std::string error;
    if (!gpu::createComputePipeline(ctx, "starburst_spectrum.comp",
                                    {gpu::binding(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT),
                                     gpu::binding(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT),
                                     gpu::binding(2, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT)},
                                    sizeof(SpectrumPush), spectrum_, error) ||
        !gpu::createComputePipeline(
            ctx, "starburst_filter.comp",
            {gpu::binding(0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_COMPUTE_BIT),
             gpu::binding(1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_SHADER_STAGE_COMPUTE_BIT)},
            sizeof(FilterPush), filter_, error) ||
        !createSpritePipeline(ctx, draw_, error))
        throw std::runtime_error(error);
    sampler_ = createClampSampler(ctx);
    for (auto& b : sprites_buf_)
        b = gpu::createBuffer(ctx, sizeof(gpu::GpuFlareSprite) * FL_VIS_MAX_SOURCES, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                              gpu::MemoryKind::HostVisible);
    settings_ = settings;
    pupilMm_ = pupilMm;
    build();
}

void StarburstPass::setAperture(const StarburstSettings& settings, double pupilMm) {
    if (settings == settings_ && pupilMm == pupilMm_) return;
    VK_CHECK(vkDeviceWaitIdle(ctx_->device));
    const gpu::Context& ctx = *ctx_;
    destroy();
    init(ctx, settings, pupilMm);
}

void StarburstPass::destroy() {
    if (!ctx_) return;
    gpu::destroyBuffer(*ctx_, fft_);
    for (auto& b : sprites_buf_) gpu::destroyBuffer(*ctx_, b);
    gpu::destroyImage(*ctx_, raw_);
    gpu::destroyImage(*ctx_, filtered_);
    gpu::destroyImage(*ctx_, boundary_);
    vkDestroySampler(ctx_->device, sampler_, nullptr);
    gpu::destroyPipeline(*ctx_, spectrum_);
    gpu::destroyPipeline(*ctx_, filter_);
    gpu::destroyPipeline(*ctx_, draw_);
    ctx_ = nullptr;
}

void StarburstPass::build() {
    const gpu::Context& ctx = *ctx_;
    const int n = settings_.fftSize, m = settings_.textureSize;
    // Transmission of the aperture over [-1.25, 1.25]^2 pupil radii (the field's own soft edge, at least one
    // texel wide) on n / padding samples in the middle of the zero-padded n x n grid.
    const int pad = std::max(1, settings_.padding);
    const int na = n / pad, offset = (n - na) / 2;
    const std::vector<float> field = flare::apertureField(settings_.aperture, na);
    const double texel = 2.0 * flare::kApertureDomain / na;
    const double edge = std::max(settings_.aperture.softness, texel);
    transmission_.assign(size_t(n) * n, 0.0f);
    double sumT2 = 0.0;
    for (int j = 0; j < na; ++j)
        for (int i = 0; i < na; ++i) {
            const float t = float(std::clamp(0.5 - field[size_t(j) * na + i] / edge, 0.0, 1.0));
            transmission_[size_t(j + offset) * n + size_t(i + offset)] = t;
            sumT2 += double(t) * t;
        }
    if (sumT2 <= 0.0) throwUserError("starburst: the aperture is closed");
    buildBoundaryTable(na, offset, texel);
    const VkDeviceSize bytes = VkDeviceSize(n) * n * 2 * sizeof(float);
    fft_ = gpu::createBuffer(ctx, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                                              VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryKind::HostVisible);
    auto* c = static_cast<float*>(fft_.mapped);
    for (size_t i = 0; i < transmission_.size(); ++i) {
        c[2 * i] = transmission_[i];
        c[2 * i + 1] = 0.0f;
    }
    // Wall times of the once-per-aperture work (submitted and waited: on lavapipe the GPU work itself).
    const auto fftStart = std::chrono::steady_clock::now();
    fftForward2D(ctx, fft_, uint32_t(n));
    const auto fftEnd = std::chrono::steady_clock::now();
    fftMs_ = std::chrono::duration<double, std::milli>(fftEnd - fftStart).count();

    // Wavelengths and their RGB weights; the angle of one frequency bin scales exactly with lambda.
    std::vector<double> lambdas = settings_.wavelengthsNm.empty()
                                      ? optics::wavelengthBinsNm(std::max(1, settings_.wavelengths))
                                      : settings_.wavelengthsNm;
    std::vector<glm::dvec3> weights;
    if (settings_.wavelengthsNm.empty()) weights = optics::spectralRgbWeights(lambdas);
    else weights.assign(lambdas.size(), glm::dvec3(1.0 / double(lambdas.size())));
    const double pupilSpanMm = pad * 2.0 * flare::kApertureDomain * 0.5 * pupilMm_; // the grid's width in mm
    std::vector<glm::vec4> table;
    double maxBinRad = 0.0;
    for (size_t k = 0; k < lambdas.size(); ++k) {
        const double binRad = settings_.sizeScale * lambdas[k] * 1e-6 / pupilSpanMm;
        maxBinRad = std::max(maxBinRad, binRad);
        table.emplace_back(glm::vec3(weights[k]), float(binRad));
    }
    halfAngleRad_ = 0.5 * n * maxBinRad;
    // Far field lambda / (4 pi^2 A R) per channel, lambda the channel's weighted wavelength (the pattern's
    // angles scale with sizeScale, its intensity as 1 / sizeScale^2: the coefficient by sizeScale).
    glm::dvec3 lambdaM(0.0);
    for (size_t k = 0; k < lambdas.size(); ++k) lambdaM += weights[k] * (lambdas[k] * 1e-9);
    const double pupilRadiusM = 0.5 * pupilMm_ * 1e-3;
    const double areaRadii2 = sumT2 * texel * texel;
    farCoefficient_ = settings_.sizeScale * lambdaM /
                      (4.0 * std::numbers::pi * std::numbers::pi * areaRadii2 * pupilRadiusM);
    const double texelRad = 2.0 * halfAngleRad_ / m;
    gpu::Buffer lambdaBuffer = gpu::createDeviceBufferWithData(ctx, table.data(), table.size() * sizeof(glm::vec4),
                                                               VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    const VkImageUsageFlags usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                                    VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    raw_ = gpu::createImage2D(ctx, {uint32_t(m), uint32_t(m)}, VK_FORMAT_R32G32B32A32_SFLOAT, usage);
    filtered_ = gpu::createImage2D(ctx, {uint32_t(m), uint32_t(m)}, VK_FORMAT_R32G32B32A32_SFLOAT, usage);
    const uint32_t groups = uint32_t((m + 7) / 8);
    const auto filterStart = std::chrono::steady_clock::now();
    gpu::submitNow(ctx, [&](VkCommandBuffer cmd) {
        imageBarrier(cmd, raw_.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
        imageBarrier(cmd, filtered_.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, spectrum_.pipeline);
        VkDescriptorBufferInfo b0{fft_.buffer, 0, VK_WHOLE_SIZE}, b1{lambdaBuffer.buffer, 0, VK_WHOLE_SIZE};
        VkDescriptorImageInfo i2{VK_NULL_HANDLE, raw_.view, VK_IMAGE_LAYOUT_GENERAL};
        gpu::pushDescriptors(ctx, cmd, spectrum_,
                             {gpu::writeBuffer(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &b0),
                              gpu::writeBuffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &b1),
                              gpu::writeImage(2, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, &i2)});
        const SpectrumPush sp{n, m, int32_t(table.size()), float(texelRad),
                              float(1.0 / (double(n) * n * sumT2)), 0, 0, 0};
        vkCmdPushConstants(cmd, spectrum_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(sp), &sp);
        vkCmdDispatch(cmd, groups, groups, 1);
        imageBarrier(cmd, raw_.image, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, filter_.pipeline);
        VkDescriptorImageInfo f0{sampler_, raw_.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
        VkDescriptorImageInfo f1{VK_NULL_HANDLE, filtered_.view, VK_IMAGE_LAYOUT_GENERAL};
        gpu::pushDescriptors(ctx, cmd, filter_,
                             {gpu::writeImage(0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &f0),
                              gpu::writeImage(1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, &f1)});
        const FilterPush fp{m, std::max(1, settings_.spiralTaps),
                            float(settings_.spiralRotationDeg * std::numbers::pi / 180.0),
                            float(settings_.spiralScaleSpread)};
        vkCmdPushConstants(cmd, filter_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(fp), &fp);
        vkCmdDispatch(cmd, groups, groups, 1);
        imageBarrier(cmd, filtered_.image, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    });
    spectrumFilterMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - filterStart).count();
    gpu::destroyBuffer(ctx, lambdaBuffer);

    // Threshold reference: the mean over the ring at a quarter of the half angle.
    const std::vector<float> img = readTexture(true);
    double sum = 0.0;
    int count = 0;
    for (int j = 0; j < m; ++j)
        for (int i = 0; i < m; ++i) {
            const double r = std::hypot(i + 0.5 - 0.5 * m, j + 0.5 - 0.5 * m) / (0.5 * m);
            if (std::abs(r - 0.25) < 0.02) {
                const float* p = &img[(size_t(j) * m + i) * 4];
                sum += std::max({p[0], p[1], p[2]});
                ++count;
            }
        }
    ringValue_ = count ? sum / count : 0.0;
}

namespace {
// The cumulative table at any phi (whole turns add the total), as the sprite shader reads it.
double boundaryBelow(const std::vector<float>& cumulative, double phi) {
    const int b = int(cumulative.size()) - 1;
    if (b < 1) return 0.0;
    const double twoPi = 2.0 * std::numbers::pi;
    const double turns = std::floor(phi / twoPi);
    const double u = (phi - turns * twoPi) / twoPi * b;
    const int i = std::min(int(u), b - 1);
    const double t = u - i;
    return (1.0 - t) * cumulative[size_t(i)] + t * cumulative[size_t(i) + 1] + turns * cumulative[size_t(b)];
}
} // namespace

// The boundary's length per normal direction, counted at phi and phi + pi (the far field in direction phi
// comes from both: |F(k)| = |F(-k)|). A procedural aperture (star-shaped about its centre) is walked exactly:
// its edge found by bisection of the field along 8192 rays from the centre, each segment of the polyline adding
// its length at its outward normal. An aperture image has only its grid: there each texel's |grad t| dA is
// boundary length and -grad t its normal (a staircase edge leans its normals toward the grid's axes, so the
// spikes of an image's straight edges are less exact).
void StarburstPass::buildBoundaryTable(int na, int offset, double texelRadii) {
    const int n = settings_.fftSize, bins = kBoundaryBins;
    const double twoPi = 2.0 * std::numbers::pi, binRad = twoPi / bins;
    std::vector<double> density(size_t(bins), 0.0);
    auto t = [&](int i, int j) { return double(transmission_[size_t(j + offset) * n + size_t(i + offset)]); };
    auto add = [&](double phi, double length) {
        double u = phi / binRad - 0.5;
        u -= std::floor(u / bins) * bins;
        const int i0 = int(u) % bins;
        const double f = u - std::floor(u);
        density[size_t(i0)] += (1.0 - f) * length;
        density[size_t((i0 + 1) % bins)] += f * length;
    };
    if (settings_.aperture.imagePath.empty()) {
        const int rays = 8192;
        std::vector<glm::dvec2> boundary(static_cast<size_t>(rays));
        for (int k = 0; k < rays; ++k) {
            const double psi = twoPi * k / rays;
            const glm::dvec2 dir(std::cos(psi), std::sin(psi));
            double inside = 0.0, outside = flare::kApertureDomain * 1.5;
            for (int it = 0; it < 48; ++it) {
                const double mid = 0.5 * (inside + outside);
                (flare::apertureFieldAt(settings_.aperture, mid * dir.x, mid * dir.y) < 0.0 ? inside : outside) = mid;
            }
            boundary[size_t(k)] = 0.5 * (inside + outside) * dir;
        }
        for (int k = 0; k < rays; ++k) {
            const glm::dvec2 d = boundary[size_t((k + 1) % rays)] - boundary[size_t(k)];
            const double length = glm::length(d);
            if (length <= 0.0) continue;
            const double phi = std::atan2(-d.x, d.y); // counter-clockwise walk: outward normal (d.y, -d.x)
            add(phi, length);
            add(phi + std::numbers::pi, length);
        }
    }
    for (int j = 1; j + 1 < na && !settings_.aperture.imagePath.empty(); ++j)
        for (int i = 1; i + 1 < na; ++i) {
            const double gx = 0.5 * (t(i + 1, j) - t(i - 1, j)), gy = 0.5 * (t(i, j + 1) - t(i, j - 1));
            const double g = std::hypot(gx, gy);
            if (g <= 0.0) continue;
            const double length = g * texelRadii; // |grad t| (per radius: g / texel) times the texel's area
            const double phi = std::atan2(-gy, -gx);
            add(phi, length);
            add(phi + std::numbers::pi, length);
        }
    boundaryCumulative_.assign(size_t(bins) + 1, 0.0f);
    double sum = 0.0;
    for (int i = 0; i < bins; ++i) {
        sum += density[size_t(i)];
        boundaryCumulative_[size_t(i) + 1] = float(sum);
    }
    // The peak of c averaged over the spiral's rotation (at least two bins): the brightest spike's level.
    const double a = std::max(smoothingRad(), 2.0 * binRad);
    boundaryPeak_ = 0.0;
    for (int i = 0; i < bins; ++i) {
        const double phi = (i + 0.5) * binRad;
        boundaryPeak_ = std::max(boundaryPeak_, (boundaryBelow(boundaryCumulative_, phi + a) -
                                                 boundaryBelow(boundaryCumulative_, phi - a)) / (2.0 * a));
    }
    // The texture: C and its integral CC (trapezoids of the piecewise linear C), as the shader's
    // boundaryCumulative reads them.
    std::vector<float> texels(2 * (size_t(bins) + 1));
    double cc = 0.0;
    for (int i = 0; i <= bins; ++i) {
        if (i > 0) cc += 0.5 * (double(boundaryCumulative_[size_t(i) - 1]) + boundaryCumulative_[size_t(i)]) * binRad;
        texels[2 * size_t(i)] = boundaryCumulative_[size_t(i)];
        texels[2 * size_t(i) + 1] = float(cc);
    }
    std::vector<uint8_t> bytes(texels.size() * sizeof(float));
    std::memcpy(bytes.data(), texels.data(), bytes.size());
    boundary_ = gpu::createTextureWithData(*ctx_, {{uint32_t(bins + 1), 1}, VK_FORMAT_R32G32_SFLOAT, VK_IMAGE_USAGE_SAMPLED_BIT},
                                           {bytes}, 2 * sizeof(float));
}

double StarburstPass::spriteHalfAngleRad(const glm::dvec3& color) const {
    const double peak = maxChannel(color * farCoefficient_) * boundaryPeak_;
    // 10 % past the threshold's angle: the sprite's outermost pixels, not only its edge, lie below it.
    return 1.1 * std::cbrt(std::max(0.0, peak) / settings_.threshold);
}

std::vector<float> StarburstPass::readPowerSpectrum() const {
    const int n = settings_.fftSize;
    std::vector<float> p(size_t(n) * n);
    const auto* c = static_cast<const float*>(fft_.mapped);
    for (size_t i = 0; i < p.size(); ++i) p[i] = c[2 * i] * c[2 * i] + c[2 * i + 1] * c[2 * i + 1];
    return p;
}

std::vector<float> StarburstPass::readTexture(bool filtered) const {
    const int m = settings_.textureSize;
    const std::vector<uint8_t> bytes = gpu::readbackImage(*ctx_, filtered ? filtered_.image : raw_.image,
                                                          VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                                                          {uint32_t(m), uint32_t(m)}, 16);
    std::vector<float> out(size_t(m) * m * 4);
    std::memcpy(out.data(), bytes.data(), out.size() * sizeof(float));
    return out;
}

void StarburstPass::record(VkCommandBuffer cmd, const render::HdrPassInfo& info, const FlareFamilyFrame& frame,
                           const LightVisibility& visibility, gpu::GpuTimer& timer) {
    timer.begin(cmd, "starburst");
    slot_ = (slot_ + 1) % uint32_t(sprites_buf_.size());
    auto* out = static_cast<gpu::GpuFlareSprite*>(sprites_buf_[slot_].mapped);
    sprites_ = 0;
    const double textureTan = std::tan(halfAngleRad_);
    const double pixelRad = 2.0 * frame.tanHalfFovX / std::max(1u, info.extent.width);
    // A sprite never needs to reach much past the frame from wherever its source lies.
    const double maxTan = 4.0 * std::max(frame.tanHalfFovX, frame.tanHalfFovY);
    const float smoothing = float(smoothingRad());
    for (uint32_t i = 0; i < visibility.sourceCount(); ++i) {
        const FlareSource& s = frame.sources[i];
        if (!s.inFront || (!s.onScreen && !frame.offscreenLights)) continue;
        if (!drawSourcesInFrame_ && s.isSun && frame.sunDiscInFrame) continue;
        const glm::dvec3 color = s.irradianceRgb * settings_.intensity;
        if (maxChannel(color) * ringValue_ < settings_.threshold) continue;
        gpu::GpuFlareSprite& sp = out[sprites_++];
        const double t = std::min(std::tan(std::min(spriteHalfAngleRad(color), 1.4)), maxTan);
        // Texture row 0 at -halfAngle in y (lens y up): NDC y points down, so the sprite's y is negated.
        sp.centerHalfSize = glm::vec4(glm::vec2(s.ndc), float(t / frame.tanHalfFovX), float(-t / frame.tanHalfFovY));
        sp.color = glm::vec4(glm::vec3(color), float(i));
        sp.params = glm::vec4(1.0f, float(textureTan / t), float(t), float(pixelRad));
        sp.farField = glm::vec4(glm::vec3(farCoefficient_), smoothing);
    }
    drawSprites(*ctx_, cmd, info, draw_, sprites_buf_[slot_], sprites_, visibility, boundary_.view, filtered_.view,
                sampler_);
    timer.end(cmd);
}

} // namespace fl::flare_family
