// glTF 2.0 files into the CPU scene (scene.h) with tinygltf; images decoded here with stb_image.
#include "scene/gltf_internal.h"

#include "core/error.h"
#include "core/input_limits.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <stb_image.h>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/matrix.hpp>

namespace fl::scene {

void Bounds::add(const glm::vec3& p) {
    min = glm::min(min, p);
    max = glm::max(max, p);
}
void Bounds::add(const Bounds& b) {
    if (b.empty()) return;
    add(b.min);
    add(b.max);
}
Bounds Bounds::transformed(const glm::mat4& m) const {
    Bounds out;
    if (empty()) return out;
    for (int i = 0; i < 8; ++i)
        out.add(glm::vec3(m * glm::vec4(i & 1 ? max.x : min.x, i & 2 ? max.y : min.y, i & 4 ? max.z : min.z, 1)));
    return out;
}

glm::mat3 TextureTransform::matrix() const {
    // KHR_texture_transform README: T * R * S with R = [cos sin; -sin cos] (rotation counter-clockwise in UV).
    float c = std::cos(rotationRad), s = std::sin(rotationRad);
    glm::mat3 t(1, 0, 0, 0, 1, 0, offset.x, offset.y, 1);
    glm::mat3 r(c, -s, 0, s, c, 0, 0, 0, 1);
    glm::mat3 sc(scale.x, 0, 0, 0, scale.y, 0, 0, 0, 1);
    return t * r * sc;
}

namespace gltf {

void fail(const Context& c, const std::string& where, const std::string& what) {
    throwUserError(c.file + ": " + where + ": " + what);
}

void checkIndex(const Context& c, const std::string& where, const char* kind, int index, size_t count) {
    if (index < 0 || size_t(index) >= count)
        fail(c, where, std::string(kind) + " " + std::to_string(index) + " out of range (the file has " +
                           std::to_string(count) + ")");
}

const tinygltf::Value* member(const tinygltf::Value& object, const char* key) {
    if (!object.IsObject() || !object.Has(key)) return nullptr;
    return &object.Get(key);
}

double numberOr(const tinygltf::Value& object, const char* key, double fallback) {
    const tinygltf::Value* v = member(object, key);
    return v && v->IsNumber() ? v->GetNumberAsDouble() : fallback;
}

const tinygltf::Value* extension(const tinygltf::ExtensionMap& map, const char* name) {
    auto it = map.find(name);
    return it == map.end() ? nullptr : &it->second;
}

namespace {

const std::set<std::string> kSupportedExtensions = {
    "KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_materials_ior", "KHR_texture_transform",
    "EXT_lights_ies"};

struct ImageLoaderData {
    bool decode = true;
};

// tinygltf image callback: any stb_image format, always RGBA8 (16-bit PNGs are reduced to 8 bits).
bool loadImage(tinygltf::Image* image, const int index, std::string* err, std::string*, int, int,
               const unsigned char* bytes, int size, void* user) {
    if (!static_cast<ImageLoaderData*>(user)->decode) return true;
    int w = 0, h = 0, comp = 0;
    if (stbi_info_from_memory(bytes, size, &w, &h, &comp) &&
        (w <= 0 || h <= 0 || uint64_t(w) > limits::kMaxImageDimension || uint64_t(h) > limits::kMaxImageDimension ||
         uint64_t(w) * uint64_t(h) > limits::kMaxImagePixels)) {
        if (err)
            *err += "images[" + std::to_string(index) + "]: " + std::to_string(w) + " x " + std::to_string(h) +
                    " pixels is beyond the maximum " + std::to_string(limits::kMaxImageDimension) +
                    " per side and " + std::to_string(limits::kMaxImagePixels) + " pixels\n";
        return false;
    }
    unsigned char* pixels = stbi_load_from_memory(bytes, size, &w, &h, &comp, 4);
    if (!pixels) {
        if (err) *err += "images[" + std::to_string(index) + "]: cannot decode (" + stbi_failure_reason() + ")\n";
        return false;
    }
    image->width = w;
    image->height = h;
    image->component = 4;
    image->bits = 8;
    image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    image->image.assign(pixels, pixels + size_t(w) * h * 4);
    stbi_image_free(pixels);
    return true;
}

glm::mat4 parentFromNodeOf(const tinygltf::Node& n) {
    if (n.matrix.size() == 16) {
        glm::mat4 m;
        for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = float(n.matrix[size_t(i)]); // column-major as glTF
        return m;
    }
    glm::mat4 t(1.0f), r(1.0f), s(1.0f);
    if (n.translation.size() == 3)
        t = glm::translate(glm::mat4(1.0f), glm::vec3(n.translation[0], n.translation[1], n.translation[2]));
    if (n.rotation.size() == 4) // glTF stores x, y, z, w; glm::quat's constructor takes w first
        r = glm::mat4_cast(glm::normalize(glm::quat(float(n.rotation[3]), float(n.rotation[0]),
                                                    float(n.rotation[1]), float(n.rotation[2]))));
    if (n.scale.size() == 3) s = glm::scale(glm::mat4(1.0f), glm::vec3(n.scale[0], n.scale[1], n.scale[2]));
    return t * r * s;
}

void loadNodes(Context& c) {
    const auto& nodes = c.model.nodes;
    c.scene.nodes.resize(nodes.size());
    for (size_t i = 0; i < nodes.size(); ++i) {
        Node& n = c.scene.nodes[i];
        const tinygltf::Node& in = nodes[i];
        const std::string where = "nodes[" + std::to_string(i) + "]";
        n.name = in.name;
        n.parentFromNode = parentFromNodeOf(in);
        if (in.mesh >= 0) checkIndex(c, where + ".mesh", "mesh", in.mesh, c.model.meshes.size());
        if (in.camera >= 0) checkIndex(c, where + ".camera", "camera", in.camera, c.model.cameras.size());
        n.mesh = in.mesh;
        n.camera = in.camera;
        for (int child : in.children) {
            checkIndex(c, where + ".children", "node", child, nodes.size());
            if (c.scene.nodes[size_t(child)].parent >= 0 || size_t(child) == i)
                fail(c, where + ".children", "node " + std::to_string(child) + " has more than one parent");
            c.scene.nodes[size_t(child)].parent = int32_t(i);
            n.children.push_back(child);
        }
    }
    for (size_t i = 0; i < nodes.size(); ++i) {
        size_t steps = 0;
        for (int p = c.scene.nodes[i].parent; p >= 0; p = c.scene.nodes[size_t(p)].parent)
            if (++steps > nodes.size()) fail(c, "nodes[" + std::to_string(i) + "]", "the node hierarchy has a cycle");
    }
    std::vector<int> roots;
    int sceneIndex = c.model.defaultScene >= 0 ? c.model.defaultScene : 0;
    if (!c.model.scenes.empty()) {
        checkIndex(c, "scene", "scene", sceneIndex, c.model.scenes.size());
        const tinygltf::Value& extras = c.model.scenes[size_t(sceneIndex)].extras;
        if (extras.IsObject() && extras.Has("flarelab_ev100")) {
            const tinygltf::Value& ev = extras.Get("flarelab_ev100");
            if (!ev.IsNumber() || !std::isfinite(ev.GetNumberAsDouble()))
                fail(c, "scenes[" + std::to_string(sceneIndex) + "].extras.flarelab_ev100", "must be a finite number");
            c.scene.hasSuggestedEv100 = true;
            c.scene.suggestedEv100 = float(ev.GetNumberAsDouble());
        }
        for (int r : c.model.scenes[size_t(sceneIndex)].nodes) {
            checkIndex(c, "scenes[" + std::to_string(sceneIndex) + "].nodes", "node", r, nodes.size());
            if (c.scene.nodes[size_t(r)].parent >= 0)
                fail(c, "scenes[" + std::to_string(sceneIndex) + "].nodes", "node " + std::to_string(r) + " is not a root");
            roots.push_back(r);
        }
    } else {
        for (size_t i = 0; i < nodes.size(); ++i)
            if (c.scene.nodes[i].parent < 0) roots.push_back(int(i));
    }
    // Depth first from the roots; every node has at most one parent, so no node is visited twice.
    std::vector<std::pair<int, glm::mat4>> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, glm::mat4(1.0f)});
    size_t visited = 0;
    while (!stack.empty()) {
        auto [index, worldFromParent] = stack.back();
        stack.pop_back();
        Node& n = c.scene.nodes[size_t(index)];
        if (++visited > nodes.size()) fail(c, "nodes", "the node hierarchy has a cycle");
        n.inScene = true;
        n.worldFromNode = worldFromParent * n.parentFromNode;
        for (auto it = n.children.rbegin(); it != n.children.rend(); ++it) stack.push_back({*it, n.worldFromNode});
    }
}

void loadInstancesAndCameras(Context& c, const LoadOptions& options) {
    Scene& s = c.scene;
    for (size_t i = 0; i < s.nodes.size(); ++i) {
        const Node& n = s.nodes[i];
        if (!n.inScene) continue;
        if (n.mesh >= 0) {
            MeshInstance inst;
            inst.node = uint32_t(i);
            inst.mesh = uint32_t(n.mesh);
            inst.worldFromMesh = n.worldFromNode;
            inst.normalWorldFromMesh = glm::mat4(glm::inverseTranspose(glm::mat3(n.worldFromNode)));
            inst.mirrored = glm::determinant(glm::mat3(n.worldFromNode)) < 0.0f;
            const Mesh& mesh = s.meshes[size_t(n.mesh)];
            for (uint32_t p = 0; p < mesh.primitiveCount; ++p)
                s.bounds.add(s.primitives[mesh.firstPrimitive + p].boundsMesh.transformed(n.worldFromNode));
            s.instances.push_back(inst);
        }
        if (n.camera >= 0) {
            const tinygltf::Camera& in = c.model.cameras[size_t(n.camera)];
            Camera cam;
            cam.name = in.name.empty() ? n.name : in.name;
            cam.node = int32_t(i);
            cam.worldFromCamera = n.worldFromNode;
            if (in.type == "orthographic") {
                cam.type = CameraType::Orthographic;
                cam.xmag = float(in.orthographic.xmag);
                cam.ymag = float(in.orthographic.ymag);
                cam.znear = float(in.orthographic.znear);
                cam.zfar = float(in.orthographic.zfar);
            } else {
                cam.yfovRad = float(in.perspective.yfov);
                cam.aspectRatio = float(in.perspective.aspectRatio);
                cam.znear = float(in.perspective.znear);
                cam.zfar = float(in.perspective.zfar);
            }
            s.cameras.push_back(cam);
        }
    }
    if (options.cameraIndex >= 0) {
        if (size_t(options.cameraIndex) >= s.cameras.size())
            throwUserError(c.file + ": camera " + std::to_string(options.cameraIndex) + " asked for, the scene has " +
                           std::to_string(s.cameras.size()) + (s.cameras.size() == 1 ? " camera" : " cameras"));
        s.activeCamera = options.cameraIndex;
    } else {
        s.activeCamera = s.cameras.empty() ? -1 : 0;
    }
}

} // namespace
} // namespace gltf

