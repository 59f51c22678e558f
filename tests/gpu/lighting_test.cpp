// Light units on the GPU against analytic irradiance. A white Lambert plane (f0 = 0 through
// KHR_materials_ior ior = 1, so no specular term) is seen from a camera at the light's position, so V = L at
// every pixel and the glTF BRDF reduces to albedo / pi exactly. Expected values come from the scene's
// definition and the KHR_lights_punctual formulas (engine/scene/light_units.h), not from the renderer.
#include "gpu/scene_render.h"
#include "scene/light_units.h"
#include "shared.h"
#include "support/run_cli.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace fl::test {
namespace {

constexpr double kAlbedo = 0.8;
constexpr double kHeight = 2.0; // light and camera above the plane, metres

nlohmann::json lambertMaterial() {
    return {{"pbrMetallicRoughness", {{"baseColorFactor", {kAlbedo, kAlbedo, kAlbedo, 1.0}},
                                      {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}}},
            {"extensions", {{"KHR_materials_ior", {{"ior", 1.0}}}}}};
}

// Camera and light at (0, kHeight, 0) looking straight down.
TestScene overheadScene(const nlohmann::json& light) {
    TestScene s;
    s.materials.push_back(lambertMaterial());
    s.lights.push_back(light);
    nlohmann::json down = lookRotation({0, -1, 0}, {0, 0, -1});
    s.extraNodes.push_back({{"translation", {0.0, kHeight, 0.0}}, {"rotation", down},
                            {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    s.extraNodes.push_back({{"translation", {0.0, kHeight, 0.0}}, {"rotation", down}, {"camera", 0}});
    return s;
}

std::string writeScene(const TestScene& s, const std::string& tag) {
    std::string path = writeTestScene(makeTempDir(tag), s);
    // The camera node needs the cameras array (100 degrees vertical field): writeTestScene knows no cameras.
    nlohmann::json g = nlohmann::json::parse(std::ifstream(path));
    g["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 100.0 * M_PI / 180.0}, {"znear", 0.01}}}}};
    std::ofstream(path) << g.dump(1);
    return path;
}

struct PlaneHit {
    double r;        // distance light -> point
    double cosTheta; // at the plane (normal +y) = cosine between the light axis (down) and the ray
};

PlaneHit hitPlane(const Rendered& img, uint32_t x, uint32_t y) {
    glm::dvec3 d = pixelRay(img.settings.camera, img.width, img.height, x + 0.5, y + 0.5);
    double t = -kHeight / d.y;
    return {t, kHeight / t};
}

void expectRadiance(const Rendered& img, const std::function<double(const PlaneHit&)>& expected, double tolerance,
                    int* checked = nullptr) {
    int n = 0;
    for (uint32_t y = 2; y < img.height; y += 9)
        for (uint32_t x = 2; x < img.width; x += 9) {
            PlaneHit h = hitPlane(img, x, y);
            double want = expected(h);
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(img.at(x, y, c), want, tolerance * want + 1e-6)
                    << "pixel " << x << "," << y << " channel " << c << " angle "
                    << std::acos(h.cosTheta) * 180 / M_PI << " deg";
            ++n;
        }
    if (checked)
        *checked = n;
}

TEST(LightUnits, PointLightOnLambertPlaneFollowsInverseSquareAndCosine) {
    const double candela = 100.0;
    std::string path = writeScene(overheadScene({{"type", "point"}, {"intensity", candela}}), "point");
    Rendered img = renderScene(path, 96, 64, nullptr);
    ASSERT_EQ(img.validationMessages, 0u);
    int checked = 0;
    expectRadiance(img, [&](const PlaneHit& h) { return kAlbedo / M_PI * candela * h.cosTheta / (h.r * h.r); }, 0.01,
                   &checked);
    EXPECT_GT(checked, 50);
    // The pixel straight below the light: albedo / pi * I / d^2.
    double centre = img.at(img.width / 2, img.height / 2, 1);
    EXPECT_NEAR(centre, kAlbedo / M_PI * candela / (kHeight * kHeight), 0.01 * centre);
}

TEST(LightUnits, RangeWindowAsTheExtensionSpecifies) {
    const double candela = 100.0, range = 3.0;
    std::string path =
        writeScene(overheadScene({{"type", "point"}, {"intensity", candela}, {"range", range}}), "range");
    Rendered img = renderScene(path, 96, 64, nullptr);
    expectRadiance(img, [&](const PlaneHit& h) {
        return kAlbedo / M_PI * candela * h.cosTheta * scene::rangeAttenuation(h.r, range);
    }, 0.01);
}

TEST(LightUnits, DirectionalLightGivesAlbedoTimesLuxOverPi) {
    const double lux = 10.0;
    std::string path = writeScene(overheadScene({{"type", "directional"}, {"intensity", lux}}), "sun");
    Rendered img = renderScene(path, 96, 64, [](render::FrameSettings& s) { s.shadows = false; });
    ASSERT_EQ(img.validationMessages, 0u);
    expectRadiance(img, [&](const PlaneHit&) { return kAlbedo * lux / M_PI; }, 0.01);
}

TEST(LightUnits, SpotConeEdgesFollowTheExtension) {
    const double candela = 200.0, inner = 20.0 * M_PI / 180.0, outer = 30.0 * M_PI / 180.0;
    std::string path = writeScene(
        overheadScene({{"type", "spot"}, {"intensity", candela},
                       {"spot", {{"innerConeAngle", inner}, {"outerConeAngle", outer}}}}),
        "spot");
    Rendered img = renderScene(path, 128, 96, nullptr);
    ASSERT_EQ(img.validationMessages, 0u);
    int inside = 0, edge = 0, outside = 0;
    for (uint32_t y = 1; y < img.height; y += 3)
        for (uint32_t x = 1; x < img.width; x += 3) {
            PlaneHit h = hitPlane(img, x, y);
            double angle = std::acos(h.cosTheta);
            double att = scene::spotAttenuation(h.cosTheta, inner, outer);
            double want = kAlbedo / M_PI * candela * h.cosTheta / (h.r * h.r) * att;
            // The spot's transition is steep: allow for the pixel footprint (one pixel spans ~1 degree).
            double slope = std::abs(scene::spotAttenuation(std::cos(angle + 0.005), inner, outer) - att) / 0.005;
            double tol = 0.01 * want + kAlbedo / M_PI * candela * h.cosTheta / (h.r * h.r) * slope * 0.004 + 1e-6;
            ASSERT_NEAR(img.at(x, y, 0), want, tol) << "angle " << angle * 180 / M_PI;
            if (angle < inner - 0.02)
                ++inside;
            else if (angle > outer + 0.02) {
                ++outside;
                ASSERT_EQ(img.at(x, y, 0), 0.0f);
            } else if (angle > inner + 0.02 && angle < outer - 0.02)
                ++edge;
        }
    EXPECT_GT(inside, 20);
    EXPECT_GT(edge, 20);
    EXPECT_GT(outside, 20);
}

TEST(LightUnits, ClampedFalloffDiffersExactlyAsOneOverDPlusEpsilonSquared) {
    const double candela = 100.0, epsilon = 0.5;
    std::string path = writeScene(overheadScene({{"type", "point"}, {"intensity", candela}}), "clamped");
    Rendered physical = renderScene(path, 96, 64, nullptr);
    Rendered clamped = renderScene(path, 96, 64, [&](render::FrameSettings& s) {
        s.falloff = render::Falloff::Clamped;
        s.clampedEpsilonMeters = epsilon;
    });
    for (uint32_t y = 2; y < physical.height; y += 9)
        for (uint32_t x = 2; x < physical.width; x += 9) {
            PlaneHit h = hitPlane(physical, x, y);
            double ratio = clamped.at(x, y, 1) / physical.at(x, y, 1);
            double expected = scene::clampedAttenuation(h.r, epsilon) / scene::rangeAttenuation(h.r, 0.0);
            ASSERT_NEAR(ratio, expected, 0.01 * expected) << "r " << h.r;
        }
}

// The scene shader reads its materials and lights from uniform buffers where the scene has at most
// FL_UNIFORM_MATERIALS and FL_UNIFORM_LIGHTS of them, from storage buffers past that (GpuScene::uniformTables).
// Both give the analytic irradiance: 3 directional lights of lux / 3 with one material take the uniform tables,
// 300 lights of lux / 300 with 131 materials (the plane uses the first) the storage ones.
TEST(LightUnits, ManyLightsAndMaterialsGiveTheSameIrradianceFromStorageTables) {
    const double lux = 10.0;
    for (int lights : {3, FL_UNIFORM_LIGHTS + 44}) {
        TestScene s;
        s.materials.push_back(lambertMaterial());
        if (lights > FL_UNIFORM_LIGHTS)
            for (int m = 0; m < FL_UNIFORM_MATERIALS + 2; ++m) s.materials.push_back(lambertMaterial());
        const nlohmann::json down = lookRotation({0, -1, 0}, {0, 0, -1});
        for (int k = 0; k < lights; ++k) {
            s.lights.push_back({{"type", "directional"}, {"intensity", lux / lights}});
            s.extraNodes.push_back({{"translation", {0.0, kHeight, 0.0}}, {"rotation", down},
                                    {"extensions", {{"KHR_lights_punctual", {{"light", k}}}}}});
        }
        s.extraNodes.push_back({{"translation", {0.0, kHeight, 0.0}}, {"rotation", down}, {"camera", 0}});
        std::string path = writeScene(s, "many" + std::to_string(lights));
        Rendered img = renderScene(path, 96, 64, [](render::FrameSettings& st) { st.shadows = false; });
        ASSERT_EQ(img.validationMessages, 0u) << lights << " lights";
        int checked = 0;
        expectRadiance(img, [&](const PlaneHit&) { return kAlbedo * lux / M_PI; }, 0.01, &checked);
        EXPECT_GT(checked, 20) << lights << " lights";
    }
}

TEST(LightUnits, SunDiscLuminanceMatchesItsIlluminance) {
    // Camera looking straight at a 100,000 lx sun: the disc pixel holds E / solid angle, pre-exposed.
    TestScene s;
    s.materials.push_back(lambertMaterial());
    s.lights.push_back({{"type", "directional"}, {"intensity", 100000.0}, {"extras", {{"flarelab_sun", true}}}});
    nlohmann::json toSun = lookRotation({0, 0, -1}, {0, 1, 0}); // light shines along -Z: the sun is at +Z
    s.extraNodes.push_back({{"rotation", toSun}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    s.extraNodes.push_back({{"translation", {0.0, 1.0, 0.0}}, {"rotation", lookRotation({0, 0, 1}, {0, 1, 0})},
                            {"camera", 0}});
    std::string path = writeScene(s, "disc");
    const double exposure = 1.0 / (1.2 * std::exp2(15.0));
    Rendered img = renderScene(path, 64, 64, [&](render::FrameSettings& st) {
        st.sky = true;
        st.exposure = exposure;
        st.camera.verticalFovDeg = 2.0f; // zoom in so the 0.53 degree disc covers many pixels
    });
    ASSERT_EQ(img.validationMessages, 0u);
    double expected = scene::discRadianceNits(100000.0, 0.53 * M_PI / 180.0) * exposure;
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(img.at(32, 32, c), expected, 0.01 * expected);
    // Outside the disc (1 degree from its centre): sky, far dimmer.
    EXPECT_LT(img.at(32, 2, 1), 0.01 * expected);
}

} // namespace
} // namespace fl::test

#include "render/shadow_view.h"

#include <glm/geometric.hpp>

namespace fl::test {
namespace {

// A shadow light pointing straight down (toward-light +Y) gave a NaN shadow matrix: `up` was chosen from
// the sky's sun direction before the direction was replaced by the light's, so lookAt got up parallel to
// the view direction. Checked against what an orthographic view along the light must do: the scene's centre
// maps to the middle of the map, a point nearer the light gets a smaller depth, and the map covers the
// scene's bounding sphere.
TEST(ShadowView, AnyLightDirectionGivesAFiniteOrthographicViewOfTheScene) {
    scene::Bounds b;
    b.add(glm::vec3(-1.0f, 0.0f, -2.0f));
    b.add(glm::vec3(3.0f, 2.0f, 2.0f));
    const glm::vec3 c = b.center();
    const float radius = 0.5f * glm::length(b.max - b.min);
    for (const glm::vec3 towardLight : {glm::vec3(0, 1, 0), glm::vec3(0, -1, 0), glm::vec3(0, 2, 1e-7f),
                                        glm::vec3(0.3f, 0.9f, 0.1f), glm::vec3(1, 0, 0)}) {
        SCOPED_TRACE(testing::Message() << towardLight.x << "," << towardLight.y << "," << towardLight.z);
        const glm::mat4 m = render::shadowClipFromWorld(b, towardLight);
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) ASSERT_TRUE(std::isfinite(m[i][j]));
        const glm::vec4 centre = m * glm::vec4(c, 1.0f);
        EXPECT_NEAR(centre.x, 0.0f, 1e-5f);
        EXPECT_NEAR(centre.y, 0.0f, 1e-5f);
        EXPECT_NEAR(centre.z, 0.5f, 1e-5f); // the centre sits 2 r from the light, depth range 0..4 r
        const glm::vec3 d = glm::normalize(towardLight);
        const glm::vec4 nearer = m * glm::vec4(c + d * radius, 1.0f), farther = m * glm::vec4(c - d * radius, 1.0f);
        EXPECT_NEAR(nearer.z, 0.25f, 1e-5f);
        EXPECT_NEAR(farther.z, 0.75f, 1e-5f);
        // A point on the bounding sphere across the light direction lands on the edge of the map.
        const glm::vec3 across = glm::normalize(glm::cross(d, std::abs(d.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1)));
        const glm::vec4 edge = m * glm::vec4(c + across * radius, 1.0f);
        EXPECT_NEAR(std::hypot(edge.x, edge.y), 1.0f, 1e-4f);
    }
}

} // namespace
} // namespace fl::test
