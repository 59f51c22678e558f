#include "render/renderer.h"
#include "render/shadow_view.h"

#include "gpu/vk_check.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <cstring>
#include <stdexcept>

#include <Imath/half.h>

namespace fl::render {

void Renderer::init(gpu::Context& ctx, VkFormat outputFormat) {
    ctx_ = &ctx;
    outputFormat_ = outputFormat;
    textureSetLayout_ = createTextureSetLayout(ctx);
    std::string error;
    if (!buildPipelines(pipelines_, error))
        throw std::runtime_error(error);
    gpu::ImageDesc shadowDesc;
    shadowDesc.extent = {kShadowMapSize, kShadowMapSize};
    shadowDesc.format = kDepthFormat;
    shadowDesc.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
    shadowMap_ = gpu::createImage(ctx, shadowDesc);
    gpu::submitNow(ctx, [&](VkCommandBuffer cmd) {
        gpu::transitionImage(cmd, shadowMap_.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                             VK_IMAGE_ASPECT_DEPTH_BIT);
    });
    gpu::ImageDesc blackDesc;
    blackDesc.extent = {1, 1};
    blackDesc.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    blackEnvironment_ = gpu::createTextureWithData(ctx, blackDesc, {std::vector<uint8_t>(16, 0)}, 16);
    VkSamplerCreateInfo shadowInfo{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    shadowInfo.magFilter = shadowInfo.minFilter = VK_FILTER_LINEAR;
    shadowInfo.addressModeU = shadowInfo.addressModeV = shadowInfo.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    shadowInfo.compareEnable = VK_TRUE;
    shadowInfo.compareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
    VK_CHECK(vkCreateSampler(ctx.device, &shadowInfo, nullptr, &shadowSampler_));
    VkSamplerCreateInfo samplerInfo{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    samplerInfo.magFilter = VK_FILTER_NEAREST;
    samplerInfo.minFilter = VK_FILTER_NEAREST;
    samplerInfo.addressModeU = samplerInfo.addressModeV = samplerInfo.addressModeW =
        VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    VK_CHECK(vkCreateSampler(ctx.device, &samplerInfo, nullptr, &sampler_));
    for (gpu::Buffer& b : frameUniforms_)
        b = gpu::createBuffer(ctx, sizeof(gpu::FrameConstants), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                              gpu::MemoryKind::HostVisible);
}

void Renderer::destroy() {
    if (!ctx_)
        return;
    vkDeviceWaitIdle(ctx_->device);
    for (GpuMesh& m : meshes_)
        destroyMesh(*ctx_, m);
    meshes_.clear();
    for (gpu::Buffer& b : frameUniforms_)
        gpu::destroyBuffer(*ctx_, b);
    for (gpu::Buffer& b : overlayBuffers_)
        gpu::destroyBuffer(*ctx_, b);
    vkDestroySampler(ctx_->device, sampler_, nullptr);
    vkDestroySampler(ctx_->device, shadowSampler_, nullptr);
    gpu::destroyImage(*ctx_, shadowMap_);
    gpu::destroyImage(*ctx_, blackEnvironment_);
    gpu::destroyImage(*ctx_, hdr_);
    gpu::destroyImage(*ctx_, depth_);
    destroyPipelines(pipelines_);
    vkDestroyDescriptorSetLayout(ctx_->device, textureSetLayout_, nullptr);
    ctx_ = nullptr;
}

namespace {
// The scene shader's variant key (Renderer::pbrVariantKey): flag bits, then pbr.frag's kTextureSlots.
constexpr uint32_t kPbrBlend = 1u, kPbrUniformTables = 2u, kPbrIes = 4u, kPbrSlotsShift = 3u, kPbrAllSlots = 31u;
} // namespace

uint32_t Renderer::pbrVariantKey(bool blend, bool uniformTables, uint32_t textureSlots, bool ies) {
    return (blend ? kPbrBlend : 0u) | (uniformTables ? kPbrUniformTables : 0u) | (ies ? kPbrIes : 0u) |
           (textureSlots & kPbrAllSlots) << kPbrSlotsShift;
}

gpu::GraphicsPipelineDesc Renderer::pbrPipelineDesc(uint32_t key, VkDescriptorSetLayout textureSetLayout) {
    using namespace gpu;
    const VkShaderStageFlags both = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    GraphicsPipelineDesc pbr;
    pbr.vertexShader = "pbr.vert";
    pbr.fragmentShader = "pbr.frag";
    pbr.colorFormats = {kHdrFormat};
    pbr.depthFormat = kDepthFormat;
    pbr.depthTest = true;
    pbr.depthWrite = (key & kPbrBlend) == 0u;
    pbr.blend = (key & kPbrBlend) != 0u ? BlendMode::Alpha : BlendMode::None;
    pbr.dynamicCullMode = true;
    pbr.pushConstantBytes = sizeof(ScenePush);
    pbr.vertexStride = sizeof(scene::Vertex);
    pbr.vertexAttributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0},
                            {1, 0, VK_FORMAT_R32G32B32_SFLOAT, 12},
                            {2, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 24},
                            {3, 0, VK_FORMAT_R32G32_SFLOAT, 40}};
    pbr.bindings = {binding(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, both),
                    binding(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, both), // pbr.vert: the slots' UV transforms
                    binding(2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT),
                    binding(3, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT),
                    binding(4, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT),
                    binding(5, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT),
                    binding(6, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT),
                    binding(7, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT),
                    binding(8, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT),
                    binding(9, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT),
                    binding(10, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT)};
    pbr.extraSetLayouts = {textureSetLayout};
    // pbr.frag's kUniformTables, kTextureSlots, kIesProfiles
    pbr.fragmentSpecialization = {(key & kPbrUniformTables) != 0u ? 1u : 0u, (key >> kPbrSlotsShift) & kPbrAllSlots,
                                  (key & kPbrIes) != 0u ? 1u : 0u};
    return pbr;
}

uint32_t Renderer::pbrVariantKey(const SceneDraw& draw) const {
    return pbrVariantKey(draw.blend, scene_->uniformTables, draw.textureSlots, scene_->iesLights);
}

bool Renderer::buildScenePipelines(Pipelines& p, std::string& error) {
    if (!scene_)
        return true;
    for (const SceneDraw& d : scene_->draws) {
        const uint32_t key = pbrVariantKey(d);
        if (p.pbr.count(key))
            continue;
        gpu::Pipeline pipeline;
        if (!gpu::createGraphicsPipeline(*ctx_, pbrPipelineDesc(key, textureSetLayout_), pipeline, error))
            return false;
        p.pbr.emplace(key, pipeline);
    }
    return true;
}

void Renderer::setScene(GpuScene* scene) {
    scene_ = scene;
    std::string error;
    if (!buildScenePipelines(pipelines_, error))
        throw std::runtime_error(error);
}

bool Renderer::buildPipelines(Pipelines& out, std::string& error) {
    using namespace gpu;
    const VkShaderStageFlags both = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    GraphicsPipelineDesc sky;
    sky.vertexShader = "fullscreen.vert";
    sky.fragmentShader = "sky.frag";
    sky.colorFormats = {kHdrFormat};
    sky.depthFormat = kDepthFormat;
    sky.bindings = {binding(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, both),
                    binding(1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT)};
    GraphicsPipelineDesc mesh;
    mesh.vertexShader = "mesh.vert";
    mesh.fragmentShader = "mesh.frag";
    mesh.colorFormats = {kHdrFormat};
    mesh.depthFormat = kDepthFormat;
    mesh.depthTest = mesh.depthWrite = true;
    mesh.cullMode = VK_CULL_MODE_NONE;
    mesh.pushConstantBytes = sizeof(MeshPush);
    mesh.bindings = {binding(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, both),
                     binding(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT)};
    GraphicsPipelineDesc tonemap;
    tonemap.vertexShader = "fullscreen.vert";
    tonemap.fragmentShader = "tonemap.frag";
    tonemap.colorFormats = {outputFormat_};
    tonemap.bindings = {binding(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, both),
                        binding(1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT)};
    GraphicsPipelineDesc shadow;
    shadow.vertexShader = "shadow.vert";
    shadow.fragmentShader = "shadow.frag";
    shadow.depthFormat = kDepthFormat;
    shadow.depthTest = shadow.depthWrite = true;
    shadow.depthCompare = VK_COMPARE_OP_LESS_OR_EQUAL;
    shadow.depthBias = true;
    shadow.depthClamp = ctx_->depthClampSupported;
    shadow.pushConstantBytes = sizeof(ScenePush);
    shadow.vertexStride = sizeof(scene::Vertex);
    shadow.vertexAttributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0}};
    shadow.bindings = {binding(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, both),
                       binding(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT)};
    GraphicsPipelineDesc overlay;
    overlay.vertexShader = "overlay.vert";
    overlay.fragmentShader = "overlay.frag";
    overlay.colorFormats = {outputFormat_};
    overlay.blend = BlendMode::Alpha;
    overlay.pushConstantBytes = 16;
    overlay.bindings = {binding(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT)};
    Pipelines p;
    bool ok = createGraphicsPipeline(*ctx_, overlay, p.overlay, error) && createGraphicsPipeline(*ctx_, sky, p.sky, error) && createGraphicsPipeline(*ctx_, mesh, p.mesh, error) &&
              createGraphicsPipeline(*ctx_, tonemap, p.tonemap, error) &&
              createGraphicsPipeline(*ctx_, shadow, p.shadow, error) && buildScenePipelines(p, error);
    if (!ok) {
        destroyPipelines(p);
        return false;
    }
    out = p;
    return true;
}

