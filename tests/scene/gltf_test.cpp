// Every scene in scenes/ loads with the counts its JSON holds (read here with nlohmann::json, not
// tinygltf); hand-composed transforms; bad files give clear messages.
#include "scene/environment.h"
#include "scene/scene.h"
#include "scene/sun.h"

#include "core/error.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include <glm/geometric.hpp>

using namespace fl::scene;
namespace fs = std::filesystem;

namespace {

std::string repo(const std::string& rel) { return std::string(FLARELAB_REPO_DIR) + "/" + rel; }
std::string data(const std::string& rel) { return std::string(FLARELAB_TEST_DATA) + "/scene/" + rel; }

std::string errorOf(const std::string& path) {
    try {
        loadGltf(path);
    } catch (const fl::UserError& e) {
        return e.what();
    }
    return "no error";
}

std::string writeTemp(const std::string& name, const std::string& text) {
    fs::path dir = fs::temp_directory_path() / "flarelab_scene_tests";
    fs::create_directories(dir);
    fs::path p = dir / name;
    std::ofstream(p) << text;
    return p.string();
}

void expectNear(const glm::vec3& a, const glm::vec3& b, float eps = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}

} // namespace

TEST(Gltf, EveryScenePathLoadsWithTheFilesCounts) {
    int count = 0;
    for (const auto& entry : fs::recursive_directory_iterator(repo("scenes"))) {
        if (entry.path().extension() != ".gltf") continue;
        ++count;
        SCOPED_TRACE(entry.path().string());
        nlohmann::json j = nlohmann::json::parse(std::ifstream(entry.path()));
        auto size = [&](const char* key) { return j.contains(key) ? j[key].size() : size_t(0); };
        Scene s = loadGltf(entry.path().string());
        EXPECT_EQ(s.meshes.size(), size("meshes"));
        EXPECT_EQ(s.materials.size(), size("materials"));
        EXPECT_EQ(s.textures.size(), size("textures"));
        EXPECT_EQ(s.images.size(), size("images"));
        size_t primitives = 0;
        for (auto& m : j["meshes"]) primitives += m["primitives"].size();
        EXPECT_EQ(s.primitives.size(), primitives);
        EXPECT_FALSE(s.bounds.empty());
        for (const Image& img : s.images) {
            EXPECT_GT(img.width, 0u);
            EXPECT_EQ(img.rgba8.size(), size_t(img.width) * img.height * 4);
        }
        for (const Primitive& p : s.primitives) {
            EXPECT_EQ(p.indexCount % 3, 0u);
            for (uint32_t i = 0; i < p.indexCount; ++i) ASSERT_LT(s.indices[p.firstIndex + i], p.vertexCount);
        }
        for (const Primitive& p : s.primitives) {
            for (uint32_t i = 0; i < p.vertexCount; ++i) {
                const Vertex& v = s.vertices[p.firstVertex + i];
                ASSERT_NEAR(glm::length(v.normal), 1.0f, 1e-3f);
                ASSERT_TRUE(v.tangent.w == 1.0f || v.tangent.w == -1.0f);
                if (!p.generatedTangents) continue; // the file's own tangents need not be orthogonal
                ASSERT_NEAR(glm::length(glm::vec3(v.tangent)), 1.0f, 1e-3f);
                ASSERT_NEAR(glm::dot(v.normal, glm::vec3(v.tangent)), 0.0f, 1e-3f);
            }
        }
        EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
    }
    EXPECT_GE(count, 8);
}

TEST(Gltf, BlenderSamples) {
    Scene mask = loadGltf(repo("scenes/gltf-blender-io/01_alpha_mask/01_alpha_mask.gltf"));
    ASSERT_EQ(mask.materials.size(), 1u);
    EXPECT_EQ(mask.materials[0].alphaMode, AlphaMode::Mask);
    ASSERT_GE(mask.materials[0].baseColor.texture, 0);
    EXPECT_TRUE(mask.images[0].srgb);
    Scene tex = loadGltf(repo("scenes/gltf-blender-io/01_textured_sphere/01_textured_sphere.gltf"));
    const Material& m = tex.materials[0];
    ASSERT_GE(m.normal.texture, 0);
    EXPECT_FALSE(tex.images[size_t(tex.textures[size_t(m.normal.texture)].image)].srgb);
    EXPECT_TRUE(tex.images[size_t(tex.textures[size_t(m.baseColor.texture)].image)].srgb);
    // Hierarchy: Flat_Sphere (translation 4,4,0) is a child of Cube (identity).
    Scene h = loadGltf(repo("scenes/gltf-blender-io/02_node_hierarchy/02_node_hierarchy.gltf"));
    ASSERT_EQ(h.nodes.size(), 3u);
    EXPECT_EQ(h.nodes[2].parent, 1);
    expectNear(glm::vec3(h.nodes[2].worldFromNode[3]), {4, 4, 0});
    // Its node "Camera" carries no camera object: no camera, the renderer frames the bounds.
    EXPECT_TRUE(h.cameras.empty());
    EXPECT_EQ(h.activeCamera, -1);
}

