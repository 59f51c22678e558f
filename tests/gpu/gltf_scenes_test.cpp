// The glTF Blender IO samples (scenes/gltf-blender-io) render with no validation message and no NaN; the
// base colour texture and the alpha mask are visible: rendering each with that feature removed from a copy
// of the file changes the pixels the feature covers, by the amount the texture itself predicts.
#include "capture/image_io.h"
#include "gpu/scene_render.h"
#include "support/run_cli.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace fl::test {
namespace {

namespace fs = std::filesystem;

std::string sample(const std::string& name) { return repoPath("scenes/gltf-blender-io/" + name + "/" + name + ".gltf"); }

// A copy of the sample's folder with `edit` applied to its JSON.
std::string editedCopy(const std::string& name, const std::function<void(nlohmann::json&)>& edit) {
    std::string dir = makeTempDir("gltf-" + name);
    for (const fs::directory_entry& e : fs::directory_iterator(fs::path(sample(name)).parent_path()))
        fs::copy_file(e.path(), dir + "/" + e.path().filename().string());
    std::string path = dir + "/" + name + ".gltf";
    nlohmann::json g = nlohmann::json::parse(std::ifstream(path));
    edit(g);
    std::ofstream(path) << g.dump(1);
    return path;
}

Rendered render(const std::string& path, uint32_t width = 160, uint32_t height = 120) {
    return renderScene(path, width, height, [](render::FrameSettings& s) { s.exposure = 1.0 / (1.2 * std::exp2(15.0)); });
}

bool lit(const Rendered& r, uint32_t x, uint32_t y) { return r.at(x, y, 0) + r.at(x, y, 1) + r.at(x, y, 2) > 1e-4f; }

TEST(GltfSamples, EveryOneRendersCleanly) {
    for (const char* name : {"01_alpha_mask", "01_metallic_sphere", "01_textured_sphere", "02_node_hierarchy",
                             "02_suzanne"}) {
        Rendered r = render(sample(name));
        EXPECT_EQ(r.validationMessages, 0u) << name;
        size_t covered = 0;
        for (uint32_t y = 0; y < r.height; ++y)
            for (uint32_t x = 0; x < r.width; ++x) {
                for (int c = 0; c < 4; ++c)
                    ASSERT_TRUE(std::isfinite(r.at(x, y, c))) << name;
                covered += lit(r, x, y);
            }
        EXPECT_GT(covered, 200u) << name << ": the object is in view and lit";
    }
}

TEST(GltfSamples, AlphaMaskCutsOutWhatTheTextureSays) {
    // The quad's pixels: an opaque copy without the texture, so that every pixel of the quad is lit whatever the
    // texture's colour there (its transparent texels are black). At 320 x 240 the texture (512 texels across) is
    // minified about 4 times, so the mip level filters the alpha only mildly; the kept fraction measured 43% at
    // 160 x 120, 40% at 320 x 240 and 39% at 1280 x 960 (the perspective weighs the near texels more).
    Rendered masked = render(sample("01_alpha_mask"), 320, 240);
    Rendered opaque = render(editedCopy("01_alpha_mask", [](nlohmann::json& g) {
        g["materials"][0]["alphaMode"] = "OPAQUE";
        g["materials"][0]["pbrMetallicRoughness"].erase("baseColorTexture");
    }), 320, 240);
    size_t quad = 0, kept = 0;
    for (uint32_t y = 0; y < masked.height; ++y)
        for (uint32_t x = 0; x < masked.width; ++x)
            if (lit(opaque, x, y)) {
                ++quad;
                kept += lit(masked, x, y);
            }
    // The fraction of texels at or above the cutoff, from the texture file itself.
    PngImage tex = readPng(repoPath("scenes/gltf-blender-io/01_alpha_mask/01_alpha_mask.png"));
    size_t above = 0;
    for (size_t i = 3; i < tex.rgba8.size(); i += 4)
        above += tex.rgba8[i] / 255.0 >= 0.42;
    double textureFraction = double(above) / (tex.rgba8.size() / 4);
    double imageFraction = double(kept) / quad;
    std::printf("alpha mask: %zu pixels of the quad, %.3f kept; %.3f of the texels at or above the cutoff\n", quad,
                imageFraction, textureFraction);
    ASSERT_GT(quad, 500u);
    EXPECT_LT(imageFraction, 0.9) << "the mask removed pixels";
    // The quad is seen in perspective, so the fractions agree only roughly.
    EXPECT_NEAR(imageFraction, textureFraction, 0.12);
    // The same scene with more materials than the scene shader's uniform table holds (FL_UNIFORM_MATERIALS), so
    // that it reads the storage buffers: the same mask, the same level of detail.
    Rendered storage = render(editedCopy("01_alpha_mask", [](nlohmann::json& g) {
        for (int i = 0; i < FL_UNIFORM_MATERIALS; ++i) g["materials"].push_back(g["materials"][0]);
    }), 320, 240);
    size_t keptStorage = 0, differ = 0;
    for (uint32_t y = 0; y < masked.height; ++y)
        for (uint32_t x = 0; x < masked.width; ++x) {
            keptStorage += lit(opaque, x, y) && lit(storage, x, y);
            differ += lit(masked, x, y) != lit(storage, x, y);
        }
    std::printf("alpha mask from the storage tables: %.3f kept, %zu pixels differ\n", double(keptStorage) / quad, differ);
    EXPECT_LE(differ, quad / 200) << "the storage tables' path keeps the pixels the uniform tables' path keeps";
}

TEST(GltfSamples, BaseColourTextureIsVisible) {
    Rendered textured = render(sample("01_textured_sphere"));
    Rendered plain = render(editedCopy("01_textured_sphere", [](nlohmann::json& g) {
        for (nlohmann::json& m : g["materials"])
            m["pbrMetallicRoughness"].erase("baseColorTexture");
    }));
    size_t sphere = 0, changed = 0;
    for (uint32_t y = 0; y < textured.height; ++y)
        for (uint32_t x = 0; x < textured.width; ++x)
            if (lit(plain, x, y)) {
                ++sphere;
                double a = textured.at(x, y, 1), b = plain.at(x, y, 1);
                changed += std::abs(a - b) > 0.1 * std::max(a, b);
            }
    ASSERT_GT(sphere, 500u);
    EXPECT_GT(double(changed) / sphere, 0.3);
}

} // namespace
} // namespace fl::test