void Renderer::destroyPipelines(Pipelines& p) {
    gpu::destroyPipeline(*ctx_, p.sky);
    gpu::destroyPipeline(*ctx_, p.mesh);
    gpu::destroyPipeline(*ctx_, p.tonemap);
    for (auto& [key, pipeline] : p.pbr)
        gpu::destroyPipeline(*ctx_, pipeline);
    p.pbr.clear();
    gpu::destroyPipeline(*ctx_, p.shadow);
    gpu::destroyPipeline(*ctx_, p.overlay);
}

bool Renderer::reloadPipelines(std::string& error) {
    Pipelines fresh;
    if (!buildPipelines(fresh, error))
        return false;
    vkDeviceWaitIdle(ctx_->device);
    destroyPipelines(pipelines_);
    pipelines_ = fresh;
    return true;
}

void Renderer::ensureTargets(VkExtent2D extent) {
    if (hdr_.image && hdr_.extent.width == extent.width && hdr_.extent.height == extent.height)
        return;
    vkDeviceWaitIdle(ctx_->device); // a resize: earlier frames may still read the old targets
    gpu::destroyImage(*ctx_, hdr_);
    gpu::destroyImage(*ctx_, depth_);
    hdr_ = gpu::createImage2D(*ctx_, extent, kHdrFormat,
                              VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                                  VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_STORAGE_BIT);
    depth_ = gpu::createImage2D(*ctx_, extent, kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT);
}

