#include "render/gpu_scene.h"

#include "core/error.h"
#include "gpu/vk_check.h"
#include "scene/dfg.h"
#include "scene/ibl.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace fl::render {
namespace {

float srgbToLinear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }
float linearToSrgb(float c) { return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f; }

// Box-filtered mip chain of an RGBA8 image, averaged in linear light for sRGB images.
std::vector<std::vector<uint8_t>> mipChain(const scene::Image& image, bool mipmaps) {
    std::vector<std::vector<uint8_t>> levels{image.rgba8};
    uint32_t w = image.width, h = image.height;
    while (mipmaps && (w > 1 || h > 1)) {
        uint32_t nw = std::max(1u, w / 2), nh = std::max(1u, h / 2);
        const std::vector<uint8_t>& src = levels.back();
        std::vector<uint8_t> dst(size_t(nw) * nh * 4);
        for (uint32_t y = 0; y < nh; ++y)
            for (uint32_t x = 0; x < nw; ++x)
                for (int c = 0; c < 4; ++c) {
                    float sum = 0.0f;
                    for (uint32_t dy = 0; dy < 2; ++dy)
                        for (uint32_t dx = 0; dx < 2; ++dx) {
                            uint32_t sx = std::min(w - 1, 2 * x + dx), sy = std::min(h - 1, 2 * y + dy);
                            float v = src[(size_t(sy) * w + sx) * 4 + c] / 255.0f;
                            sum += (image.srgb && c < 3) ? srgbToLinear(v) : v;
                        }
                    float avg = sum * 0.25f;
                    if (image.srgb && c < 3)
                        avg = linearToSrgb(avg);
                    dst[(size_t(y) * nw + x) * 4 + c] = uint8_t(std::lround(std::clamp(avg, 0.0f, 1.0f) * 255.0f));
                }
        levels.push_back(std::move(dst));
        w = nw;
        h = nh;
    }
    return levels;
}

VkSampler createSampler(const gpu::Context& ctx, const scene::Sampler& s) {
    auto filter = [](scene::Filter f) { return f == scene::Filter::Nearest ? VK_FILTER_NEAREST : VK_FILTER_LINEAR; };
    auto wrap = [](scene::Wrap w) {
        switch (w) {
        case scene::Wrap::ClampToEdge: return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
        case scene::Wrap::MirroredRepeat: return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
        default: return VK_SAMPLER_ADDRESS_MODE_REPEAT;
        }
    };
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = filter(s.magFilter);
    info.minFilter = filter(s.minFilter);
    info.mipmapMode = s.mipmapFilter == scene::Filter::Nearest ? VK_SAMPLER_MIPMAP_MODE_NEAREST
                                                               : VK_SAMPLER_MIPMAP_MODE_LINEAR;
    info.addressModeU = wrap(s.wrapS);
    info.addressModeV = wrap(s.wrapT);
    info.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    info.maxLod = s.mipmaps ? VK_LOD_CLAMP_NONE : 0.0f;
    VkSampler sampler;
    VK_CHECK(vkCreateSampler(ctx.device, &info, nullptr, &sampler));
    return sampler;
}

template <typename T> std::vector<uint8_t> bytesOf(const std::vector<T>& v) {
    std::vector<uint8_t> b(v.size() * sizeof(T));
    std::memcpy(b.data(), v.data(), b.size());
    return b;
}

void setSlot(gpu::GpuMaterial& g, int slot, const scene::TextureSlot& t) {
    glm::mat3 m = t.transform.matrix();
    // Rows of the 2x3 affine part: uv' = (row0 . (u, v, 1), row1 . (u, v, 1)).
    g.uvTransform[2 * slot] = glm::vec4(m[0][0], m[1][0], m[2][0], 0.0f);
    g.uvTransform[2 * slot + 1] = glm::vec4(m[0][1], m[1][1], m[2][1], 0.0f);
}

struct TextureMap {
    std::vector<int32_t> imageOfTexture;   // GPU image index per scene texture (-1: none)
    std::vector<int32_t> samplerOfTexture; // GPU sampler index per scene texture
};

