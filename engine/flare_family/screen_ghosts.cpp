#include "flare_family/screen_ghosts.h"

#include "flare/flare_camera.h"
#include "flare_family/starburst.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace fl::flare_family {

void ScreenGhostPass::init(const gpu::Context& ctx, const optics::Lens& lens, const ScreenGhostSettings& settings) {
    ctx_ = &ctx;
    settings_ = settings;
    ghosts_ = paraxialGhosts(lens, settings.wavelengths);
    const int size = settings.apertureTextureSize;
    const std::vector<float> field = flare::apertureField(settings.aperture, size);
    std::vector<uint8_t> bytes(field.size() * sizeof(float));
    std::memcpy(bytes.data(), field.data(), bytes.size());
    field_ = gpu::createTextureWithData(ctx, {{uint32_t(size), uint32_t(size)}, VK_FORMAT_R32_SFLOAT,
                                              VK_IMAGE_USAGE_SAMPLED_BIT}, {bytes}, sizeof(float));
    const std::vector<uint8_t> zero(16, 0);
    dummyStarburst_ = gpu::createTextureWithData(ctx, {{1, 1}, VK_FORMAT_R32G32B32A32_SFLOAT,
                                                       VK_IMAGE_USAGE_SAMPLED_BIT}, {zero}, 16);
    sampler_ = createClampSampler(ctx);
    std::string error;
    if (!createSpritePipeline(ctx, draw_, error)) throw std::runtime_error(error);
    for (auto& b : sprites_)
        b = gpu::createBuffer(ctx, sizeof(gpu::GpuFlareSprite) * size_t(settings.maxSprites),
                              VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::MemoryKind::HostVisible);
}

void ScreenGhostPass::destroy() {
    if (!ctx_) return;
    gpu::destroyImage(*ctx_, field_);
    gpu::destroyImage(*ctx_, dummyStarburst_);
    vkDestroySampler(ctx_->device, sampler_, nullptr);
    gpu::destroyPipeline(*ctx_, draw_);
    for (auto& b : sprites_) gpu::destroyBuffer(*ctx_, b);
    ctx_ = nullptr;
}

void ScreenGhostPass::appendSprites(const FlareSource& s, uint32_t index, const FlareFamilyFrame& frame,
                                    std::vector<gpu::GpuFlareSprite>& out) const {
    if (!s.inFront || (!s.onScreen && !frame.offscreenLights) || (s.isSun && !settings_.includeSun)) return;
    const glm::dvec3 scale = s.irradianceRgb * flare::radiancePerIrradiance(frame.workingFNumber);
    const double edge = 2.0 * flare::kApertureDomain / settings_.apertureTextureSize;
    const double brightest = maxChannel(scale) * 0.0;
    double peakMax = brightest;
    for (const ParaxialGhost& g : ghosts_.ghosts) {
        if (!g.valid || maxChannel(g.peakRgb * scale) < settings_.cullThreshold) continue;
        for (size_t k = 0; k < g.ratio.size(); ++k) {
            const glm::dvec3 color = ghosts_.weights[k] * g.ratio[k] * scale;
            if (maxChannel(color) < settings_.cullThreshold / double(g.ratio.size())) continue;
            peakMax = std::max(peakMax, maxChannel(color));
            const double halfMm = flare::kApertureDomain * ghosts_.stopRadiusMm * g.scale[k];
            gpu::GpuFlareSprite sp;
            // Photograph = sensor rotated by 180 degrees: the stop's image is point-mirrored once more;
            // NDC y points down (docs/FLARE_FAMILY.md).
            sp.centerHalfSize = glm::vec4(glm::vec2(s.ndc * g.centerRatio[k]), float(-2.0 * halfMm / frame.frameWidthMm),
                                          float(2.0 * halfMm / frame.frameHeightMm));
            sp.color = glm::vec4(glm::vec3(color), float(index));
            // kind 0: the iris's image (aperture texture); 3: a lens rim bounds the beam (a disc).
            sp.params = glm::vec4(g.stopLimited[k] ? 0.0f : 3.0f, float(edge), 0.0f, 0.0f);
            sp.farField = glm::vec4(0.0f);
            if (out.size() < size_t(settings_.maxSprites)) out.push_back(sp);
        }
    }
    if (settings_.haloStrength > 0.0 && peakMax > 0.0) {
        // The halo: a ring around the image centre, shifted a little toward the light (not physical).
        gpu::GpuFlareSprite sp;
        const double aspect = frame.frameWidthMm / frame.frameHeightMm;
        const double r = settings_.haloRadius * (1.0 + settings_.haloWidth * 3.0);
        sp.centerHalfSize = glm::vec4(glm::vec2(s.ndc * 0.25), float(r / aspect), float(r));
        const glm::dvec3 tint = s.irradianceRgb / std::max(1e-30, maxChannel(s.irradianceRgb));
        sp.color = glm::vec4(glm::vec3(tint * peakMax * settings_.haloStrength), float(index));
        sp.params = glm::vec4(2.0f, 0.0f, float(settings_.haloRadius / r), float(settings_.haloWidth / r));
        sp.farField = glm::vec4(0.0f);
        if (out.size() < size_t(settings_.maxSprites)) out.push_back(sp);
    }
}

void ScreenGhostPass::record(VkCommandBuffer cmd, const render::HdrPassInfo& info, const FlareFamilyFrame& frame,
                             const LightVisibility& visibility, gpu::GpuTimer& timer) {
    timer.begin(cmd, "screen flares");
    slot_ = (slot_ + 1) % uint32_t(sprites_.size());
    std::vector<gpu::GpuFlareSprite> list;
    for (uint32_t i = 0; i < visibility.sourceCount(); ++i) appendSprites(frame.sources[i], i, frame, list);
    spriteCount_ = uint32_t(list.size());
    if (!list.empty()) std::memcpy(sprites_[slot_].mapped, list.data(), list.size() * sizeof(list[0]));
    drawSprites(*ctx_, cmd, info, draw_, sprites_[slot_], spriteCount_, visibility, field_.view,
                dummyStarburst_.view, sampler_);
    timer.end(cmd);
}

std::vector<gpu::GpuFlareSprite> ScreenGhostPass::lastSprites() const {
    const auto* p = static_cast<const gpu::GpuFlareSprite*>(sprites_[slot_].mapped);
    return std::vector<gpu::GpuFlareSprite>(p, p + spriteCount_);
}

} // namespace fl::flare_family