gpu::FrameConstants Renderer::frameConstants(const FrameSettings& s, VkExtent2D extent) const {
    gpu::FrameConstants fc{};
    float aspect = float(extent.width) / float(extent.height);
    fc.clipFromWorld = clipFromWorld(s.camera, aspect);
    fc.worldFromClip = glm::inverse(fc.clipFromWorld);
    fc.cameraPositionWorld = glm::vec4(s.camera.positionWorld, 1.0f);
    // Pre-exposure in double precision (docs/FACTS.md, "Pre-exposure": so FP16 neither overflows nor loses dim light).
    const double e = s.exposure;
    const double halfAngle = s.sun.angularDiameterDeg * 0.5 * M_PI / 180.0;
    const double solidAngleSr = 2.0 * M_PI * (1.0 - std::cos(halfAngle));
    glm::vec3 dir = glm::normalize(s.sun.directionToSunWorld);
    fc.sunDirectionWorld = glm::vec4(dir, float(std::cos(halfAngle)));
    fc.sunIlluminance = glm::vec4(s.sun.colorLinear * float(s.sun.illuminanceLux * e), 0.0f);
    fc.sunDiscRadiance = glm::vec4(s.sun.colorLinear * float(s.sun.illuminanceLux / solidAngleSr * e), 0.0f);
    fc.skyZenithRadiance = glm::vec4(s.sun.zenithRadianceNits * float(e), 0.0f);
    fc.skyHorizonRadiance = glm::vec4(s.sun.horizonRadianceNits * float(e), 0.0f);
    fc.display = glm::vec4(float(e), float(int(s.tonemapper)), float(int(s.layer)),
                           scene_ && scene_->environmentFromMap && s.sky ? 1.0f : 0.0f);
    if (!s.sky) {
        fc.sunDiscRadiance = fc.skyZenithRadiance = fc.skyHorizonRadiance = glm::vec4(0.0f);
    }
    const bool sunLight = scene_ && s.sunLight >= 0 && size_t(s.sunLight) < scene_->lights.size();
    fc.lighting = glm::vec4(0.0f, float(int(s.falloff)), float(s.clampedEpsilonMeters),
                            s.shadows && sunLight ? float(s.sunLight + 1) : 0.0f); // the shadow's light index + 1
    fc.ambient = glm::vec4(float(e), scene_ ? float(scene_->prefilteredLevels) : 1.0f, s.multiscatter ? 1.0f : 0.0f,
                           s.ambient ? 1.0f : 0.0f);
    // The sun's shadow map: an orthographic view along the sun over the scene's bounding sphere.
    if (scene_ && !scene_->bounds.empty()) {
        if (sunLight)
            dir = -scene_->lights[s.sunLight].directionWorld;
        fc.shadowClipFromWorld = shadowClipFromWorld(scene_->bounds, dir);
    }
    return fc;
}

