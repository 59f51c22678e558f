// The Cycles exporter without Blender: the generated script's light powers, angles and colours equal the
// documented conversions (computed here independently), and materials and the camera carry over.
#include "scene/color_temperature.h"
#include "scene/ies.h"
#include "validation/cycles_export.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <vector>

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

// A small axially symmetric type C profile: 400, 300, 100, 0 cd at 0, 30, 60, 90 degrees, candela
// multiplier 2 and ballast factor 0.75 (flarelab's candela: the file's values times 1.5).
fl::scene::IesProfile smallProfile() {
    return fl::scene::parseIes({"IESNA:LM-63-2002", "[TEST] exporter test", "TILT=NONE",
                                "1 -1 2.0 4 1 1 2 0 0 0", "0.75 1.0 10", "0 30 60 90", "0", "400 300 100 0"},
                               "small.ies");
}

// The numbers of an LM-63 text as the test reads them (an independent minimal reader: the TILT line, then
// whitespace-separated numbers).
struct IesNumbers {
    double multiplier = 0.0, ballast = 0.0, ballastLamp = 0.0;
    int type = 0;
    std::vector<double> vertical, horizontal, candela;
};
IesNumbers readIesNumbers(const std::string& text) {
    IesNumbers n;
    const size_t tilt = text.find("\nTILT=NONE\n");
    EXPECT_NE(tilt, std::string::npos);
    std::istringstream in(text.substr(tilt + 11));
    double lamps, lumens, nv, nh, units, w, l, h, watts;
    in >> lamps >> lumens >> n.multiplier >> nv >> nh >> n.type >> units >> w >> l >> h >> n.ballast >>
        n.ballastLamp >> watts;
    n.vertical.resize(size_t(nv));
    n.horizontal.resize(size_t(nh));
    n.candela.resize(size_t(nv * nh));
    for (double& x : n.vertical) in >> x;
    for (double& x : n.horizontal) in >> x;
    for (double& x : n.candela) in >> x;
    EXPECT_FALSE(in.fail());
    double extra;
    EXPECT_FALSE(bool(in >> extra)) << "numbers after the candela values";
    return n;
}

nlohmann::json exportedWith(const fl::scene::Scene& s, fl::validation::IesGrid grid, std::vector<std::string>& notes) {
    fl::validation::CyclesExportOptions o;
    o.iesGrid = grid;
    fl::validation::CyclesGeometry g = fl::validation::cyclesGeometryFrom(s);
    return scriptData(fl::validation::cyclesScriptText(fl::validation::cyclesSceneData(s, o, g, notes)));
}