TEST(Gltf, HierarchyEmbeddedBufferFlatNormalsLights) {
    Scene s = loadGltf(data("hierarchy.gltf"));
    // Parent: T(1,2,3) R_y(90) S(2); Child: T(1,0,0) -> (1,2,3) + R_y(90) (2,0,0) = (1,2,3) + (0,0,-2).
    expectNear(glm::vec3(s.nodes[1].worldFromNode[3]), {1, 2, 1});
    // Grandchild matrix T(0,5,0): (1,2,1) + R_y(90) S(2) (0,5,0) = (1,12,1).
    expectNear(glm::vec3(s.nodes[2].worldFromNode[3]), {1, 12, 1});
    ASSERT_EQ(s.instances.size(), 1u);
    // Triangle (0,0,0) (1,0,0) (0,1,0) has the flat normal +Z in its space, +Z -> R_y(90) -> +X.
    ASSERT_EQ(s.primitives.size(), 1u);
    EXPECT_TRUE(s.primitives[0].generatedNormals);
    expectNear(s.vertices[0].normal, {0, 0, 1});
    expectNear(glm::normalize(glm::vec3(s.instances[0].normalWorldFromMesh * glm::vec4(0, 0, 1, 0))), {1, 0, 0});
    expectNear(glm::vec3(s.vertices[0].tangent), {1, 0, 0}); // u runs along +X
    // World bounds: the triangle scaled by 2 and turned: x in [1,1], y in [2,4], z in [-1,1]... z = 1 - 2u.
    expectNear(s.bounds.min, {1, 2, -1});
    expectNear(s.bounds.max, {1, 4, 1});
    ASSERT_EQ(s.lights.size(), 1u);
    const Light& l = s.lights[0];
    EXPECT_EQ(l.type, LightType::Point);
    expectNear(l.positionWorld, {1, 12, 1});
    EXPECT_EQ(l.kelvin, 2700.0f);
    EXPECT_GT(l.colorLinear.r, l.colorLinear.b);
    ASSERT_EQ(l.ies, 0);
    EXPECT_FLOAT_EQ(l.iesScale, 2.0f);
    EXPECT_FLOAT_EQ(l.intensity, 200.0f);
    EXPECT_DOUBLE_EQ(s.iesProfiles[0].candelaAt(45, 0), 80.0);
    ASSERT_EQ(s.cameras.size(), 1u);
    EXPECT_EQ(s.cameras[0].type, CameraType::Orthographic);
    EXPECT_FLOAT_EQ(s.cameras[0].xmag, 2.0f);
    EXPECT_FALSE(findSun(s).present);
}

TEST(Gltf, GlbWithEmbeddedImageMaskAndTextureTransform) {
    Scene s = loadGltf(data("embedded.glb"));
    ASSERT_EQ(s.images.size(), 1u);
    ASSERT_EQ(s.images[0].width, 2u);
    // Pixel (0,0) red opaque, (1,0) blue transparent.
    EXPECT_EQ(s.images[0].rgba8[0], 255);
    EXPECT_EQ(s.images[0].rgba8[3], 255);
    EXPECT_EQ(s.images[0].rgba8[4 + 2], 255);
    EXPECT_EQ(s.images[0].rgba8[4 + 3], 0);
    const Material& m = s.materials[0];
    EXPECT_EQ(m.alphaMode, AlphaMode::Mask);
    EXPECT_FLOAT_EQ(m.alphaCutoff, 0.3f);
    EXPECT_TRUE(m.doubleSided);
    // KHR_texture_transform: uv (1, 0) -> scale (2, 0) -> rotate 90 deg: (x cos + y sin, -x sin + y cos)
    // = (0, -2) -> offset (0.5, 0): (0.5, -2).
    glm::vec3 uv = m.baseColor.transform.matrix() * glm::vec3(1, 0, 1);
    EXPECT_NEAR(uv.x, 0.5f, 1e-5f);
    EXPECT_NEAR(uv.y, -2.0f, 1e-5f);
    EXPECT_EQ(s.activeCamera, -1); // no camera: the renderer frames the bounds
}