void Renderer::fillLights(const FrameSettings& s, gpu::FrameConstants& fc) {
    if (!scene_)
        return;
    gpu::Buffer& buffer = scene_->lightBuffers[lightBufferIndex_];
    lightBufferIndex_ = (lightBufferIndex_ + 1) % scene_->lightBuffers.size();
    auto* out = static_cast<gpu::GpuLight*>(buffer.mapped);
    for (size_t i = 0; i < scene_->lights.size(); ++i) {
        const scene::Light& l = scene_->lights[i];
        // Pre-exposure in double: candela or lux times exposure (docs/FACTS.md, "Pre-exposure").
        double value = (l.ies >= 0 ? double(l.iesScale) : double(l.intensity)) * s.exposure;
        gpu::GpuLight g{};
        g.positionType = glm::vec4(l.positionWorld, float(uint32_t(l.type)));
        g.directionRange = glm::vec4(glm::normalize(l.directionWorld), l.rangeMeters);
        g.intensity = glm::vec4(glm::dvec3(l.colorLinear) * value, float(l.ies));
        double cosOuter = std::cos(double(l.outerConeRad));
        double scale = 1.0 / std::max(0.001, std::cos(double(l.innerConeRad)) - cosOuter);
        g.cone = glm::vec4(float(scale), float(-cosOuter * scale), 0.0f, 0.0f);
        g.axisXWorld = glm::vec4(scene_->lightAxisX[i], 0.0f);
        out[i] = g;
    }
    fc.lighting.x = float(scene_->lights.size());
    currentLights_ = buffer.buffer;
}

void Renderer::recordShadows(VkCommandBuffer cmd, VkDescriptorBufferInfo& uboInfo) {
    gpu::transitionImage(cmd, shadowMap_.image, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                         VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_IMAGE_ASPECT_DEPTH_BIT);
    VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    depth.imageView = shadowMap_.view;
    depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    depth.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    depth.clearValue.depthStencil = {1.0f, 0};
    VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
    rendering.renderArea = {{0, 0}, {kShadowMapSize, kShadowMapSize}};
    rendering.layerCount = 1;
    rendering.pDepthAttachment = &depth;
    vkCmdBeginRendering(cmd, &rendering);
    VkViewport viewport{0, 0, float(kShadowMapSize), float(kShadowMapSize), 0.0f, 1.0f};
    VkRect2D scissor{{0, 0}, {kShadowMapSize, kShadowMapSize}};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_.shadow.pipeline);
    VkDescriptorBufferInfo drawInfo{scene_->drawData.buffer, 0, VK_WHOLE_SIZE};
    gpu::pushDescriptors(*ctx_, cmd, pipelines_.shadow,
                         {gpu::writeBuffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, &uboInfo),
                          gpu::writeBuffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &drawInfo)});
    VkDeviceSize offset = 0;
    vkCmdBindVertexBuffers(cmd, 0, 1, &scene_->vertices.buffer, &offset);
    vkCmdBindIndexBuffer(cmd, scene_->indices.buffer, 0, VK_INDEX_TYPE_UINT32);
    for (const SceneDraw& d : scene_->draws) {
        if (d.blend)
            continue;
        gpu::ScenePush push{glm::uvec4(d.drawIndex, d.material, 0, 0)};
        vkCmdPushConstants(cmd, pipelines_.shadow.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                           sizeof(push), &push);
        vkCmdDrawIndexed(cmd, d.indexCount, 1, d.firstIndex, int32_t(d.firstVertex), 0);
    }
    vkCmdEndRendering(cmd);
    gpu::transitionImage(cmd, shadowMap_.image, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                         VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_IMAGE_ASPECT_DEPTH_BIT);
}

