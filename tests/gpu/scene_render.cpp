#include "gpu/scene_render.h"

#include <gtest/gtest.h>

#include "render/session.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <glm/gtc/quaternion.hpp>

namespace fl::test {

Rendered renderScene(const std::string& scenePath, uint32_t width, uint32_t height,
                     const std::function<void(render::FrameSettings&)>& adjust, const std::string& environment,
                     float environmentNits) {
    Rendered r;
    r.width = width;
    r.height = height;
    render::Session session;
    render::SessionOptions options;
    options.width = width;
    options.height = height;
    options.validate = true;
    session.init(options);
    render::SceneSetupOptions setup;
    setup.scenePath = scenePath;
    setup.environmentPath = environment;
    setup.environmentNits = environmentNits;
    std::unique_ptr<render::LoadedScene> scene =
        render::setUpScene(session.context(), session.renderer(), setup, r.settings);
    r.settings.exposure = 1.0;
    r.settings.ambient = false;
    r.settings.sky = false;
    r.settings.shadows = false;
    if (adjust)
        adjust(r.settings);
    session.frameLoop().runFrame([&](VkCommandBuffer cmd, const gpu::PresentTarget& t, gpu::GpuTimer& timer) {
        session.renderer().record(cmd, t, timer, r.settings);
    });
    session.frameLoop().waitIdle();
    r.hdr = session.renderer().readbackHdr();
    render::tearDownScene(session.context(), session.renderer(), *scene);
    r.validationMessages = session.shutdown();
    // Here and not in each test, so that no render can forget it (some tests only looked at the pixels).
    EXPECT_EQ(r.validationMessages, 0u) << "validation messages while rendering " << scenePath;
    return r;
}

namespace {

void appendFloats(std::vector<uint8_t>& bin, const std::vector<float>& v) {
    const uint8_t* p = reinterpret_cast<const uint8_t*>(v.data());
    bin.insert(bin.end(), p, p + v.size() * 4);
}

} // namespace

std::string writeTestScene(const std::string& dir, const TestScene& s) {
    std::vector<float> positions, normals;
    std::vector<uint32_t> indices;
    if (s.sphereInsteadOfPlane) {
        const int rings = 64, segments = 128;
        for (int r = 0; r <= rings; ++r)
            for (int g = 0; g <= segments; ++g) {
                double theta = M_PI * r / rings, phi = 2 * M_PI * g / segments;
                double x = std::sin(theta) * std::cos(phi), y = std::cos(theta), z = -std::sin(theta) * std::sin(phi);
                positions.insert(positions.end(), {float(x), float(y), float(z)});
                normals.insert(normals.end(), {float(x), float(y), float(z)});
            }
        for (int r = 0; r < rings; ++r)
            for (int g = 0; g < segments; ++g) {
                uint32_t a = r * (segments + 1) + g, b = a + segments + 1;
                indices.insert(indices.end(), {a, b, b + 1, a, b + 1, a + 1});
            }
    } else {
        float h = s.planeHalfSize;
        positions = {-h, 0, -h, -h, 0, h, h, 0, h, h, 0, -h};
        normals = {0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0};
        indices = {0, 1, 2, 0, 2, 3};
    }
    std::vector<uint8_t> bin;
    appendFloats(bin, positions);
    size_t normalOffset = bin.size();
    appendFloats(bin, normals);
    size_t indexOffset = bin.size();
    const uint8_t* ip = reinterpret_cast<const uint8_t*>(indices.data());
    bin.insert(bin.end(), ip, ip + indices.size() * 4);
    glm::vec3 lo(1e9f), hi(-1e9f);
    for (size_t i = 0; i < positions.size(); i += 3)
        for (int c = 0; c < 3; ++c) {
            lo[c] = std::min(lo[c], positions[i + c]);
            hi[c] = std::max(hi[c], positions[i + c]);
        }
    nlohmann::json g;
    g["asset"] = {{"version", "2.0"}};
    g["buffers"] = {{{"byteLength", bin.size()}, {"uri", "test.bin"}}};
    size_t vertexCount = positions.size() / 3;
    g["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", normalOffset}},
                        {{"buffer", 0}, {"byteOffset", normalOffset}, {"byteLength", indexOffset - normalOffset}},
                        {{"buffer", 0}, {"byteOffset", indexOffset}, {"byteLength", indices.size() * 4}}};
    g["accessors"] = {{{"bufferView", 0}, {"componentType", 5126}, {"count", vertexCount}, {"type", "VEC3"},
                       {"min", {lo.x, lo.y, lo.z}}, {"max", {hi.x, hi.y, hi.z}}},
                      {{"bufferView", 1}, {"componentType", 5126}, {"count", vertexCount}, {"type", "VEC3"}},
                      {{"bufferView", 2}, {"componentType", 5125}, {"count", indices.size()}, {"type", "SCALAR"}}};
    g["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}}, {"indices", 2}, {"material", 0}}}}}};
    g["materials"] = s.materials;
    nlohmann::json nodes = nlohmann::json::array({{{"mesh", 0}}});
    for (const nlohmann::json& n : s.extraNodes)
        nodes.push_back(n);
    g["nodes"] = nodes;
    nlohmann::json roots = nlohmann::json::array();
    for (size_t i = 0; i < nodes.size(); ++i)
        roots.push_back(i);
    g["scenes"] = {{{"nodes", roots}}};
    g["scene"] = 0;
    g["extensionsUsed"] = {"KHR_lights_punctual", "KHR_materials_ior"};
    g["extensions"]["KHR_lights_punctual"]["lights"] = s.lights;
    std::filesystem::create_directories(dir);
    std::ofstream(dir + "/test.bin", std::ios::binary).write(reinterpret_cast<const char*>(bin.data()), bin.size());
    std::ofstream(dir + "/test.gltf") << g.dump(1);
    return dir + "/test.gltf";
}

glm::dvec3 pixelRay(const render::Camera& c, uint32_t w, uint32_t h, double x, double y) {
    glm::dvec3 forward = glm::normalize(glm::dvec3(c.targetWorld - c.positionWorld));
    glm::dvec3 right = glm::normalize(glm::cross(forward, glm::dvec3(c.upWorld)));
    glm::dvec3 up = glm::cross(right, forward);
    double t = std::tan(c.verticalFovDeg * M_PI / 360.0);
    double aspect = double(w) / h;
    return glm::normalize(forward + (2.0 * x / w - 1.0) * t * aspect * right + (1.0 - 2.0 * y / h) * t * up);
}

nlohmann::json lookRotation(glm::dvec3 forward, glm::dvec3 up) {
    glm::dvec3 z = -glm::normalize(forward);
    glm::dvec3 x = glm::normalize(glm::cross(up, z));
    glm::dvec3 y = glm::cross(z, x);
    glm::dquat q = glm::quat_cast(glm::dmat3(x, y, z));
    return {q.x, q.y, q.z, q.w};
}

} // namespace fl::test
