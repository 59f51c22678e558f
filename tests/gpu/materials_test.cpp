// The BRDF in a white furnace: a uniform environment of radiance 1 around a sphere. With multiscatter
// compensation off, a white metal reflects exactly the single-scatter GGX directional albedo E(mu, roughness),
// integrated here independently (scene::ggxDirectionalAlbedo); with it on, it reflects at most 1 and no less.
// A white dielectric in the furnace returns 1 (diffuse takes what the specular leaves). Metals keep an
// untinted (white) reflection at grazing angles (Schlick with f90 = 1).
#include "capture/image_io.h"
#include "gpu/scene_render.h"
#include "scene/dfg.h"
#include "support/run_cli.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace fl::test {
namespace {

struct Furnace {
    Rendered img;
};

std::string uniformEnvironment(const std::string& dir) {
    std::vector<float> rgba(64 * 32 * 4, 1.0f);
    std::string path = dir + "/white.exr";
    writeExr(path, 64, 32, {{"", rgba.data()}}, {}, ExrPixelType::Float);
    return path;
}

Rendered furnace(glm::vec3 base, float metallic, float roughness, bool multiscatter) {
    TestScene s;
    s.sphereInsteadOfPlane = true;
    s.materials.push_back({{"pbrMetallicRoughness", {{"baseColorFactor", {base.r, base.g, base.b, 1.0}},
                                                     {"metallicFactor", metallic}, {"roughnessFactor", roughness}}}});
    s.extraNodes.push_back({{"translation", {0.0, 0.0, 4.0}}, {"camera", 0}});
    std::string dir = makeTempDir("furnace");
    std::string path = writeTestScene(dir, s);
    nlohmann::json g = nlohmann::json::parse(std::ifstream(path));
    g["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 35.0 * M_PI / 180.0}, {"znear", 0.01}}}}};
    std::ofstream(path) << g.dump(1);
    return renderScene(path, 96, 96, [&](render::FrameSettings& st) {
        st.ambient = true;
        st.multiscatter = multiscatter;
        st.layer = render::SceneLayer::Ambient;
    }, uniformEnvironment(dir), 1.0f);
}

// NdotV of the unit sphere at the origin seen through pixel (x, y); < 0 for a miss.
double sphereNdotV(const Rendered& img, uint32_t x, uint32_t y) {
    glm::dvec3 o(img.settings.camera.positionWorld);
    glm::dvec3 d = pixelRay(img.settings.camera, img.width, img.height, x + 0.5, y + 0.5);
    double b = glm::dot(o, d), c = glm::dot(o, o) - 1.0, disc = b * b - c;
    if (disc <= 0.0)
        return -1.0;
    glm::dvec3 p = o + (-b - std::sqrt(disc)) * d;
    return -glm::dot(glm::normalize(p), d);
}

class WhiteFurnace : public ::testing::TestWithParam<float> {};

TEST_P(WhiteFurnace, MetalSingleScatterMatchesGgxAlbedoAndMultiscatterStaysAtOrBelowOne) {
    const float roughness = GetParam();
    Rendered single = furnace(glm::vec3(1.0f), 1.0f, roughness, false);
    Rendered multi = furnace(glm::vec3(1.0f), 1.0f, roughness, true);
    ASSERT_EQ(single.validationMessages, 0u);
    ASSERT_EQ(multi.validationMessages, 0u);
    int checked = 0;
    for (uint32_t y = 4; y < single.height; y += 6)
        for (uint32_t x = 4; x < single.width; x += 6) {
            double mu = sphereNdotV(single, x, y);
            if (mu < 0.25) // skip misses and the tessellated silhouette
                continue;
            double albedo = scene::ggxDirectionalAlbedo(mu, roughness, 4096);
            double s = single.at(x, y, 1), m = multi.at(x, y, 1);
            EXPECT_NEAR(s, albedo, 0.02) << "mu " << mu << " roughness " << roughness;
            EXPECT_LE(m, 1.0 + 0.005) << "mu " << mu;
            EXPECT_GE(m, albedo - 0.02) << "mu " << mu;
            ++checked;
        }
    EXPECT_GT(checked, 40);
}

INSTANTIATE_TEST_SUITE_P(Roughness, WhiteFurnace, ::testing::Values(0.0f, 0.5f, 1.0f));

TEST(WhiteFurnaceDielectric, WhiteDiffuseAndSpecularSumToOne) {
    Rendered img = furnace(glm::vec3(1.0f), 0.0f, 0.5f, false);
    for (uint32_t y = 4; y < img.height; y += 6)
        for (uint32_t x = 4; x < img.width; x += 6) {
            if (sphereNdotV(img, x, y) > 0.25) {
                ASSERT_NEAR(img.at(x, y, 1), 1.0, 0.01) << x << "," << y;
            }
        }
}

TEST(MetalFresnel, GrazingReflectionIsUntinted) {
    const glm::vec3 gold(1.0f, 0.35f, 0.05f);
    Rendered img = furnace(gold, 1.0f, 0.2f, false);
    double centreRatio = -1.0, grazingRatio = -1.0, grazingMu = 1.0;
    for (uint32_t y = 0; y < img.height; ++y)
        for (uint32_t x = 0; x < img.width; ++x) {
            double mu = sphereNdotV(img, x, y);
            if (mu < 0.0)
                continue;
            double ratio = img.at(x, y, 2) / img.at(x, y, 0);
            if (x == img.width / 2 && y == img.height / 2)
                centreRatio = ratio;
            if (mu > 0.05 && mu < grazingMu) {
                grazingMu = mu;
                grazingRatio = ratio;
            }
        }
    ASSERT_GT(centreRatio, 0.0);
    EXPECT_LT(centreRatio, 0.15) << "facing: the base colour";
    EXPECT_LT(grazingMu, 0.2);
    EXPECT_GT(grazingRatio, 0.5) << "grazing at mu " << grazingMu << ": towards white, not tinted";
}

} // namespace
} // namespace fl::test