glm::vec2 slotIndices(const TextureMap& map, const scene::TextureSlot& slot) {
    if (slot.texture < 0 || size_t(slot.texture) >= map.imageOfTexture.size())
        return {-1.0f, 0.0f};
    return {float(map.imageOfTexture[slot.texture]), float(map.samplerOfTexture[slot.texture])};
}

gpu::GpuMaterial toGpu(const scene::Material& m, const TextureMap& map) {
    gpu::GpuMaterial g{};
    g.baseColorFactor = m.baseColorFactor;
    g.emissive = glm::vec4(m.emissiveFactor * m.emissiveStrength, 0.0f);
    g.params = glm::vec4(m.metallicFactor, m.roughnessFactor, m.f0(), m.alphaCutoff);
    g.params2 = glm::vec4(float(uint32_t(m.alphaMode)), m.normalScale, m.occlusionStrength, m.doubleSided ? 1.0f : 0.0f);
    glm::vec2 base = slotIndices(map, m.baseColor), mr = slotIndices(map, m.metallicRoughness),
              normal = slotIndices(map, m.normal), occlusion = slotIndices(map, m.occlusion),
              emissive = slotIndices(map, m.emissive);
    g.textures = glm::vec4(base.x, mr.x, normal.x, occlusion.x);
    g.samplers = glm::vec4(base.y, mr.y, normal.y, occlusion.y);
    g.textures2 = glm::vec4(emissive.x, -1.0f, -1.0f, -1.0f);
    g.samplers2 = glm::vec4(emissive.y, 0.0f, 0.0f, 0.0f);
    setSlot(g, 0, m.baseColor);
    setSlot(g, 1, m.metallicRoughness);
    setSlot(g, 2, m.normal);
    setSlot(g, 3, m.occlusion);
    setSlot(g, 4, m.emissive);
    return g;
}

void uploadAmbient(const gpu::Context& ctx, const EnvironmentSource& source, GpuScene& out) {
    scene::DfgLut lut = scene::generateDfgLut(64, 256);
    gpu::ImageDesc dfgDesc;
    dfgDesc.extent = {uint32_t(lut.size), uint32_t(lut.size)};
    dfgDesc.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    out.dfgLut = gpu::createTextureWithData(ctx, dfgDesc, {bytesOf(lut.texels)}, 16);

    scene::EnvironmentMap sky;
    const scene::EnvironmentMap* env = source.map;
    if (!env) {
        sky = scene::makeSkyEnvironment(source.skyZenithNits, source.skyHorizonNits);
        env = &sky;
    }
    scene::PrefilteredEnvironment pre = scene::prefilterGgx(*env, 256, 6, 64);
    std::vector<std::vector<uint8_t>> levels;
    for (scene::PrefilteredLevel& l : pre.levels) {
        for (float& v : l.rgba)
            v *= source.scale;
        levels.push_back(bytesOf(l.rgba));
    }
    gpu::ImageDesc preDesc;
    preDesc.extent = {pre.levels[0].width, pre.levels[0].height};
    preDesc.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    out.prefiltered = gpu::createTextureWithData(ctx, preDesc, levels, 16);
    out.prefilteredLevels = uint32_t(levels.size());
    out.environmentFromMap = source.map != nullptr;

    std::array<glm::vec3, 9> sh = scene::irradianceSh9(*env);
    std::array<glm::vec4, 9> sh4;
    for (int i = 0; i < 9; ++i)
        sh4[i] = glm::vec4(sh[i] * source.scale, 0.0f);
    out.irradianceSh = gpu::createDeviceBufferWithData(ctx, sh4.data(), sizeof(sh4), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
}

void uploadIes(const gpu::Context& ctx, const scene::Scene& scene, GpuScene& out) {
    const int w = 181, h = 361;
    std::vector<float> data;
    for (const scene::IesProfile& p : scene.iesProfiles) {
        scene::IesTable t = scene::makeIesTable(p, w, h);
        // Axially symmetric tables come with one row: repeat it.
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i)
                data.push_back(t.candela[size_t(t.horizontalCount == 1 ? 0 : j) * w + i]);
    }
    uint32_t layers = uint32_t(scene.iesProfiles.size());
    if (layers == 0) {
        data.assign(size_t(w) * h, 1.0f);
        layers = 1;
    }
    gpu::ImageDesc desc;
    desc.extent = {uint32_t(w), uint32_t(h)};
    desc.format = VK_FORMAT_R32_SFLOAT;
    desc.layers = layers;
    desc.viewType = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
    out.iesArray = gpu::createTextureWithData(ctx, desc, {bytesOf(data)}, 4);
}

} // namespace

