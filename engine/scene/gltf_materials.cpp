#include "scene/gltf_internal.h"

namespace fl::scene::gltf {
namespace {

Filter filterOf(int f) { return f == TINYGLTF_TEXTURE_FILTER_NEAREST ? Filter::Nearest : Filter::Linear; }
Wrap wrapOf(int w) {
    if (w == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return Wrap::ClampToEdge;
    if (w == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT) return Wrap::MirroredRepeat;
    return Wrap::Repeat;
}

TextureSlot slotOf(Context& c, const std::string& where, int index, int texCoord,
                   const tinygltf::ExtensionMap& extensions) {
    TextureSlot slot;
    if (index < 0) return slot;
    checkIndex(c, where, "texture", index, c.model.textures.size());
    slot.texture = index;
    slot.texCoord = uint32_t(std::max(texCoord, 0));
    if (const tinygltf::Value* t = extension(extensions, "KHR_texture_transform")) {
        if (const tinygltf::Value* o = member(*t, "offset"); o && o->IsArray() && o->ArrayLen() == 2)
            slot.transform.offset = {float(o->Get(0).GetNumberAsDouble()), float(o->Get(1).GetNumberAsDouble())};
        if (const tinygltf::Value* s = member(*t, "scale"); s && s->IsArray() && s->ArrayLen() == 2)
            slot.transform.scale = {float(s->Get(0).GetNumberAsDouble()), float(s->Get(1).GetNumberAsDouble())};
        slot.transform.rotationRad = float(numberOr(*t, "rotation", 0.0));
        if (member(*t, "texCoord")) slot.texCoord = uint32_t(numberOr(*t, "texCoord", 0.0));
    }
    if (slot.texCoord != 0)
        c.scene.warnings.push_back(c.file + ": " + where + ": uses TEXCOORD_" + std::to_string(slot.texCoord) +
                                   ", only TEXCOORD_0 is loaded");
    return slot;
}

void markColorSpace(Context& c, const TextureSlot& slot, bool srgb, const std::string& where,
                    std::vector<int>& usage) {
    if (slot.texture < 0) return;
    int image = c.scene.textures[size_t(slot.texture)].image;
    if (image < 0) return;
    int code = srgb ? 1 : 2;
    if (usage[size_t(image)] != 0 && usage[size_t(image)] != code)
        c.scene.warnings.push_back(c.file + ": " + where + ": image " + std::to_string(image) +
                                   " is used both as colour (sRGB) and as data (linear); loaded as sRGB");
    usage[size_t(image)] |= code;
    if (srgb) c.scene.images[size_t(image)].srgb = true;
}

} // namespace

void loadImagesSamplersTextures(Context& c) {
    for (const tinygltf::Image& in : c.model.images) {
        Image img;
        img.name = in.name;
        if (in.width > 0 && in.height > 0 && in.component == 4 && in.bits == 8) {
            img.width = uint32_t(in.width);
            img.height = uint32_t(in.height);
            img.rgba8 = in.image;
        }
        c.scene.images.push_back(std::move(img));
    }
    for (const tinygltf::Sampler& in : c.model.samplers) {
        Sampler s;
        s.magFilter = filterOf(in.magFilter);
        int m = in.minFilter;
        s.minFilter = (m == TINYGLTF_TEXTURE_FILTER_NEAREST || m == TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST ||
                       m == TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR)
                          ? Filter::Nearest
                          : Filter::Linear;
        s.mipmaps = !(m == TINYGLTF_TEXTURE_FILTER_NEAREST || m == TINYGLTF_TEXTURE_FILTER_LINEAR);
        s.mipmapFilter = (m == TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST ||
                          m == TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST)
                             ? Filter::Nearest
                             : Filter::Linear;
        s.wrapS = wrapOf(in.wrapS);
        s.wrapT = wrapOf(in.wrapT);
        c.scene.samplers.push_back(s);
    }
    for (size_t i = 0; i < c.model.textures.size(); ++i) {
        const tinygltf::Texture& in = c.model.textures[i];
        std::string where = "textures[" + std::to_string(i) + "]";
        Texture t;
        if (in.source >= 0) checkIndex(c, where + ".source", "image", in.source, c.model.images.size());
        if (in.sampler >= 0) checkIndex(c, where + ".sampler", "sampler", in.sampler, c.model.samplers.size());
        t.image = in.source;
        t.sampler = in.sampler;
        if (in.source < 0)
            c.scene.warnings.push_back(c.file + ": " + where + ": no image source (an extension's format?)");
        c.scene.textures.push_back(t);
    }
}

void loadMaterials(Context& c) {
    std::vector<int> usage(c.scene.images.size(), 0);
    for (size_t i = 0; i < c.model.materials.size(); ++i) {
        const tinygltf::Material& in = c.model.materials[i];
        const std::string where = "materials[" + std::to_string(i) + "]";
        Material m;
        m.name = in.name;
        const auto& pbr = in.pbrMetallicRoughness;
        if (pbr.baseColorFactor.size() == 4)
            m.baseColorFactor = {float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]),
                                 float(pbr.baseColorFactor[2]), float(pbr.baseColorFactor[3])};
        m.metallicFactor = float(pbr.metallicFactor);
        m.roughnessFactor = float(pbr.roughnessFactor);
        if (in.emissiveFactor.size() == 3)
            m.emissiveFactor = {float(in.emissiveFactor[0]), float(in.emissiveFactor[1]), float(in.emissiveFactor[2])};
        if (const tinygltf::Value* e = extension(in.extensions, "KHR_materials_emissive_strength"))
            m.emissiveStrength = float(numberOr(*e, "emissiveStrength", 1.0));
        if (const tinygltf::Value* e = extension(in.extensions, "KHR_materials_ior"))
            m.ior = float(numberOr(*e, "ior", 1.5));
        if (in.alphaMode == "MASK") m.alphaMode = AlphaMode::Mask;
        else if (in.alphaMode == "BLEND") m.alphaMode = AlphaMode::Blend;
        else if (!in.alphaMode.empty() && in.alphaMode != "OPAQUE")
            fail(c, where + ".alphaMode", "'" + in.alphaMode + "' is not OPAQUE, MASK or BLEND");
        m.alphaCutoff = float(in.alphaCutoff);
        m.doubleSided = in.doubleSided;
        m.baseColor = slotOf(c, where + ".pbrMetallicRoughness.baseColorTexture", pbr.baseColorTexture.index,
                             pbr.baseColorTexture.texCoord, pbr.baseColorTexture.extensions);
        m.metallicRoughness =
            slotOf(c, where + ".pbrMetallicRoughness.metallicRoughnessTexture", pbr.metallicRoughnessTexture.index,
                   pbr.metallicRoughnessTexture.texCoord, pbr.metallicRoughnessTexture.extensions);
        m.normal = slotOf(c, where + ".normalTexture", in.normalTexture.index, in.normalTexture.texCoord,
                          in.normalTexture.extensions);
        m.normalScale = float(in.normalTexture.scale);
        m.occlusion = slotOf(c, where + ".occlusionTexture", in.occlusionTexture.index,
                             in.occlusionTexture.texCoord, in.occlusionTexture.extensions);
        m.occlusionStrength = float(in.occlusionTexture.strength);
        m.emissive = slotOf(c, where + ".emissiveTexture", in.emissiveTexture.index, in.emissiveTexture.texCoord,
                            in.emissiveTexture.extensions);
        markColorSpace(c, m.baseColor, true, where, usage);
        markColorSpace(c, m.emissive, true, where, usage);
        markColorSpace(c, m.metallicRoughness, false, where, usage);
        markColorSpace(c, m.normal, false, where, usage);
        markColorSpace(c, m.occlusion, false, where, usage);
        c.scene.materials.push_back(std::move(m));
    }
}

} // namespace fl::scene::gltf
