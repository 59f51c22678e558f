#pragma once
// The Cycles reference exporter: flarelab's CPU scene mapped to the parameters of a Blender 3.4 Cycles
// scene, written as a Blender Python script (the scene data as JSON at its top, then the fixed body from
// scripts/cycles/build_scene.py) and a binary file of world-space geometry. docs/VALIDATION.md tabulates
// every conversion; the functions below are those conversions, so tests can check them one by one.

#include "scene/scene.h"

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fl::validation {

// The photometric-radiometric conversion Blender's glTF importer uses (555 nm peak efficacy): one watt of
// Cycles light is 683 lumens, so Cycles radiance values are nits / 683.
constexpr double kLumensPerWatt = 683.0;
constexpr double kPi = 3.14159265358979323846;

// Directional: illuminance (lux) to a Cycles sun strength (W/m^2, irradiance at normal incidence).
inline double sunStrengthFromLux(double lux) { return lux / kLumensPerWatt; }
// Point and spot: on-axis intensity (cd) to the power of a Cycles point light of the same intensity:
// Cycles' point light of P watts has intensity P / (4 pi) W/sr in every direction.
inline double pointPowerFromCandela(double candela) { return candela * 4.0 * kPi / kLumensPerWatt; }
// Emission (nits) to a Cycles emission strength (radiance, W/(m^2 sr)).
inline double emissionStrengthFromNits(double nits) { return nits / kLumensPerWatt; }
// The roughness our shader uses (alpha = roughness^2 clamped at 1e-3, shaders/brdf.h), as the Glossy BSDF's
// roughness input, which Cycles squares into alpha.
double cyclesRoughness(double gltfRoughness);

struct CyclesLight {
    std::string name;
    std::string type;              // "sun", "point", "spot"
    glm::dvec3 color{1.0};         // linear Rec.709, file colour times the colour-temperature colour
    double intensity = 0.0;        // lux (sun) or candela (point, spot)
    double powerW = 0.0;           // point, spot: Cycles point light power
    double sunStrengthWm2 = 0.0;   // sun
    glm::dvec3 positionWorld{0.0}, directionWorld{0.0, 0.0, -1.0}, upWorld{0.0, 1.0, 0.0};
    double innerConeRad = 0.0, outerConeRad = 0.0;
    double coneScale = 0.0, coneOffset = 0.0; // glTF cone: saturate(cos * scale + offset)^2
    double blenderSpotSizeRad = 0.0;          // what a Cycles spot would need: 2 * outer
    double blenderSpotBlend = 0.0;            // and (outer - inner) / outer (the glTF importer's mapping)
    double rangeMeters = 0.0;
    bool castShadow = false;
    bool ies = false;              // the profile is not exported (see docs/VALIDATION.md)
};

struct CyclesMaterial {
    std::string name;
    glm::dvec3 baseColor{1.0};
    double metallic = 0.0, roughness = 1.0, cyclesRoughness = 1.0, f0 = 0.04;
    glm::dvec3 emissionColor{0.0}; // normalised to a maximum of 1
    double emissionStrength = 0.0; // Cycles radiance of the brightest channel
    bool textured = false;         // textures are not exported: factors only
};

struct CyclesCamera {
    glm::dvec3 positionWorld{0.0}, forwardWorld{0.0, 0.0, -1.0}, upWorld{0.0, 1.0, 0.0};
    double yfovRad = 0.785398;
    double znear = 0.1;
};

// Shadows: as flarelab draws them (the sun casts a shadow map, point and spot lights cast none), or none.
enum class ShadowMode { AsFlarelab, None };

struct CyclesExportOptions {
    int width = 480, height = 270;
    int samples = 64;
    int seed = 0;
    int maxBounces = 4;
    ShadowMode shadows = ShadowMode::AsFlarelab;
    // Fold G_correlated / G_separable into the Glossy colour (Cycles 3.4's GGX uses the separable Smith
    // G1(V) G1(L); glTF the height-correlated form). false: Cycles' own G, to measure the difference.
    bool smithCorrelated = true;
    std::string blenderExrPath;  // where Blender writes its multilayer EXR
    std::string geometryPath;    // the binary geometry file the script reads
};

CyclesLight cyclesLightFrom(const scene::Light& light, ShadowMode shadows);
CyclesMaterial cyclesMaterialFrom(const scene::Material& material);
// The camera flarelab renders with: the scene's active camera, else its orbit camera framing the bounds.
CyclesCamera cyclesCameraFrom(const scene::Scene& scene);

// World-space triangles per (instance, primitive), as the script reads them.
struct CyclesGeometry {
    std::vector<float> positions, normals; // xyz per vertex
    std::vector<uint32_t> indices;         // relative to each object's first vertex
    nlohmann::json objects;                // [{name, material, first_vertex, vertex_count, first_index, index_count}]
};
CyclesGeometry cyclesGeometryFrom(const scene::Scene& scene);

// The JSON block at the top of the script. notes collects what the mapping could not express.
nlohmann::json cyclesSceneData(const scene::Scene& scene, const CyclesExportOptions& options,
                               const CyclesGeometry& geometry, std::vector<std::string>& notes);
// The whole script: the data block between the markers below, then the body.
std::string cyclesScriptText(const nlohmann::json& data);
constexpr const char* kScriptDataBegin = "# --- flarelab scene data (JSON) ---";
constexpr const char* kScriptDataEnd = "# --- end of flarelab scene data ---";

// Writes the script and the geometry file; returns the notes (printed as warnings by the command).
std::vector<std::string> writeCyclesScript(const scene::Scene& scene, const CyclesExportOptions& options,
                                           const std::string& scriptPath);

} // namespace fl::validation
