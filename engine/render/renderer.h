#pragma once
// The frame: scene passes into a pre-exposed RGBA16F HDR target (sky, meshes), then exposure is already in
// the values and a tone mapper writes the presenter's sRGB image. Owns its pipelines and targets; destroy()
// before the Context. Pipelines can be rebuilt at runtime (shader reload) without losing the old ones on error.

#include "gpu/frame_loop.h"
#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "render/camera.h"
#include "render/gpu_scene.h"
#include "render/mesh.h"
#include "overlay/overlay.h"
#include "shared.h"

#include <array>
#include <map>
#include <functional>
#include <string>
#include <cstdint>
#include <vector>

namespace fl::render {

enum class Tonemapper { PbrNeutral = FL_TONEMAP_PBR_NEUTRAL, AcesFit = FL_TONEMAP_ACES_FIT, Clamp = FL_TONEMAP_CLAMP };

struct SunSky {
    glm::vec3 directionToSunWorld{0.0f, 0.5f, -1.0f};
    double illuminanceLux = 100000.0;
    glm::vec3 colorLinear{1.0f, 0.96f, 0.9f};
    double angularDiameterDeg = 0.53;
    // Fraction of the disc the camera sees past the scene (render/sun_visibility.h), set per frame by whoever
    // knows the geometry; the sun's flare parts (ghosts, starburst, sprites) all scale by it.
    double visibleFraction = 1.0;
    glm::vec3 zenithRadianceNits{2500.0f, 4500.0f, 9000.0f};
    glm::vec3 horizonRadianceNits{9000.0f, 10000.0f, 11000.0f};
};

enum class Falloff { Physical = FL_FALLOFF_PHYSICAL, Clamped = FL_FALLOFF_CLAMPED };
enum class SceneLayer {
    Beauty = FL_LAYER_BEAUTY,
    DirectDiffuse = FL_LAYER_DIRECT_DIFFUSE,
    DirectSpecular = FL_LAYER_DIRECT_SPECULAR,
    Emission = FL_LAYER_EMISSION,
    Ambient = FL_LAYER_AMBIENT,
};

struct FrameSettings {
    Camera camera;
    SunSky sun;
    double ev100 = 15.0;
    double exposure = 1.0;   // scale from luminance to display-referred values (1 / (1.2 * 2^EV100))
    Tonemapper tonemapper = Tonemapper::PbrNeutral;
    Falloff falloff = Falloff::Physical;
    double clampedEpsilonMeters = 1.0; // the games-era clamped 1 / (d + e)^2
    SceneLayer layer = SceneLayer::Beauty;
    bool multiscatter = true;
    bool ambient = true;
    bool shadows = true;
    bool sky = true;          // false: a black background (light-unit tests)
    int sunLight = -1;        // index into the scene's lights that casts the shadow map (-1: none)
};

// What a pass drawn over the scene (the lens flare) gets: the HDR target as a colour attachment.
struct HdrPassInfo {
    VkImage hdrImage;
    VkImageView hdrView;     // in COLOR_ATTACHMENT_OPTIMAL
    VkImageView depthView;   // in DEPTH_ATTACHMENT_OPTIMAL (reverse Z)
    VkExtent2D extent;
    VkBuffer frameUniform;   // FrameConstants
    const gpu::FrameConstants* frame;
};
using HdrPass = std::function<void(VkCommandBuffer, const HdrPassInfo&, gpu::GpuTimer&)>;

// What a pass drawn over the tone-mapped frame (before the overlay) gets: the output attachment is bound
// (the presenter's format), the HDR target can be sampled (SHADER_READ_ONLY_OPTIMAL).
struct DisplayPassInfo {
    VkImageView hdrView;
    VkExtent2D extent;
    VkBuffer frameUniform;   // FrameConstants
};
using DisplayPass = std::function<void(VkCommandBuffer, const DisplayPassInfo&)>;

// The HDR target's texels (RGBA half floats, kHdrFormat) as floats.
std::vector<float> hdrPixelsFromHalves(const uint16_t* halves, size_t count);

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
    // The glTF scene to draw (not owned; nullptr: only the demo meshes). Makes the scene shader's variants its
    // draws use; throws std::runtime_error where one fails to build.
    void setScene(GpuScene* scene);
    VkDescriptorSetLayout textureSetLayout() const { return textureSetLayout_; }
    // Drawn over the tone-mapped frame (not owned; nullptr or empty: no overlay).
    void setOverlay(const overlay::OverlayBuilder* overlay) { overlay_ = overlay; }
    // Passes drawn into the HDR target after the scene, before tone mapping (lens flare).
    void setHdrPasses(std::vector<HdrPass> passes) { hdrPasses_ = std::move(passes); }
    const std::vector<HdrPass>& hdrPasses() const { return hdrPasses_; }
    // Drawn over the tone-mapped frame, before the overlay (the viewer's reference comparison); {}: none.
    void setDisplayPass(DisplayPass pass) { displayPass_ = std::move(pass); }
    // Records the whole frame into `cmd`, leaving target.image in target.finalLayout.
    void record(VkCommandBuffer cmd, const gpu::PresentTarget& target, gpu::GpuTimer& timer,
                const FrameSettings& settings);

