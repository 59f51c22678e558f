#include "validation/cycles_export.h"

#include "capture/atomic_file.h"
#include "core/error.h"
#include "scene/light_units.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include <glm/geometric.hpp>

namespace fl::validation {

extern const char* const kCyclesScriptBody; // generated from scripts/cycles/build_scene.py

namespace {

nlohmann::json vec(const glm::dvec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

glm::dvec3 perpendicularUp(const glm::dvec3& forward) {
    const glm::dvec3 y(0.0, 1.0, 0.0);
    return std::abs(glm::dot(forward, y)) > 0.999 ? glm::dvec3(1.0, 0.0, 0.0) : y;
}

// Numbers separated by spaces, ten to a line (LM-63 allows any whitespace).
void appendNumbers(std::string& out, const std::vector<double>& values) {
    char buf[32];
    for (size_t i = 0; i < values.size(); ++i) {
        std::snprintf(buf, sizeof(buf), "%.9g", values[i]);
        out += buf;
        out += (i + 1) % 10 == 0 || i + 1 == values.size() ? '\n' : ' ';
    }
}

} // namespace

std::string cyclesIesText(const scene::IesProfile& p, IesGrid grid, IesGrid& used) {
    std::vector<double> vertical, horizontal, candela;
    const bool fileGridFits = p.type == scene::IesPhotometricType::C && !p.verticalDeg.empty() &&
                              !p.horizontalDeg.empty() && p.verticalDeg.front() == 0.0 && p.horizontalDeg.front() == 0.0;
    used = grid == IesGrid::File && fileGridFits ? IesGrid::File : IesGrid::Table;
    if (used == IesGrid::File) {
        vertical = p.verticalDeg;
        horizontal = p.horizontalDeg;
        candela = p.candela; // multiplier and ballast factor applied, as flarelab uses them
    } else {
        const scene::IesTable t = scene::makeIesTable(p, 181, 361); // as render/gpu_scene.cpp uploads it
        for (int i = 0; i < t.verticalCount; ++i)
            vertical.push_back(180.0 * i / (t.verticalCount - 1));
        for (int j = 0; j < t.horizontalCount; ++j)
            horizontal.push_back(t.horizontalCount == 1 ? 0.0 : 360.0 * j / (t.horizontalCount - 1));
        candela.assign(t.candela.begin(), t.candela.end()); // [h][v], as LM-63 lists them
    }
    std::string text = "IESNA:LM-63-2002\n[TEST] flarelab reference cycles: " +
                       std::string(used == IesGrid::File ? "the file's grid" : "flarelab's 1-degree table") +
                       " of " + p.path + "\nTILT=NONE\n";
    // lamps, lumens (-1: absolute), multiplier, vertical count, horizontal count, type C, metres, w, l, h;
    // ballast factor, ballast-lamp factor, input watts.
    text += "1 -1 1 " + std::to_string(vertical.size()) + " " + std::to_string(horizontal.size()) + " 1 2 0 0 0\n";
    text += "1 1 0\n";
    appendNumbers(text, vertical);
    appendNumbers(text, horizontal);
    appendNumbers(text, candela);
    return text;
}

double cyclesRoughness(double gltfRoughness) {
    double r = std::clamp(gltfRoughness, 0.0, 1.0);
    return std::sqrt(std::max(r * r, 1e-3));
}

CyclesLight cyclesLightFrom(const scene::Light& light, ShadowMode shadows) {
    CyclesLight c;
    c.name = light.name;
    c.color = glm::dvec3(light.colorLinear);
    c.intensity = light.intensity;
    c.positionWorld = glm::dvec3(light.positionWorld);
    c.directionWorld = glm::normalize(glm::dvec3(light.directionWorld));
    c.upWorld = perpendicularUp(c.directionWorld);
    c.rangeMeters = light.rangeMeters;
    c.ies = light.ies >= 0;
    if (light.type == scene::LightType::Directional) {
        c.type = "sun";
        c.sunStrengthWm2 = sunStrengthFromLux(light.intensity);
        // Only the sun has a shadow map in flarelab (the first directional light, scene::findSun).
        c.castShadow = shadows == ShadowMode::AsFlarelab;
        return c;
    }
    c.type = light.type == scene::LightType::Spot ? "spot" : "point";
    // An IES light's candela are iesScale times its profile (light.intensity holds the peak): the power is
    // then fixed by Cycles' IES node normalisation (iesPointPowerW), the profile gives the shape and value.
    c.powerW = c.ies ? iesPointPowerW(light.iesScale) : pointPowerFromCandela(light.intensity);
    c.castShadow = false; // flarelab's point and spot lights cast no shadows
    if (light.type == scene::LightType::Spot) {
        c.innerConeRad = light.innerConeRad;
        c.outerConeRad = light.outerConeRad;
        scene::SpotScaleOffset so = scene::spotScaleOffset(light.innerConeRad, light.outerConeRad);
        c.coneScale = so.scale;
        c.coneOffset = so.offset;
        c.blenderSpotSizeRad = 2.0 * light.outerConeRad;
        c.blenderSpotBlend = light.outerConeRad > 0.0f ? 1.0 - double(light.innerConeRad) / light.outerConeRad : 0.0;
    }
    return c;
}

CyclesLight cyclesLightFrom(const scene::Scene& s, size_t index, const CyclesExportOptions& o,
                            std::vector<std::string>& notes) {
    const scene::Light& light = s.lights.at(index);
    CyclesLight c = cyclesLightFrom(light, o.shadows);
    if (!c.ies)
        return c;
    if (size_t(light.ies) >= s.iesProfiles.size())
        throwUserError(s.path, 0, "light '" + light.name + "' refers to IES profile " + std::to_string(light.ies) +
                                      " of " + std::to_string(s.iesProfiles.size()));
    const scene::IesProfile& p = s.iesProfiles[size_t(light.ies)];
    // The frame the shader uses (render/gpu_scene.cpp: the node's +X; pbr.frag: +Y = X x aim).
    glm::dvec3 x(1.0, 0.0, 0.0);
    if (light.node >= 0 && size_t(light.node) < s.nodes.size())
        x = glm::dvec3(s.nodes[size_t(light.node)].worldFromNode[0]);
    x -= c.directionWorld * glm::dot(x, c.directionWorld);
    if (glm::length(x) < 1e-9)
        x = glm::cross(perpendicularUp(c.directionWorld), c.directionWorld);
    c.iesAxisXWorld = glm::normalize(x);
    c.iesAxisYWorld = glm::cross(c.iesAxisXWorld, c.directionWorld);
    IesGrid used = IesGrid::Table;
    c.iesText = cyclesIesText(p, o.iesGrid, used);
    c.iesGrid = used == IesGrid::File ? "file" : "table";
    if (o.iesGrid == IesGrid::File && used != IesGrid::File)
        notes.push_back("light '" + c.name + "': IES profile " + p.path + " is exported on flarelab's 1-degree table "
                        "(Cycles reads only type C grids from vertical 0 and horizontal 0 as flarelab does)");
    return c;
}

CyclesMaterial cyclesMaterialFrom(const scene::Material& m) {
    CyclesMaterial c;
    c.name = m.name;
    c.baseColor = glm::dvec3(m.baseColorFactor);
    c.metallic = std::clamp(double(m.metallicFactor), 0.0, 1.0);
    c.roughness = std::clamp(double(m.roughnessFactor), 0.0, 1.0);
    c.cyclesRoughness = cyclesRoughness(c.roughness);
    c.f0 = m.f0();
    glm::dvec3 nits = glm::dvec3(m.emissiveFactor) * double(m.emissiveStrength);
    double peak = std::max({nits.x, nits.y, nits.z});
    if (peak > 0.0) {
        c.emissionColor = nits / peak;
        c.emissionStrength = emissionStrengthFromNits(peak);
    }
    c.textured = m.baseColor.texture >= 0 || m.metallicRoughness.texture >= 0 || m.emissive.texture >= 0 ||
                 m.normal.texture >= 0;
    return c;
}

CyclesCamera cyclesCameraFrom(const scene::Scene& s) {
    CyclesCamera c;
    // The same camera as render/scene_setup.cpp (cameraFromScene).
    glm::dvec3 center = s.bounds.empty() ? glm::dvec3(0.0) : glm::dvec3(s.bounds.center());
    double radius = s.bounds.empty() ? 1.0 : std::max(0.5 * double(glm::length(s.bounds.max - s.bounds.min)), 0.01);
    if (s.activeCamera >= 0) {
        const scene::Camera& cam = s.cameras[size_t(s.activeCamera)];
        c.positionWorld = glm::dvec3(cam.worldFromCamera[3]);
        c.forwardWorld = -glm::normalize(glm::dvec3(cam.worldFromCamera[2]));
        c.upWorld = glm::normalize(glm::dvec3(cam.worldFromCamera[1]));
        c.yfovRad = cam.yfovRad;
        c.znear = std::max(double(cam.znear), 1e-4);
        return c;
    }
    double distance = radius / std::sin(22.5 * kPi / 180.0) * 1.1;
    glm::dvec3 dir = glm::normalize(glm::dvec3(0.0, 0.35, 1.0));
    c.positionWorld = center + dir * distance;
    c.forwardWorld = -dir;
    c.upWorld = {0.0, 1.0, 0.0};
    c.yfovRad = 45.0 * kPi / 180.0;
    c.znear = std::max(distance * 1e-3, 1e-3);
    return c;
}

CyclesGeometry cyclesGeometryFrom(const scene::Scene& s) {
    CyclesGeometry g;
    g.objects = nlohmann::json::array();
    for (const scene::MeshInstance& inst : s.instances) {
        const scene::Mesh& mesh = s.meshes[inst.mesh];
        const glm::mat3 normalMatrix(inst.normalWorldFromMesh);
        for (uint32_t p = 0; p < mesh.primitiveCount; ++p) {
            const scene::Primitive& prim = s.primitives[mesh.firstPrimitive + p];
            const uint32_t firstVertex = uint32_t(g.positions.size() / 3), firstIndex = uint32_t(g.indices.size());
            for (uint32_t v = 0; v < prim.vertexCount; ++v) {
                const scene::Vertex& vert = s.vertices[prim.firstVertex + v];
                glm::vec3 pw = glm::vec3(inst.worldFromMesh * glm::vec4(vert.position, 1.0f));
                glm::vec3 nw = glm::normalize(normalMatrix * vert.normal);
                g.positions.insert(g.positions.end(), {pw.x, pw.y, pw.z});
                g.normals.insert(g.normals.end(), {nw.x, nw.y, nw.z});
            }
            for (uint32_t i = 0; i + 2 < prim.indexCount; i += 3) {
                uint32_t a = s.indices[prim.firstIndex + i], b = s.indices[prim.firstIndex + i + 1],
                         c = s.indices[prim.firstIndex + i + 2];
                if (inst.mirrored)
                    std::swap(b, c); // keep the winding, hence the geometric normal, facing out
                g.indices.insert(g.indices.end(), {a, b, c});
            }
            // -1 (the glTF default material) maps to the extra material appended last.
            int32_t material = prim.material >= 0 ? prim.material : int32_t(s.materials.size());
            g.objects.push_back({{"name", mesh.name.empty() ? "mesh" : mesh.name},
                                 {"material", material},
                                 {"first_vertex", firstVertex},
                                 {"vertex_count", prim.vertexCount},
                                 {"first_index", firstIndex},
                                 {"index_count", g.indices.size() - firstIndex}});
        }
    }
    return g;
}

nlohmann::json cyclesSceneData(const scene::Scene& s, const CyclesExportOptions& o, const CyclesGeometry& g,
                               std::vector<std::string>& notes) {
    nlohmann::ordered_json d;
    bool emissive = false;
    nlohmann::json materials = nlohmann::json::array();
    std::vector<scene::Material> all = s.materials;
    all.push_back(scene::Material{}); // the glTF default material
    all.back().name = "glTF default";
    for (const scene::Material& m : all) {
        CyclesMaterial c = cyclesMaterialFrom(m);
        emissive = emissive || c.emissionStrength > 0.0;
        if (c.textured)
            notes.push_back("material '" + c.name + "': textures are not exported (factors only)");
        materials.push_back({{"name", c.name}, {"base_color", vec(c.baseColor)}, {"metallic", c.metallic},
                             {"roughness", c.roughness}, {"cycles_roughness", c.cyclesRoughness}, {"f0", c.f0},
                             {"emission_color", vec(c.emissionColor)}, {"emission_strength", c.emissionStrength}});
    }
    nlohmann::json lights = nlohmann::json::array();
    for (size_t li = 0; li < s.lights.size(); ++li) {
        CyclesLight c = cyclesLightFrom(s, li, o, notes);
        lights.push_back({{"name", c.name}, {"type", c.type}, {"color", vec(c.color)}, {"intensity", c.intensity},
                          {"power_w", c.powerW}, {"sun_strength_w_m2", c.sunStrengthWm2},
                          {"position", vec(c.positionWorld)}, {"direction", vec(c.directionWorld)},
                          {"up", vec(c.upWorld)}, {"inner_cone_rad", c.innerConeRad},
                          {"outer_cone_rad", c.outerConeRad}, {"cone_scale", c.coneScale},
                          {"cone_offset", c.coneOffset}, {"blender_spot_size_rad", c.blenderSpotSizeRad},
                          {"blender_spot_blend", c.blenderSpotBlend}, {"range_m", c.rangeMeters},
                          {"cast_shadow", c.castShadow}, {"ies", c.ies}});
        if (c.ies) {
            lights.back()["ies_text"] = c.iesText;
            lights.back()["ies_grid"] = c.iesGrid;
            lights.back()["ies_axis_x"] = vec(c.iesAxisXWorld);
            lights.back()["ies_axis_y"] = vec(c.iesAxisYWorld);
            lights.back()["ies_cycles_factor"] = kCyclesIesFactor;
        }
    }
    CyclesCamera cam = cyclesCameraFrom(s);
    d["settings"] = {{"width", o.width}, {"height", o.height}, {"samples", o.samples}, {"seed", o.seed},
                     {"max_bounces", o.maxBounces}, {"blender_exr", o.blenderExrPath},
                     {"smith_correlated", o.smithCorrelated},
                     {"world_strength", emissionStrengthFromNits(o.environmentNits)},
                     {"ambient_exr", o.ambientExrPath},
                     {"emission_layer", emissive || lights.empty()}};
    d["camera"] = {{"position", vec(cam.positionWorld)}, {"forward", vec(cam.forwardWorld)},
                   {"up", vec(cam.upWorld)}, {"yfov_rad", cam.yfovRad}, {"znear", cam.znear}};
    d["materials"] = materials;
    d["lights"] = lights;
    d["geometry"] = {{"file", o.geometryPath}, {"vertex_count", g.positions.size() / 3},
                     {"index_count", g.indices.size()}};
    d["objects"] = g.objects;
    return nlohmann::json(d);
}

std::string cyclesScriptText(const nlohmann::json& data) {
    std::string text = "# Generated by `flarelab reference cycles`: run with\n"
                       "#   blender -b --factory-startup -noaudio -P THIS_FILE\n"
                       "import json\n";
    text += kScriptDataBegin;
    text += "\nFLARELAB = json.loads(r'''\n" + data.dump(1) + "\n''')\n";
    text += kScriptDataEnd;
    text += "\n";
    text += kCyclesScriptBody;
    return text;
}

std::vector<std::string> writeCyclesScript(const scene::Scene& s, const CyclesExportOptions& o,
                                           const std::string& scriptPath) {
    CyclesGeometry g = cyclesGeometryFrom(s);
    std::vector<std::string> notes;
    const std::string text = cyclesScriptText(cyclesSceneData(s, o, g, notes));
    writeAtomically(o.geometryPath, [&](const std::string& temp) {
        std::ofstream f(temp, std::ios::binary);
        f.write(reinterpret_cast<const char*>(g.positions.data()), std::streamsize(g.positions.size() * 4));
        f.write(reinterpret_cast<const char*>(g.normals.data()), std::streamsize(g.normals.size() * 4));
        f.write(reinterpret_cast<const char*>(g.indices.data()), std::streamsize(g.indices.size() * 4));
        if (!f)
            throwUserError(o.geometryPath, 0, "cannot write the geometry file");
    });
    writeAtomically(scriptPath, [&](const std::string& temp) {
        std::ofstream f(temp);
        f << text;
        if (!f)
            throwUserError(scriptPath, 0, "cannot write the script");
    });
    return notes;
}

} // namespace fl::validation
