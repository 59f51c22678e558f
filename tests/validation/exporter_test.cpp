// The Cycles exporter without Blender: the generated script's light powers, angles and colours equal the
// documented conversions (computed here independently), and materials and the camera carry over.
#include "scene/color_temperature.h"
#include "validation/cycles_export.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using fl::scene::Light;
using fl::scene::LightType;

fl::scene::Scene sceneWithOneLightOfEachKind() {
    fl::scene::Scene s;
    Light sun;
    sun.name = "sun";
    sun.type = LightType::Directional;
    sun.intensity = 500.0f;
    sun.directionWorld = glm::normalize(glm::vec3(0.3f, -1.0f, -0.2f));
    Light point;
    point.name = "point";
    point.type = LightType::Point;
    point.intensity = 800.0f;
    point.rangeMeters = 20.0f;
    point.positionWorld = {-2.0f, 2.0f, 2.0f};
    point.kelvin = 2700.0f;
    point.colorLinear = fl::scene::blackbodyColor(2700.0).rgbLinear;
    Light spot;
    spot.name = "spot";
    spot.type = LightType::Spot;
    spot.intensity = 3000.0f;
    spot.innerConeRad = 0.2617994f;
    spot.outerConeRad = 0.5235988f;
    spot.positionWorld = {2.0f, 3.0f, 1.0f};
    spot.directionWorld = {0.0f, -1.0f, 0.0f};
    spot.colorLinear = {1.0f, 0.5f, 0.25f};
    s.lights = {sun, point, spot};
    fl::scene::Material m;
    m.name = "gold";
    m.baseColorFactor = {0.9f, 0.6f, 0.3f, 1.0f};
    m.metallicFactor = 1.0f;
    m.roughnessFactor = 0.5f;
    m.ior = 1.5f;
    m.emissiveFactor = {2.0f, 1.0f, 0.0f};
    m.emissiveStrength = 100.0f;
    s.materials = {m};
    fl::scene::Camera cam;
    cam.yfovRad = 0.7f;
    cam.znear = 0.05f;
    cam.worldFromCamera = glm::mat4(1.0f);
    cam.worldFromCamera[3] = glm::vec4(0.0f, 1.0f, 5.0f, 1.0f);
    s.cameras = {cam};
    s.activeCamera = 0;
    return s;
}

// The JSON block between the script's markers, parsed back as the test's view of the script text.
nlohmann::json scriptData(const std::string& script) {
    const size_t begin = script.find(fl::validation::kScriptDataBegin);
    const size_t end = script.find(fl::validation::kScriptDataEnd);
    EXPECT_NE(begin, std::string::npos);
    EXPECT_NE(end, std::string::npos);
    const std::string block = script.substr(begin, end - begin);
    const size_t open = block.find("r'''") + 4, close = block.rfind("'''");
    return nlohmann::json::parse(block.substr(open, close - open));
}

nlohmann::json exported(const fl::scene::Scene& s, std::vector<std::string>* notesOut = nullptr) {
    fl::validation::CyclesExportOptions o;
    o.width = 64, o.height = 48, o.samples = 8;
    o.blenderExrPath = "/tmp/x.exr", o.geometryPath = "/tmp/x.bin";
    fl::validation::CyclesGeometry g = fl::validation::cyclesGeometryFrom(s);
    std::vector<std::string> notes;
    const std::string script = fl::validation::cyclesScriptText(fl::validation::cyclesSceneData(s, o, g, notes));
    EXPECT_NE(script.find("bpy.ops.render.render"), std::string::npos); // the body is there
    EXPECT_NE(script.find("light_sampling_threshold = 0.0"), std::string::npos);
    if (notesOut)
        *notesOut = notes;
    return scriptData(script);
}

constexpr double kPi = 3.14159265358979323846;