TEST(Gltf, ScenesLightsAndSun) {
    Scene v = loadGltf(repo("scenes/validation.gltf"));
    EXPECT_EQ(v.instances.size(), 26u);
    ASSERT_EQ(v.lights.size(), 3u);
    EXPECT_EQ(v.lights[0].type, LightType::Directional);
    EXPECT_EQ(v.lights[2].type, LightType::Spot);
    expectNear(v.lights[2].directionWorld, {0, -1, 0});
    EXPECT_FLOAT_EQ(v.lights[1].rangeMeters, 20.0f);
    Scene room = loadGltf(repo("scenes/light_room.gltf"));
    ASSERT_EQ(room.iesProfiles.size(), 1u);
    int ies = 0, warm = 0, cool = 0;
    for (const Light& l : room.lights) {
        ies += l.ies >= 0;
        warm += l.kelvin == 2700.0f;
        cool += l.kelvin == 6500.0f;
    }
    EXPECT_EQ(ies, 1);
    EXPECT_EQ(warm, 1);
    EXPECT_EQ(cool, 1);
    Scene out = loadGltf(repo("scenes/outdoor.gltf"));
    SunInfo sun = findSun(out);
    ASSERT_TRUE(sun.present);
    EXPECT_FLOAT_EQ(sun.illuminanceLux, 100000.0f);
    EXPECT_NEAR(sun.directionToSun.y, std::sin(4.0 * 3.14159265 / 180.0), 1e-4);
    EXPECT_LT(sun.directionToSun.z, -0.99f); // ahead of the camera, which looks along -Z
    EXPECT_NEAR(sun.radianceNits, 100000.0f / 6.7204071e-5f, 1e4f);
    // LampHead0: post T(-4,3,-12) R_y(90); head T(1.5,3,0) -> (-4, 6, -13.5).
    for (const Node& n : out.nodes)
        if (n.name == "LampHead0") expectNear(glm::vec3(n.worldFromNode[3]), {-4, 6, -13.5});
    EXPECT_GE(out.materials.size(), 5u);
    bool emissive = false;
    for (const Material& m : out.materials) emissive |= m.emissiveStrength == 5000.0f;
    EXPECT_TRUE(emissive);
}

TEST(Gltf, CameraOption) {
    EXPECT_EQ(loadGltf(repo("scenes/validation.gltf"), {0, false}).activeCamera, 0);
    try {
        loadGltf(repo("scenes/validation.gltf"), {3, false});
        FAIL();
    } catch (const fl::UserError& e) {
        EXPECT_NE(std::string(e.what()).find("camera 3 asked for, the scene has 1 camera"), std::string::npos);
    }
}

