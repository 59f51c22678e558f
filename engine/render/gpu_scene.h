#pragma once
// A glTF scene on the GPU: geometry, textures (with mips), materials, lights, IES profiles, and the
// ambient light (DFG table, prefiltered environment, SH irradiance). Made by uploadScene from the CPU scene,
// destroyed by destroyGpuScene before the Context.

#include "gpu/frame_loop.h"
#include "gpu/resources.h"
#include "scene/environment.h"
#include "scene/scene.h"
#include "shared.h"

#include <array>
#include <vector>

namespace fl::render {

struct SceneDraw {
    uint32_t firstIndex = 0, indexCount = 0, firstVertex = 0;
    uint32_t material = 0;
    glm::mat4 worldFromMesh{1.0f}, normalWorldFromMesh{1.0f};
    bool mirrored = false, doubleSided = false, blend = false;
    glm::vec3 centerWorld{0.0f};
    uint32_t drawIndex = 0; // into GpuScene::drawData
    uint32_t textureSlots = 0; // bit s: the material has an image in slot s (pbr.frag's kTextureSlots)
};

struct GpuScene {
    gpu::Buffer vertices, indices, materials, drawData;
    std::vector<gpu::Image> images;
    std::vector<VkSampler> samplers;
    gpu::Image white;
    VkDescriptorSetLayout textureSetLayout = VK_NULL_HANDLE;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    VkDescriptorSet textureSet = VK_NULL_HANDLE;
    std::vector<SceneDraw> draws;
    std::array<gpu::Buffer, gpu::FrameLoop::kFramesInFlight> lightBuffers;
    // The materials and lights fit the scene shader's uniform buffers (FL_UNIFORM_MATERIALS, FL_UNIFORM_LIGHTS
    // and the device's maxUniformBufferRange); both tables are padded to at least those sizes either way.
    bool uniformTables = false;
    bool iesLights = false; // a light has an IES profile (pbr.frag's kIesProfiles)
    gpu::Image iesArray;
    gpu::Image dfgLut;
    gpu::Image prefiltered;
    uint32_t prefilteredLevels = 0;
    bool environmentFromMap = false; // an environment file was given: it is also the background
    gpu::Buffer irradianceSh;
    VkSampler linearClamp = VK_NULL_HANDLE;
    VkSampler linearRepeatMip = VK_NULL_HANDLE;
    std::vector<scene::Light> lights;   // world-space lights of the scene (CPU copy for pre-exposure)
    std::vector<glm::vec3> lightAxisX;  // each light node's +X (IES horizontal reference)
    scene::Bounds bounds;
};

struct EnvironmentSource {
    const scene::EnvironmentMap* map = nullptr; // nullptr: bake the procedural sky
    float scale = 1.0f;                          // nits per unit of the map
    glm::vec3 skyZenithNits{0.0f}, skyHorizonNits{0.0f};
};

void uploadScene(const gpu::Context& ctx, const scene::Scene& scene, const EnvironmentSource& environment,
                 GpuScene& out);
void destroyGpuScene(const gpu::Context& ctx, GpuScene& scene);

// The descriptor set layout of set 1 (images[FL_MAX_TEXTURES], samplers[FL_MAX_SAMPLERS]), shared by every
// scene and pipeline.
VkDescriptorSetLayout createTextureSetLayout(const gpu::Context& ctx);

} // namespace fl::render
