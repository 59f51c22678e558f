#pragma once
// The frame: scene passes into a pre-exposed RGBA16F HDR target (sky, meshes), then exposure is already in
// the values and a tone mapper writes the presenter's sRGB image. Owns its pipelines and targets; destroy()
// before the Context. Pipelines can be rebuilt at runtime (shader reload) without losing the old ones on error.

#include "gpu/frame_loop.h"
#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "render/camera.h"
#include "render/mesh.h"
#include "shared.h"

#include <array>
#include <string>
#include <vector>

namespace fl::render {

enum class Tonemapper { PbrNeutral = FL_TONEMAP_PBR_NEUTRAL, AcesFit = FL_TONEMAP_ACES_FIT, Clamp = FL_TONEMAP_CLAMP };

struct SunSky {
    glm::vec3 directionToSunWorld{0.0f, 0.5f, -1.0f};
    double illuminanceLux = 100000.0;
    glm::vec3 colorLinear{1.0f, 0.96f, 0.9f};
    double angularDiameterDeg = 0.53;
    glm::vec3 zenithRadianceNits{2500.0f, 4500.0f, 9000.0f};
    glm::vec3 horizonRadianceNits{9000.0f, 10000.0f, 11000.0f};
};

struct FrameSettings {
    Camera camera;
    SunSky sun;
    double exposure = 1.0;   // scale from luminance to display-referred values (1 / (1.2 * 2^EV100))
    Tonemapper tonemapper = Tonemapper::PbrNeutral;
};

class Renderer {
public:
    static constexpr VkFormat kHdrFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
    static constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

    // Throws std::runtime_error when a shader is missing at start-up.
    void init(gpu::Context& ctx, VkFormat outputFormat);
    void destroy();
    // Rebuilds every pipeline from the SPIR-V folder; keeps the old ones and returns false on failure.
    bool reloadPipelines(std::string& error);

    std::vector<GpuMesh>& meshes() { return meshes_; }
    // Records the whole frame into `cmd`, leaving target.image in target.finalLayout.
    void record(VkCommandBuffer cmd, const gpu::PresentTarget& target, gpu::GpuTimer& timer,
                const FrameSettings& settings);

    // The HDR target of the last frame (pre-exposed linear Rec.709), as RGBA float, top row first.
    std::vector<float> readbackHdr();
    VkExtent2D hdrExtent() const { return hdr_.extent; }

private:
    struct Pipelines {
        gpu::Pipeline sky, mesh, tonemap;
    };
    bool buildPipelines(Pipelines& out, std::string& error);
    void destroyPipelines(Pipelines& p);
    void ensureTargets(VkExtent2D extent);
    gpu::FrameConstants frameConstants(const FrameSettings& s, VkExtent2D extent) const;

    gpu::Context* ctx_ = nullptr;
    VkFormat outputFormat_ = VK_FORMAT_UNDEFINED;
    Pipelines pipelines_;
    gpu::Image hdr_, depth_;
    VkSampler sampler_ = VK_NULL_HANDLE;
    std::array<gpu::Buffer, gpu::FrameLoop::kFramesInFlight> frameUniforms_;
    uint32_t uniformIndex_ = 0;
    std::vector<GpuMesh> meshes_;
};

} // namespace fl::render