// Cycles 3.4 (intern/cycles/util/ies.cpp) turns a profile value of c candela into c * multiplier * ballast *
// ballast-lamp * 4 pi / 177.83 (the luminous efficacy of D65 it assumes); the node output multiplies the
// emission of a point light of P watts, which is P / (4 pi) W/sr per unit. flarelab wants iesScale * c'
// candela = iesScale * c' / 683 W/sr (c' = the file's value times multiplier and ballast factor).
TEST(CyclesExporter, IesLightPowerAndProfileFollowTheDocumentedConversion) {
    fl::scene::Scene s = sceneWithOneLightOfEachKind();
    s.iesProfiles = {smallProfile()};
    s.lights[2].ies = 0;
    s.lights[2].iesScale = 1.25f;
    s.lights[2].intensity = 400.0f * 1.5f * 1.25f; // as the loader sets it: the peak
    std::vector<std::string> notes;
    const nlohmann::json d = exportedWith(s, fl::validation::IesGrid::Table, notes);
    EXPECT_TRUE(notes.empty());
    const nlohmann::json& spot = d["lights"][2];
    ASSERT_TRUE(spot["ies"].get<bool>());
    EXPECT_EQ(spot["ies_grid"], "table");
    const double powerW = spot["power_w"].get<double>();
    EXPECT_NEAR(powerW, 1.25 * 177.83 / 683.0, 1e-6 * powerW); // no dependence on the profile's peak
    const double cyclesPerCandela = 4.0 * kPi / 177.83;
    EXPECT_NEAR(spot["ies_cycles_factor"].get<double>(), cyclesPerCandela, 1e-9);
    // The cone still applies (a spot with a profile: flarelab multiplies both).
    EXPECT_NEAR(spot["cone_scale"].get<double>(), 1.0 / (std::cos(0.2617994) - std::cos(0.5235988)), 1e-4);

    const IesNumbers table = readIesNumbers(spot["ies_text"].get<std::string>());
    EXPECT_EQ(table.type, 1);
    EXPECT_DOUBLE_EQ(table.multiplier * table.ballast * table.ballastLamp, 1.0); // the values are flarelab's
    ASSERT_EQ(table.vertical.size(), 181u);
    ASSERT_EQ(table.horizontal.size(), 1u); // axially symmetric: one column
    const double file[4] = {400.0, 300.0, 100.0, 0.0};
    for (int v = 0; v <= 180; ++v) {
        EXPECT_NEAR(table.vertical[v], double(v), 1e-9);
        // flarelab's profile: linear between the file's angles, zero outside them.
        const double expected = v >= 90 ? 0.0 : 1.5 * (file[v / 30] + (file[v / 30 + 1] - file[v / 30]) * (v % 30) / 30.0);
        EXPECT_NEAR(table.candela[v], expected, 1e-4 * 600.0) << "vertical " << v;
        // The whole chain: Cycles' W/sr = P / (4 pi) * node output equals flarelab's candela / 683.
        const double cyclesWPerSr = powerW / (4.0 * kPi) * table.candela[v] * cyclesPerCandela;
        EXPECT_NEAR(cyclesWPerSr, 1.25 * expected / 683.0, 1e-6) << "vertical " << v;
    }

    const nlohmann::json f = exportedWith(s, fl::validation::IesGrid::File, notes);
    EXPECT_EQ(f["lights"][2]["ies_grid"], "file");
    const IesNumbers own = readIesNumbers(f["lights"][2]["ies_text"].get<std::string>());
    EXPECT_EQ(own.vertical, (std::vector<double>{0, 30, 60, 90}));
    EXPECT_EQ(own.candela, (std::vector<double>{600, 450, 150, 0}));
    EXPECT_DOUBLE_EQ(own.multiplier * own.ballast * own.ballastLamp, 1.0);
    EXPECT_NEAR(f["lights"][2]["power_w"].get<double>(), powerW, 1e-12);
}