TEST(CyclesExporter, LightPowersAnglesAndColoursFollowTheDocumentedConversions) {
    const nlohmann::json d = exported(sceneWithOneLightOfEachKind());
    ASSERT_EQ(d["lights"].size(), 3u);
    const nlohmann::json& sun = d["lights"][0];
    EXPECT_EQ(sun["type"], "sun");
    EXPECT_NEAR(sun["sun_strength_w_m2"].get<double>(), 500.0 / 683.0, 1e-9);
    EXPECT_TRUE(sun["cast_shadow"].get<bool>()); // as flarelab: the sun has a shadow map

    const nlohmann::json& point = d["lights"][1];
    EXPECT_EQ(point["type"], "point");
    EXPECT_NEAR(point["power_w"].get<double>(), 800.0 * 4.0 * kPi / 683.0, 1e-6);
    EXPECT_NEAR(point["range_m"].get<double>(), 20.0, 1e-6);
    EXPECT_FALSE(point["cast_shadow"].get<bool>());
    const glm::vec3 warm = fl::scene::blackbodyColor(2700.0).rgbLinear;
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(point["color"][c].get<double>(), warm[c], 1e-6);
    EXPECT_GT(point["color"][0].get<double>(), point["color"][2].get<double>()); // 2700 K is warm

    const nlohmann::json& spot = d["lights"][2];
    EXPECT_EQ(spot["type"], "spot");
    EXPECT_NEAR(spot["power_w"].get<double>(), 3000.0 * 4.0 * kPi / 683.0, 1e-5);
    EXPECT_NEAR(spot["blender_spot_size_rad"].get<double>(), 2.0 * 0.5235988, 1e-6);
    EXPECT_NEAR(spot["blender_spot_blend"].get<double>(), 1.0 - 0.2617994 / 0.5235988, 1e-6);
    // glTF cone: scale = 1 / (cos inner - cos outer), offset = -cos outer * scale.
    const double scale = 1.0 / (std::cos(0.2617994) - std::cos(0.5235988));
    EXPECT_NEAR(spot["cone_scale"].get<double>(), scale, 1e-4);
    EXPECT_NEAR(spot["cone_offset"].get<double>(), -std::cos(0.5235988) * scale, 1e-4);
    EXPECT_NEAR(spot["direction"][1].get<double>(), -1.0, 1e-9);
    EXPECT_NEAR(spot["color"][1].get<double>(), 0.5, 1e-9);
}

TEST(CyclesExporter, MaterialsAndCamera) {
    const nlohmann::json d = exported(sceneWithOneLightOfEachKind());
    ASSERT_EQ(d["materials"].size(), 2u); // gold and the glTF default material
    const nlohmann::json& m = d["materials"][0];
    EXPECT_NEAR(m["roughness"].get<double>(), 0.5, 1e-6);
    EXPECT_NEAR(m["cycles_roughness"].get<double>(), 0.5, 1e-6); // Cycles squares it: alpha = 0.25 as glTF
    EXPECT_NEAR(m["f0"].get<double>(), 0.04, 1e-6);
    EXPECT_NEAR(m["emission_strength"].get<double>(), 200.0 / 683.0, 1e-6); // brightest channel, nits / 683
    EXPECT_NEAR(m["emission_color"][1].get<double>(), 0.5, 1e-6);
    EXPECT_NEAR(d["camera"]["yfov_rad"].get<double>(), 0.7, 1e-6);
    EXPECT_NEAR(d["camera"]["position"][2].get<double>(), 5.0, 1e-6);
    EXPECT_NEAR(d["camera"]["forward"][2].get<double>(), -1.0, 1e-6);
    EXPECT_TRUE(d["settings"]["emission_layer"].get<bool>());
    EXPECT_EQ(d["settings"]["width"], 64);
}

TEST(CyclesExporter, RoughnessFollowsTheShadersClamp) {
    EXPECT_NEAR(fl::validation::cyclesRoughness(0.0), std::sqrt(1e-3), 1e-9); // alpha >= 1e-3 (brdf.h)
    EXPECT_NEAR(fl::validation::cyclesRoughness(0.75), 0.75, 1e-12);
    EXPECT_NEAR(fl::validation::cyclesRoughness(2.0), 1.0, 1e-12);
}

TEST(CyclesExporter, IesLightsAreNamedInTheNotes) {
    fl::scene::Scene s = sceneWithOneLightOfEachKind();
    s.lights[2].ies = 0;
    std::vector<std::string> notes;
    exported(s, &notes);
    ASSERT_EQ(notes.size(), 1u);
    EXPECT_NE(notes[0].find("IES"), std::string::npos);
}

} // namespace