    // The HDR target of the last frame (pre-exposed linear Rec.709), as RGBA float, top row first.
    std::vector<float> readbackHdr();
    VkExtent2D hdrExtent() const { return hdr_.extent; }

private:
    struct Pipelines {
        gpu::Pipeline sky, mesh, tonemap, shadow, overlay;
        // The scene shader's variants by pbrVariantKey: blended or not, the materials and lights from uniform
        // buffers (GpuScene::uniformTables) or storage buffers, the texture slots the draw's material uses and
        // whether any light has an IES profile (pbr.frag's specialization constants). Those the scene's draws
        // use, made when the scene is set and again with every pipeline (buildScenePipelines), never while a
        // frame is recorded.
        std::map<uint32_t, gpu::Pipeline> pbr;
    };
    static uint32_t pbrVariantKey(bool blend, bool uniformTables, uint32_t textureSlots, bool ies);
    static gpu::GraphicsPipelineDesc pbrPipelineDesc(uint32_t key, VkDescriptorSetLayout textureSetLayout);
    uint32_t pbrVariantKey(const SceneDraw& draw) const;
    // Adds to p.pbr the variants scene_'s draws use that it lacks; false and `error` where one fails to build.
    bool buildScenePipelines(Pipelines& p, std::string& error);
    void recordShadows(VkCommandBuffer cmd, VkDescriptorBufferInfo& uboInfo);
    void recordSceneDraws(VkCommandBuffer cmd, VkDescriptorBufferInfo& uboInfo, const FrameSettings& settings);
    void fillLights(const FrameSettings& settings, gpu::FrameConstants& fc);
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
    GpuScene* scene_ = nullptr;
    VkDescriptorSetLayout textureSetLayout_ = VK_NULL_HANDLE;
    gpu::Image shadowMap_;
    gpu::Image blackEnvironment_; // bound to the sky pass when there is no environment map
    VkSampler shadowSampler_ = VK_NULL_HANDLE;
    std::vector<HdrPass> hdrPasses_;
    DisplayPass displayPass_;
    const overlay::OverlayBuilder* overlay_ = nullptr;
    std::array<gpu::Buffer, gpu::FrameLoop::kFramesInFlight> overlayBuffers_;
    void recordOverlay(VkCommandBuffer cmd, VkExtent2D extent, uint32_t slot);
    uint32_t lightBufferIndex_ = 0;
    VkBuffer currentLights_ = VK_NULL_HANDLE;
    static constexpr uint32_t kShadowMapSize = 2048;
};

} // namespace fl::render