// The profile's frame goes with the light node: horizontal 0 along the node's +X, 90 along its +Y. With
// the vector the script hands the IES node, (-d.Y, -d.X, -d.aim), Cycles' own angles (kernel/svm/ies.h:
// v = acos(-z), h = atan2(x, y) + pi) are flarelab's.
TEST(CyclesExporter, IesFrameFollowsTheLightNode) {
    fl::scene::Scene s = sceneWithOneLightOfEachKind();
    s.iesProfiles = {smallProfile()};
    // Aimed down (node +Z up), turned 30 degrees about the vertical: node +X = (cos 30, 0, -sin 30),
    // +Y = Z x X = (-sin 30, 0, -cos 30).
    const double c30 = std::cos(kPi / 6.0), s30 = std::sin(kPi / 6.0);
    const glm::dvec3 x(c30, 0.0, -s30), z(0.0, 1.0, 0.0);
    const glm::dvec3 y = glm::cross(z, x);
    fl::scene::Node node;
    node.worldFromNode = glm::mat4(glm::vec4(glm::vec3(x), 0.0f), glm::vec4(glm::vec3(y), 0.0f),
                                   glm::vec4(glm::vec3(z), 0.0f), glm::vec4(0.0f, 3.0f, 0.0f, 1.0f));
    s.nodes = {node};
    s.lights[1].ies = 0;
    s.lights[1].node = 0;
    s.lights[1].directionWorld = glm::vec3(-z);
    std::vector<std::string> notes;
    const nlohmann::json light = exportedWith(s, fl::validation::IesGrid::Table, notes)["lights"][1];
    glm::dvec3 ax, ay, aim;
    for (int k = 0; k < 3; ++k) {
        ax[k] = light["ies_axis_x"][k].get<double>();
        ay[k] = light["ies_axis_y"][k].get<double>();
        aim[k] = light["direction"][k].get<double>();
    }
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(ax[k], x[k], 1e-6);
        EXPECT_NEAR(ay[k], y[k], 1e-6);
        EXPECT_NEAR(aim[k], -z[k], 1e-6);
    }
    for (double vDeg : {10.0, 40.0, 75.0})
        for (double hDeg : {0.0, 60.0, 120.0, 200.0, 330.0}) {
            const double v = vDeg * kPi / 180.0, h = hDeg * kPi / 180.0;
            // flarelab's direction (engine/scene/ies.h): aim * cos v + (X cos h + Y sin h) sin v.
            const glm::dvec3 d = -z * std::cos(v) + (x * std::cos(h) + y * std::sin(h)) * std::sin(v);
            const glm::dvec3 vec(-glm::dot(d, ay), -glm::dot(d, ax), -glm::dot(d, aim));
            const double vc = std::acos(-vec.z / glm::length(vec)) * 180.0 / kPi;
            double hc = (std::atan2(vec.x, vec.y) + kPi) * 180.0 / kPi;
            hc = std::fmod(hc, 360.0);
            EXPECT_NEAR(vc, vDeg, 1e-6);
            EXPECT_NEAR(std::min(std::abs(hc - hDeg), 360.0 - std::abs(hc - hDeg)), 0.0, 1e-6) << vDeg << " " << hDeg;
        }
}

// The ambient reference: a constant world of N nits is a Cycles background of radiance N / 683.
TEST(CyclesExporter, AmbientWorldRadianceIsNitsOver683) {
    const fl::scene::Scene s = sceneWithOneLightOfEachKind();
    fl::validation::CyclesExportOptions o;
    fl::validation::CyclesGeometry g = fl::validation::cyclesGeometryFrom(s);
    std::vector<std::string> notes;
    nlohmann::json d = scriptData(fl::validation::cyclesScriptText(fl::validation::cyclesSceneData(s, o, g, notes)));
    EXPECT_EQ(d["settings"]["world_strength"].get<double>(), 0.0); // no ambient render unless asked
    o.environmentNits = 500.0;
    o.ambientExrPath = "/tmp/ambient.exr";
    d = scriptData(fl::validation::cyclesScriptText(fl::validation::cyclesSceneData(s, o, g, notes)));
    EXPECT_NEAR(d["settings"]["world_strength"].get<double>(), 500.0 / 683.0, 1e-12);
    EXPECT_EQ(d["settings"]["ambient_exr"], "/tmp/ambient.exr");
}

TEST(CyclesExporter, IesFileGridFallsBackToTheTableForTypeB) {
    fl::scene::Scene s = sceneWithOneLightOfEachKind();
    s.iesProfiles = {fl::scene::parseIes({"IESNA:LM-63-2002", "TILT=NONE", "1 -1 1 3 2 2 2 0 0 0", "1 1 10",
                                          "-90 0 90", "0 90", "10 20 10", "5 10 5"},
                                         "typeb.ies")};
    s.lights[1].ies = 0;
    std::vector<std::string> notes;
    const nlohmann::json d = exportedWith(s, fl::validation::IesGrid::File, notes);
    EXPECT_EQ(d["lights"][1]["ies_grid"], "table");
    ASSERT_EQ(notes.size(), 1u);
    EXPECT_NE(notes[0].find("typeb.ies"), std::string::npos);
    EXPECT_EQ(readIesNumbers(d["lights"][1]["ies_text"].get<std::string>()).horizontal.size(), 361u);
}

} // namespace