VkDescriptorSetLayout createTextureSetLayout(const gpu::Context& ctx) {
    VkDescriptorSetLayoutBinding b[2] = {
        {0, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, FL_MAX_TEXTURES, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
        {1, VK_DESCRIPTOR_TYPE_SAMPLER, FL_MAX_SAMPLERS, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}};
    VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    info.bindingCount = 2;
    info.pBindings = b;
    VkDescriptorSetLayout layout;
    VK_CHECK(vkCreateDescriptorSetLayout(ctx.device, &info, nullptr, &layout));
    return layout;
}

void uploadScene(const gpu::Context& ctx, const scene::Scene& scene, const EnvironmentSource& environment,
                 GpuScene& out) {
    if (scene.textures.size() > FL_MAX_TEXTURES)
        throw std::runtime_error(scene.path + ": more than " + std::to_string(FL_MAX_TEXTURES) + " textures");
    out.bounds = scene.bounds;
    if (!scene.vertices.empty())
        out.vertices = gpu::createDeviceBufferWithData(ctx, scene.vertices.data(),
                                                       scene.vertices.size() * sizeof(scene::Vertex),
                                                       VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    if (!scene.indices.empty())
        out.indices = gpu::createDeviceBufferWithData(ctx, scene.indices.data(), scene.indices.size() * 4,
                                                      VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    // Textures: every image with its mips, every sampler once; a texture is an (image, sampler) pair.
    if (scene.images.size() > FL_MAX_TEXTURES)
        throwUserError(scene.path, 0, "images: " + std::to_string(scene.images.size()) + " images, more than the " +
                                          std::to_string(FL_MAX_TEXTURES) + " the renderer binds");
    if (scene.samplers.size() + 1 > FL_MAX_SAMPLERS)
        throwUserError(scene.path, 0, "samplers: " + std::to_string(scene.samplers.size()) + " samplers, more than the " +
                                          std::to_string(FL_MAX_SAMPLERS - 1) + " the renderer binds");
    uint8_t whitePixel[4] = {255, 255, 255, 255};
    gpu::ImageDesc whiteDesc;
    whiteDesc.extent = {1, 1};
    whiteDesc.format = VK_FORMAT_R8G8B8A8_UNORM;
    out.white = gpu::createTextureWithData(ctx, whiteDesc, {std::vector<uint8_t>(whitePixel, whitePixel + 4)}, 4);
    std::vector<int32_t> imageOf(scene.images.size(), -1);
    for (size_t i = 0; i < scene.images.size(); ++i) {
        const scene::Image& img = scene.images[i];
        if (img.width == 0 || img.rgba8.empty())
            continue;
        gpu::ImageDesc desc;
        desc.extent = {img.width, img.height};
        desc.format = img.srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM;
        out.images.push_back(gpu::createTextureWithData(ctx, desc, mipChain(img, true), 4));
        imageOf[i] = int32_t(out.images.size() - 1);
    }
    out.samplers.push_back(createSampler(ctx, scene::Sampler{}));
    for (const scene::Sampler& smp : scene.samplers)
        out.samplers.push_back(createSampler(ctx, smp));
    TextureMap map;
    for (const scene::Texture& tex : scene.textures) {
        map.imageOfTexture.push_back(tex.image >= 0 && size_t(tex.image) < imageOf.size() ? imageOf[tex.image] : -1);
        map.samplerOfTexture.push_back(tex.sampler >= 0 ? tex.sampler + 1 : 0);
    }
    std::vector<VkDescriptorImageInfo> imageInfos(FL_MAX_TEXTURES), samplerInfos(FL_MAX_SAMPLERS);
    for (uint32_t t = 0; t < FL_MAX_TEXTURES; ++t)
        imageInfos[t] = {VK_NULL_HANDLE, t < out.images.size() ? out.images[t].view : out.white.view,
                         VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    for (uint32_t t = 0; t < FL_MAX_SAMPLERS; ++t)
        samplerInfos[t] = {t < out.samplers.size() ? out.samplers[t] : out.samplers[0], VK_NULL_HANDLE,
                           VK_IMAGE_LAYOUT_UNDEFINED};
    out.textureSetLayout = createTextureSetLayout(ctx);
    VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, FL_MAX_TEXTURES},
                                     {VK_DESCRIPTOR_TYPE_SAMPLER, FL_MAX_SAMPLERS}};
    VkDescriptorPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    poolInfo.maxSets = 1;
    poolInfo.poolSizeCount = 2;
    poolInfo.pPoolSizes = sizes;
    VK_CHECK(vkCreateDescriptorPool(ctx.device, &poolInfo, nullptr, &out.pool));
    VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    alloc.descriptorPool = out.pool;
    alloc.descriptorSetCount = 1;
    alloc.pSetLayouts = &out.textureSetLayout;
    VK_CHECK(vkAllocateDescriptorSets(ctx.device, &alloc, &out.textureSet));
    VkWriteDescriptorSet writes[2] = {{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}, {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}};
    writes[0].dstSet = out.textureSet;
    writes[0].dstBinding = 0;
    writes[0].descriptorCount = FL_MAX_TEXTURES;
    writes[0].descriptorType = VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE;
    writes[0].pImageInfo = imageInfos.data();
    writes[1].dstSet = out.textureSet;
    writes[1].dstBinding = 1;
    writes[1].descriptorCount = FL_MAX_SAMPLERS;
    writes[1].descriptorType = VK_DESCRIPTOR_TYPE_SAMPLER;
    writes[1].pImageInfo = samplerInfos.data();
    vkUpdateDescriptorSets(ctx.device, 2, writes, 0, nullptr);

    // Materials: the file's, then the glTF default material at the end.
    std::vector<gpu::GpuMaterial> materials;
    for (const scene::Material& m : scene.materials)
        materials.push_back(toGpu(m, map));
    materials.push_back(toGpu(scene::Material{}, map));
    const uint32_t defaultMaterial = uint32_t(materials.size() - 1);
    const VkDeviceSize uniformBytes = std::max(FL_UNIFORM_MATERIALS * sizeof(gpu::GpuMaterial), FL_UNIFORM_LIGHTS * sizeof(gpu::GpuLight));
    out.uniformTables = materials.size() <= FL_UNIFORM_MATERIALS && scene.lights.size() <= FL_UNIFORM_LIGHTS &&
                        ctx.properties.limits.maxUniformBufferRange >= uniformBytes;
    materials.resize(std::max<size_t>(materials.size(), FL_UNIFORM_MATERIALS)); // the uniform binding's range
    out.materials = gpu::createDeviceBufferWithData(ctx, materials.data(), materials.size() * sizeof(gpu::GpuMaterial),
                                                    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);

    std::vector<gpu::GpuDraw> drawData;
    for (const scene::MeshInstance& inst : scene.instances) {
        const scene::Mesh& mesh = scene.meshes[inst.mesh];
        for (uint32_t p = 0; p < mesh.primitiveCount; ++p) {
            const scene::Primitive& prim = scene.primitives[mesh.firstPrimitive + p];
            if (prim.indexCount == 0)
                continue;
            SceneDraw d;
            d.firstIndex = prim.firstIndex;
            d.indexCount = prim.indexCount;
            d.firstVertex = prim.firstVertex;
            d.material = prim.material >= 0 ? uint32_t(prim.material) : defaultMaterial;
            const gpu::GpuMaterial& g = materials[d.material];
            const float slotImages[5] = {g.textures.x, g.textures.y, g.textures.z, g.textures.w, g.textures2.x};
            for (uint32_t k = 0; k < 5; ++k)
                if (slotImages[k] >= 0.0f)
                    d.textureSlots |= 1u << k;
            const scene::Material* m = prim.material >= 0 ? &scene.materials[prim.material] : nullptr;
            d.doubleSided = m && m->doubleSided;
            d.blend = m && m->alphaMode == scene::AlphaMode::Blend;
            d.worldFromMesh = inst.worldFromMesh;
            d.normalWorldFromMesh = inst.normalWorldFromMesh;
            d.mirrored = inst.mirrored;
            d.centerWorld = glm::vec3(inst.worldFromMesh * glm::vec4(prim.boundsMesh.center(), 1.0f));
            d.drawIndex = uint32_t(drawData.size());
            drawData.push_back({inst.worldFromMesh, inst.normalWorldFromMesh});
            out.draws.push_back(d);
        }
    }
    if (drawData.empty())
        drawData.push_back({});
    out.drawData = gpu::createDeviceBufferWithData(ctx, drawData.data(), drawData.size() * sizeof(gpu::GpuDraw),
                                                   VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);

    out.lights = scene.lights;
    out.iesLights = std::any_of(scene.lights.begin(), scene.lights.end(), [](const scene::Light& l) { return l.ies >= 0; });
    for (const scene::Light& l : scene.lights) {
        glm::vec3 x(1, 0, 0);
        if (l.node >= 0 && size_t(l.node) < scene.nodes.size())
            x = glm::normalize(glm::vec3(scene.nodes[l.node].worldFromNode[0]));
        out.lightAxisX.push_back(x);
    }
    size_t lightBytes = std::max<size_t>(FL_UNIFORM_LIGHTS, scene.lights.size()) * sizeof(gpu::GpuLight);
    for (gpu::Buffer& b : out.lightBuffers)
        b = gpu::createBuffer(ctx, lightBytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                              gpu::MemoryKind::HostVisible);
    uploadIes(ctx, scene, out);
    uploadAmbient(ctx, environment, out);

    VkSamplerCreateInfo clampInfo{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    clampInfo.magFilter = clampInfo.minFilter = VK_FILTER_LINEAR;
    clampInfo.addressModeU = clampInfo.addressModeV = clampInfo.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    VK_CHECK(vkCreateSampler(ctx.device, &clampInfo, nullptr, &out.linearClamp));
    VkSamplerCreateInfo mipInfo = clampInfo;
    mipInfo.addressModeU = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    mipInfo.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
    mipInfo.maxLod = VK_LOD_CLAMP_NONE;
    VK_CHECK(vkCreateSampler(ctx.device, &mipInfo, nullptr, &out.linearRepeatMip));
}

void destroyGpuScene(const gpu::Context& ctx, GpuScene& s) {
    gpu::destroyBuffer(ctx, s.vertices);
    gpu::destroyBuffer(ctx, s.indices);
    gpu::destroyBuffer(ctx, s.materials);
    gpu::destroyBuffer(ctx, s.drawData);
    for (gpu::Image& i : s.images)
        gpu::destroyImage(ctx, i);
    for (VkSampler smp : s.samplers)
        vkDestroySampler(ctx.device, smp, nullptr);
    gpu::destroyImage(ctx, s.white);
    if (s.pool)
        vkDestroyDescriptorPool(ctx.device, s.pool, nullptr);
    if (s.textureSetLayout)
        vkDestroyDescriptorSetLayout(ctx.device, s.textureSetLayout, nullptr);
    for (gpu::Buffer& b : s.lightBuffers)
        gpu::destroyBuffer(ctx, b);
    gpu::destroyImage(ctx, s.iesArray);
    gpu::destroyImage(ctx, s.dfgLut);
    gpu::destroyImage(ctx, s.prefiltered);
    gpu::destroyBuffer(ctx, s.irradianceSh);
    if (s.linearClamp)
        vkDestroySampler(ctx.device, s.linearClamp, nullptr);
    if (s.linearRepeatMip)
        vkDestroySampler(ctx.device, s.linearRepeatMip, nullptr);
    s = GpuScene{};
}

} // namespace fl::render