TEST(Gltf, BadFiles) {
    EXPECT_EQ(errorOf("/nonexistent/scene.gltf"), "/nonexistent/scene.gltf: cannot open (no such file)");
    std::string bad = writeTemp("bad.gltf", "{ \"asset\": { \"version\": \"2.0\" ");
    EXPECT_NE(errorOf(bad).find("bad.gltf: "), std::string::npos);
    EXPECT_NE(errorOf(bad).find("parse error"), std::string::npos) << errorOf(bad);
    std::string req = writeTemp("req.gltf", R"({"asset":{"version":"2.0"},
        "extensionsUsed":["KHR_draco_mesh_compression"],"extensionsRequired":["KHR_draco_mesh_compression"]})");
    EXPECT_EQ(errorOf(req), req + ": extensionsRequired: extension KHR_draco_mesh_compression is not supported");
    std::string opt = writeTemp("opt.gltf", R"({"asset":{"version":"2.0"},"extensionsUsed":["KHR_materials_sheen"]})");
    Scene s = loadGltf(opt);
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("KHR_materials_sheen"), std::string::npos);
    std::string range = writeTemp("range.gltf", R"({"asset":{"version":"2.0"},
        "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]},{"primitives":[{"attributes":{"POSITION":7}}]}]})");
    EXPECT_EQ(errorOf(range),
              range + ": meshes[0].primitives[0].attributes.POSITION: accessor 0 out of range (the file has 0)");
    std::string idx = writeTemp("idx.gltf", R"({"asset":{"version":"2.0"},
        "buffers":[{"byteLength":12,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAA"}],
        "bufferViews":[{"buffer":0,"byteLength":12}],
        "accessors":[{"bufferView":0,"componentType":5126,"count":1,"type":"VEC3"},
                     {"bufferView":0,"componentType":5125,"count":3,"type":"SCALAR"}],
        "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":9}]}]})");
    // tinygltf checks this one itself while parsing, with its own wording.
    EXPECT_EQ(errorOf(idx), idx + ": primitive indices accessor out of bounds");
    std::string overrun = writeTemp("overrun.gltf", R"({"asset":{"version":"2.0"},
        "buffers":[{"byteLength":12,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAA"}],
        "bufferViews":[{"buffer":0,"byteLength":12}],
        "accessors":[{"bufferView":0,"componentType":5126,"count":2,"type":"VEC3"}],
        "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}]})");
    EXPECT_EQ(errorOf(overrun), overrun + ": meshes[0].primitives[0].attributes.POSITION: accessor 0: reads 24 "
                                          "bytes of bufferView 0 which holds 12 (buffer 0 has 12)");
    std::string cycle = writeTemp("cycle.gltf", R"({"asset":{"version":"2.0"},
        "nodes":[{"children":[1]},{"children":[0]}]})");
    EXPECT_EQ(errorOf(cycle), cycle + ": nodes[0]: the node hierarchy has a cycle");
    EXPECT_NE(errorOf(cycle).find("cycle"), std::string::npos) << errorOf(cycle);
}

// Counts that make size_t products wrap or ask for gigabytes are refused before anything is allocated or read.
// A VEC3 float accessor with count 6148914691236517206 (about 2^64 / 3): count * 3 wraps to 2 and
// (count - 1) * 12 + 12 wraps to 8, so the old bounds check passed and the copy wrote past a 2-element vector.
TEST(Gltf, AccessorCountsThatWrapOrExceedTheLimitAreRefused) {
    auto file = [](const std::string& name, const std::string& accessor) {
        return writeTemp(name, R"({"asset":{"version":"2.0"},
            "buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA"}],
            "bufferViews":[{"buffer":0,"byteLength":36}],
            "accessors":[)" + accessor + R"(],
            "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}]})");
    };
    const std::string wrap =
        file("wrap.gltf", R"({"bufferView":0,"componentType":5126,"count":6148914691236517206,"type":"VEC3"})");
    EXPECT_NE(errorOf(wrap).find("accessor 0: count is 6148914691236517206, more than the maximum 16777216"),
              std::string::npos)
        << errorOf(wrap);
    // No bufferView: the accessor is zeros, and 1e10 of them would be 240 GB of doubles.
    const std::string huge = file("huge.gltf", R"({"componentType":5126,"count":10000000000,"type":"VEC3"})");
    EXPECT_NE(errorOf(huge).find("count is 10000000000, more than the maximum"), std::string::npos) << errorOf(huge);
    // Within the limit but more than the view holds: the bytes are checked before the vector is made.
    const std::string many = file("many.gltf", R"({"bufferView":0,"componentType":5126,"count":16777216,"type":"VEC3"})");
    EXPECT_NE(errorOf(many).find("reads 201326592 bytes of bufferView 0 which holds 36"), std::string::npos)
        << errorOf(many);
    // A sparse substitution with more entries than the accessor has elements.
    const std::string sparse = file("sparse.gltf", R"({"bufferView":0,"componentType":5126,"count":3,"type":"VEC3",
        "sparse":{"count":2000000000,"indices":{"bufferView":0,"componentType":5125},"values":{"bufferView":0}}})");
    EXPECT_NE(errorOf(sparse).find("sparse.count"), std::string::npos) << errorOf(sparse);
    // A byteOffset past the view's end (would wrap the sum in the old check).
    const std::string offset = file("offset.gltf",
        R"({"bufferView":0,"byteOffset":18446744073709551612,"componentType":5126,"count":1,"type":"VEC3"})");
    EXPECT_NE(errorOf(offset).find("byteOffset 18446744073709551612 lies past the end of bufferView 0"),
              std::string::npos)
        << errorOf(offset);
    // The same file with a count that fits reads normally.
    const Scene ok = loadGltf(file("fits.gltf", R"({"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"})"));
    EXPECT_EQ(ok.vertices.size(), 3u);
}