Scene loadGltf(const std::string& path, const LoadOptions& options) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::exists(path, ec)) throwUserError(path + ": cannot open (" + (ec ? ec.message() : "no such file") + ")");
    tinygltf::Model model;
    tinygltf::TinyGLTF loader;
    gltf::ImageLoaderData imageData{options.loadImages};
    loader.SetImageLoader(&gltf::loadImage, &imageData);
    std::string err, warn;
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
    bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                            : loader.LoadASCIIFromFile(&model, &err, &warn, path);
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    if (!ok) throwUserError(path + ": " + (err.empty() ? std::string("cannot load") : err));

    Scene scene;
    scene.path = path;
    gltf::Context c{model, path, fs::path(path).parent_path(), scene};
    for (const std::string& e : model.extensionsRequired)
        if (!gltf::kSupportedExtensions.count(e))
            throwUserError(path + ": extensionsRequired: extension " + e + " is not supported");
    for (const std::string& e : model.extensionsUsed)
        if (!gltf::kSupportedExtensions.count(e))
            scene.warnings.push_back(path + ": extensionsUsed: optional extension " + e + " is not supported, ignored");
    if (!warn.empty()) scene.warnings.push_back(path + ": " + warn);

    gltf::loadImagesSamplersTextures(c);
    gltf::loadMaterials(c);
    gltf::loadMeshes(c);
    gltf::loadNodes(c);
    gltf::loadInstancesAndCameras(c, options);
    gltf::loadLights(c);
    return scene;
}

} // namespace fl::scene
