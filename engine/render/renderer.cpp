#include "render/renderer.h"

#include "gpu/vk_check.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include <Imath/half.h>

namespace fl::render {

void Renderer::init(gpu::Context& ctx, VkFormat outputFormat) {
    ctx_ = &ctx;
    outputFormat_ = outputFormat;
    std::string error;
    if (!buildPipelines(pipelines_, error))
        throw std::runtime_error(error);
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
    vkDestroySampler(ctx_->device, sampler_, nullptr);
    gpu::destroyImage(*ctx_, hdr_);
    gpu::destroyImage(*ctx_, depth_);
    destroyPipelines(pipelines_);
    ctx_ = nullptr;
}

bool Renderer::buildPipelines(Pipelines& out, std::string& error) {
    using namespace gpu;
    const VkShaderStageFlags both = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    GraphicsPipelineDesc sky;
    sky.vertexShader = "fullscreen.vert";
    sky.fragmentShader = "sky.frag";
    sky.colorFormats = {kHdrFormat};
    sky.depthFormat = kDepthFormat;
    sky.bindings = {binding(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, both)};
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
    Pipelines p;
    bool ok = createGraphicsPipeline(*ctx_, sky, p.sky, error) && createGraphicsPipeline(*ctx_, mesh, p.mesh, error) &&
              createGraphicsPipeline(*ctx_, tonemap, p.tonemap, error);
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
    // Pre-exposure in double precision (NOTES-shading: so FP16 neither overflows nor loses dim light).
    const double e = s.exposure;
    const double halfAngle = s.sun.angularDiameterDeg * 0.5 * M_PI / 180.0;
    const double solidAngleSr = 2.0 * M_PI * (1.0 - std::cos(halfAngle));
    glm::vec3 dir = glm::normalize(s.sun.directionToSunWorld);
    fc.sunDirectionWorld = glm::vec4(dir, float(std::cos(halfAngle)));
    fc.sunIlluminance = glm::vec4(s.sun.colorLinear * float(s.sun.illuminanceLux * e), 0.0f);
    fc.sunDiscRadiance = glm::vec4(s.sun.colorLinear * float(s.sun.illuminanceLux / solidAngleSr * e), 0.0f);
    fc.skyZenithRadiance = glm::vec4(s.sun.zenithRadianceNits * float(e), 0.0f);
    fc.skyHorizonRadiance = glm::vec4(s.sun.horizonRadianceNits * float(e), 0.0f);
    fc.display = glm::vec4(float(e), float(int(s.tonemapper)), 1.0f, 0.0f);
    return fc;
}

void Renderer::record(VkCommandBuffer cmd, const gpu::PresentTarget& target, gpu::GpuTimer& timer,
                      const FrameSettings& settings) {
    ensureTargets(target.extent);
    gpu::Buffer& ubo = frameUniforms_[uniformIndex_];
    uniformIndex_ = (uniformIndex_ + 1) % frameUniforms_.size();
    gpu::FrameConstants fc = frameConstants(settings, target.extent);
    std::memcpy(ubo.mapped, &fc, sizeof(fc));
    VkDescriptorBufferInfo uboInfo{ubo.buffer, 0, sizeof(gpu::FrameConstants)};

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
    gpu::pushDescriptors(*ctx_, cmd, pipelines_.sky, {gpu::writeBuffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, &uboInfo)});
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
    vkCmdEndRendering(cmd);
    timer.end(cmd);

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
    vkCmdEndRendering(cmd);
    gpu::transitionImage(cmd, target.image, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, target.finalLayout);
    timer.end(cmd);
}

std::vector<float> Renderer::readbackHdr() {
    vkQueueWaitIdle(ctx_->queue);
    std::vector<uint8_t> bytes =
        gpu::readbackImage(*ctx_, hdr_.image, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, hdr_.extent, 8);
    std::vector<float> pixels(bytes.size() / 2);
    const uint16_t* halves = reinterpret_cast<const uint16_t*>(bytes.data());
    for (size_t i = 0; i < pixels.size(); ++i) {
        Imath::half h;
        h.setBits(halves[i]);
        pixels[i] = float(h);
    }
    return pixels;
}

} // namespace fl::render