// Found by fuzzing (tests/fuzz/corpus/glb): indices of a signed componentType gave negative values whose
// conversion to uint32_t is undefined behaviour (UBSan); glTF 2.0 allows only unsigned index types.
TEST(Gltf, SignedIndicesAreRefused) {
    // Three VEC3 positions (36 bytes of zeros) and three SHORT indices (6 bytes, 0xFFFF = -1).
    const std::string path = writeTemp("signed.gltf", R"({"asset":{"version":"2.0"},
        "buffers":[{"byteLength":42,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA//8AAAAA"}],
        "bufferViews":[{"buffer":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":6}],
        "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"},
                     {"bufferView":1,"componentType":5122,"count":3,"type":"SCALAR"}],
        "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}]})");
    EXPECT_EQ(errorOf(path), path + ": meshes[0].primitives[0].indices: componentType 5122: indices must be "
                                    "unsigned (5121, 5123 or 5125)");
}

// Found by fuzzing (tests/fuzz/corpus/env_hdr): stb_image's HDR decoder loops forever on this 152-byte file
// (a run of length 0 at the end of the data); the scan in environment.cpp refuses it first. The test
// would hang (ctest's timeout) without the scan.
TEST(Environment, HdrWithAZeroLengthRunIsRefusedNotDecodedForever) {
    const unsigned char bytes[] = {0x23, 0x3f, 0x52, 0x41, 0x44, 0x49, 0x41, 0x4e, 0x43, 0x45, 0x0a, 0x47, 0x41, 0x4d, 0x4d, 0x41, 0x3d, 0x30, 0x2e, 0x34, 0x35, 0x34, 0x35, 0x34, 0x35, 0x0a, 0x50, 0x52, 0x49, 0x4d, 0x41, 0x52, 0x49, 0x45, 0x53, 0x3d, 0x30, 0x2e, 0x36, 0x43, 0x45, 0x0a, 0x47, 0x41, 0x4d, 0x4d, 0x41, 0x3d, 0x30, 0x2e, 0x34, 0x35, 0x34, 0x35, 0x34, 0x35, 0x0a, 0x50, 0x52, 0x49, 0x4d, 0x41, 0x52, 0x49, 0x45, 0x53, 0x3d, 0x30, 0x2e, 0x36, 0x34, 0x20, 0x30, 0x2e, 0x33, 0x33, 0x20, 0x30, 0x2e, 0x33, 0x20, 0x30, 0x2e, 0x36, 0x20, 0x30, 0x2e, 0x31, 0x35, 0x20, 0x30, 0x2e, 0x30, 0x36, 0x20, 0x30, 0x2e, 0x33, 0x31, 0x32, 0x37, 0x20, 0x30, 0x2e, 0x33, 0x32, 0x39, 0x0a, 0x46, 0x4f, 0x52, 0x4d, 0x41, 0x54, 0x3d, 0x33, 0x32, 0x2d, 0x62, 0x69, 0x74, 0x5f, 0x72, 0x6c, 0x65, 0x5f, 0x72, 0x67, 0x62, 0x65, 0x0a, 0x0a, 0x2d, 0x59, 0x20, 0x34, 0x20, 0x2b, 0x58, 0x20, 0x38, 0x0a, 0x02, 0x02, 0x00, 0x08, 0x08, 0x7f, 0x7f, 0x7e, 0x7e, 0x7e};
    const fs::path path = fs::temp_directory_path() / "flarelab_scene_tests" / "zero-run.hdr";
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes), sizeof(bytes));
    try {
        loadEnvironmentHdr(path);
        FAIL() << "accepted";
    } catch (const fl::UserError& e) {
        EXPECT_NE(std::string(e.what()).find("zero-run.hdr: "), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("scanline 1"), std::string::npos) << e.what();
    }
    // A well-formed run-length encoded file written by ImageMagick (the fuzz seed) still reads.
    const EnvironmentMap seed = loadEnvironmentHdr(repo("tests/fuzz/corpus/env_hdr/sky16x8.hdr"));
    EXPECT_EQ(seed.width, 16u);
    EXPECT_EQ(seed.height, 8u);
}