void Renderer::recordSceneDraws(VkCommandBuffer cmd, VkDescriptorBufferInfo& uboInfo, const FrameSettings& settings) {
    VkDescriptorBufferInfo materialInfo{scene_->materials.buffer, 0, VK_WHOLE_SIZE};
    VkDescriptorBufferInfo lightInfo{currentLights_, 0, VK_WHOLE_SIZE};
    VkDescriptorImageInfo shadowInfo{shadowSampler_, shadowMap_.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkDescriptorImageInfo dfgInfo{scene_->linearClamp, scene_->dfgLut.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkDescriptorImageInfo envInfo{scene_->linearRepeatMip, scene_->prefiltered.view,
                                  VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkDescriptorBufferInfo shInfo{scene_->irradianceSh.buffer, 0, VK_WHOLE_SIZE};
    VkDescriptorImageInfo iesInfo{scene_->linearClamp, scene_->iesArray.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkDescriptorBufferInfo drawInfo{scene_->drawData.buffer, 0, VK_WHOLE_SIZE};
    // The uniform tables' ranges, within what the device binds also where the scene reads the storage buffers
    // (GpuScene::uniformTables false: the shader then never reads them).
    const VkDeviceSize uniformRange = ctx_->properties.limits.maxUniformBufferRange;
    VkDescriptorBufferInfo materialUniform{scene_->materials.buffer, 0,
                                           std::min<VkDeviceSize>(FL_UNIFORM_MATERIALS * sizeof(gpu::GpuMaterial), uniformRange)};
    VkDescriptorBufferInfo lightUniform{currentLights_, 0,
                                        std::min<VkDeviceSize>(FL_UNIFORM_LIGHTS * sizeof(gpu::GpuLight), uniformRange)};
    std::vector<VkWriteDescriptorSet> writes = {
        gpu::writeBuffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, &uboInfo),
        gpu::writeBuffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &materialInfo),
        gpu::writeBuffer(2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &lightInfo),
        gpu::writeImage(3, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &shadowInfo),
        gpu::writeImage(4, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &dfgInfo),
        gpu::writeImage(5, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &envInfo),
        gpu::writeBuffer(6, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, &shInfo),
        gpu::writeImage(7, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &iesInfo),
        gpu::writeBuffer(8, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &drawInfo),
        gpu::writeBuffer(9, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, &materialUniform),
        gpu::writeBuffer(10, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, &lightUniform)};
    VkDeviceSize offset = 0;
    vkCmdBindVertexBuffers(cmd, 0, 1, &scene_->vertices.buffer, &offset);
    vkCmdBindIndexBuffer(cmd, scene_->indices.buffer, 0, VK_INDEX_TYPE_UINT32);
    // Opaque and masked first, then blended ones back to front.
    std::vector<const SceneDraw*> blended;
    const gpu::Pipeline* bound = nullptr;
    for (int pass = 0; pass < 2; ++pass) {
        std::vector<const SceneDraw*> draws;
        for (const SceneDraw& d : scene_->draws)
            if (d.blend == (pass == 1))
                draws.push_back(&d);
        if (pass == 1) {
            glm::vec3 eye = settings.camera.positionWorld;
            std::sort(draws.begin(), draws.end(), [&](const SceneDraw* a, const SceneDraw* b) {
                return glm::length(a->centerWorld - eye) > glm::length(b->centerWorld - eye);
            });
        }
        for (const SceneDraw* d : draws) {
            // Vulkan clip space flips y, so counter-clockwise glTF faces arrive clockwise; mirrored
            // instances flip again. Culling follows the material's doubleSided flag.
            const gpu::Pipeline& pipeline = pipelines_.pbr.at(pbrVariantKey(*d)); // setScene made it
            if (&pipeline != bound) {
                vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.pipeline);
                gpu::pushDescriptors(*ctx_, cmd, pipeline, writes);
                vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.layout, 1, 1,
                                        &scene_->textureSet, 0, nullptr);
                bound = &pipeline;
            }
            vkCmdSetCullMode(cmd, d->doubleSided ? VK_CULL_MODE_NONE : VK_CULL_MODE_BACK_BIT);
            gpu::ScenePush push{glm::uvec4(d->drawIndex, d->material, 0, 0)};
            vkCmdPushConstants(cmd, pipeline.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                               sizeof(push), &push);
            vkCmdDrawIndexed(cmd, d->indexCount, 1, d->firstIndex, int32_t(d->firstVertex), 0);
        }
    }
}

void Renderer::record(VkCommandBuffer cmd, const gpu::PresentTarget& target, gpu::GpuTimer& timer,
                      const FrameSettings& settings) {
    ensureTargets(target.extent);
    const uint32_t slot = uniformIndex_; // this frame's slot of the per-frame buffers
    gpu::Buffer& ubo = frameUniforms_[slot];
    uniformIndex_ = (uniformIndex_ + 1) % frameUniforms_.size();
    gpu::FrameConstants fc = frameConstants(settings, target.extent);
    fillLights(settings, fc);
    std::memcpy(ubo.mapped, &fc, sizeof(fc));
    VkDescriptorBufferInfo uboInfo{ubo.buffer, 0, sizeof(gpu::FrameConstants)};
    if (scene_ && fc.lighting.w > 0.5f) {
        timer.begin(cmd, "shadow");
        recordShadows(cmd, uboInfo);
        timer.end(cmd);
    }

    VkViewport viewport{0, 0, float(target.extent.width), float(target.extent.height), 0.0f, 1.0f};
    VkRect2D scissor{{0, 0}, target.extent};

    timer.begin(cmd, "scene");
    gpu::transitionImage(cmd, hdr_.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    gpu::transitionImage(cmd, depth_.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                         VK_IMAGE_ASPECT_DEPTH_BIT);
    VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    color.imageView = hdr_.view;
    color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    depth.imageView = depth_.view;
    depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    depth.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    depth.clearValue.depthStencil = {0.0f, 0};
    VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
    rendering.renderArea = scissor;
    rendering.layerCount = 1;
    rendering.colorAttachmentCount = 1;
    rendering.pColorAttachments = &color;
    rendering.pDepthAttachment = &depth;
    vkCmdBeginRendering(cmd, &rendering);
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);

    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_.sky.pipeline);
    const bool envBackground = scene_ && scene_->environmentFromMap;
    VkDescriptorImageInfo envInfo{envBackground ? scene_->linearRepeatMip : sampler_,
                                  envBackground ? scene_->prefiltered.view : blackEnvironment_.view,
                                  VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    gpu::pushDescriptors(*ctx_, cmd, pipelines_.sky,
                         {gpu::writeBuffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, &uboInfo),
                          gpu::writeImage(1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &envInfo)});
    vkCmdDraw(cmd, 3, 1, 0, 0);

    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_.mesh.pipeline);
    for (const GpuMesh& m : meshes_) {
        VkDescriptorBufferInfo vertexInfo{m.vertices.buffer, 0, VK_WHOLE_SIZE};
        gpu::pushDescriptors(*ctx_, cmd, pipelines_.mesh,
                             {gpu::writeBuffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, &uboInfo),
                              gpu::writeBuffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &vertexInfo)});
        gpu::MeshPush push{m.worldFromObject, glm::vec4(m.baseColorLinear, 1.0f),
                           glm::vec4(m.roughness, m.metallic, 0.0f, 0.0f)};
        vkCmdPushConstants(cmd, pipelines_.mesh.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                           sizeof(push), &push);
        vkCmdDraw(cmd, m.vertexCount, 1, 0, 0);
    }
    if (scene_ && !scene_->draws.empty())
        recordSceneDraws(cmd, uboInfo, settings);
    vkCmdEndRendering(cmd);
    timer.end(cmd);

    if (!hdrPasses_.empty()) {
        HdrPassInfo info{hdr_.image, hdr_.view, depth_.view, target.extent, ubo.buffer, &fc};
        for (const HdrPass& pass : hdrPasses_)
            pass(cmd, info, timer);
    }

    timer.begin(cmd, "tonemap");
    gpu::transitionImage(cmd, hdr_.image, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                         VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    gpu::transitionImage(cmd, target.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    VkRenderingAttachmentInfo out{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    out.imageView = target.view;
    out.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    out.loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    out.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    VkRenderingInfo outRendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
    outRendering.renderArea = scissor;
    outRendering.layerCount = 1;
    outRendering.colorAttachmentCount = 1;
    outRendering.pColorAttachments = &out;
    vkCmdBeginRendering(cmd, &outRendering);
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_.tonemap.pipeline);
    VkDescriptorImageInfo hdrInfo{sampler_, hdr_.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    gpu::pushDescriptors(*ctx_, cmd, pipelines_.tonemap,
                         {gpu::writeBuffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, &uboInfo),
                          gpu::writeImage(1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &hdrInfo)});
    vkCmdDraw(cmd, 3, 1, 0, 0);
    // A profiling timer submits at every scope boundary, which a render pass instance may not span: then
    // the tone map, the comparison and the overlay each get their own (loading what is there).
    const bool split = timer.profiling();
    auto reopen = [&] {
        if (!split)
            return;
        out.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
        vkCmdBeginRendering(cmd, &outRendering);
        vkCmdSetViewport(cmd, 0, 1, &viewport);
        vkCmdSetScissor(cmd, 0, 1, &scissor);
    };
    auto close = [&] {
        if (split)
            vkCmdEndRendering(cmd);
    };
    close();
    timer.end(cmd);
    if (displayPass_) {
        timer.begin(cmd, "compare");
        reopen();
        displayPass_(cmd, DisplayPassInfo{hdr_.view, target.extent, ubo.buffer});
        close();
        timer.end(cmd);
    }
    if (overlay_ && !overlay_->empty()) {
        timer.begin(cmd, "overlay");
        reopen();
        recordOverlay(cmd, target.extent, slot);
        close();
        timer.end(cmd);
    }
    if (!split)
        vkCmdEndRendering(cmd);
    gpu::transitionImage(cmd, target.image, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, target.finalLayout);
}

void Renderer::recordOverlay(VkCommandBuffer cmd, VkExtent2D extent, uint32_t slot) {
    const std::vector<overlay::Vertex>& vertices = overlay_->vertices();
    gpu::Buffer& buffer = overlayBuffers_[slot];
    VkDeviceSize bytes = vertices.size() * sizeof(overlay::Vertex);
    if (buffer.size < bytes) {
        // The slot's previous user is a frame that has completed (its fence was waited for).
        gpu::destroyBuffer(*ctx_, buffer);
        buffer = gpu::createBuffer(*ctx_, std::max<VkDeviceSize>(bytes, 64 * 1024), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                   gpu::MemoryKind::HostVisible);
    }
    std::memcpy(buffer.mapped, vertices.data(), bytes);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_.overlay.pipeline);
    VkDescriptorBufferInfo info{buffer.buffer, 0, VK_WHOLE_SIZE};
    gpu::pushDescriptors(*ctx_, cmd, pipelines_.overlay, {gpu::writeBuffer(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &info)});
    float viewport[4] = {float(extent.width), float(extent.height), 0.0f, 0.0f};
    vkCmdPushConstants(cmd, pipelines_.overlay.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                       sizeof(viewport), viewport);
    vkCmdDraw(cmd, uint32_t(vertices.size()), 1, 0, 0);
}

std::vector<float> hdrPixelsFromHalves(const uint16_t* halves, size_t count) {
    std::vector<float> pixels(count);
    for (size_t i = 0; i < count; ++i) {
        Imath::half h;
        h.setBits(halves[i]);
        pixels[i] = float(h);
    }
    return pixels;
}

std::vector<float> Renderer::readbackHdr() {
    vkQueueWaitIdle(ctx_->queue);
    std::vector<uint8_t> bytes =
        gpu::readbackImage(*ctx_, hdr_.image, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, hdr_.extent, 8);
    return hdrPixelsFromHalves(reinterpret_cast<const uint16_t*>(bytes.data()), bytes.size() / 2);
}

} // namespace fl::render
