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
// IES profiles. Cycles' IES Texture node (ShaderNodeTexIES) outputs, for a profile value of c candela,
// c * multiplier * ballast factor * ballast-lamp factor * 0.0706650768394, where the constant is
// 4 pi / 177.83 ("the D65 standard illuminant has a luminous efficacy of 177.83": Cycles' util/ies.cpp,
// IESFile::parse); there is no normalisation by the profile's maximum. Its output multiplies the emission of
// the light's node shader, and a Cycles point light of P watts emits P / (4 pi) W/sr per unit of shader
// strength, so a point light of P watts with the node gives c * P / 177.83 W/sr. flarelab's value is
// iesScale * c candela = iesScale * c / 683 W/sr, hence P = iesScale * 4 pi / (683 * 0.0706650768394)
// = iesScale * 177.83 / 683 = 0.26037 W per unit multiplier, whatever the profile.
constexpr double kCyclesIesFactor = 0.0706650768394; // Cycles' candela-to-watt factor in the IES node
inline double iesPointPowerW(double iesScale) { return iesScale * 4.0 * kPi / (kLumensPerWatt * kCyclesIesFactor); }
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
    bool ies = false;              // an IES profile multiplies the light (Cycles' IES Texture node)
    // The profile's frame: vertical 0 along directionWorld, horizontal 0 along iesAxisXWorld (the light
    // node's +X, made perpendicular to the aim), 90 along iesAxisYWorld = iesAxisX x direction (node +Y).
    glm::dvec3 iesAxisXWorld{1.0, 0.0, 0.0}, iesAxisYWorld{0.0, 1.0, 0.0};
    std::string iesText;           // the LM-63 text given to the node (see IesGrid)
    std::string iesGrid;           // "table" or "file": which grid iesText holds
};

// Which angle grid the profile handed to Cycles uses:
//  Table: flarelab's GPU table (makeIesTable: 181 vertical x 361 horizontal 1-degree steps, 1 column when
//         axially symmetric), i.e. what the shader samples (bilinearly): Cycles' cubic interpolation of it
//         reproduces the piecewise-linear table to within the kinks of the 1-degree grid.
//  File:  the file's own angles and candela (after multiplier and ballast factor, as flarelab reads them):
//         Cycles interpolates them cubically where flarelab interpolates linearly (a model difference).
//         Only for type C profiles starting at vertical 0 and horizontal 0 (Cycles rotates 90..270
//         profiles and treats type B approximately); others fall back to Table with a note.
enum class IesGrid { Table, File };
// The LM-63-2002 text of the profile with multiplier, ballast and ballast-lamp factors 1, so that the node
// gives 0.0706650768394 per flarelab candela. usedGrid tells what was written.
std::string cyclesIesText(const scene::IesProfile& profile, IesGrid grid, IesGrid& usedGrid);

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
    IesGrid iesGrid = IesGrid::Table;
    // > 0: also render the ambient term: a constant white world of this luminance (nits), the lights
    // excluded, every object's shadow visibility off (flarelab's image-based ambient is unoccluded), in a
    // second render of the same script to ambientExrPath (one world per Blender scene: the light layers
    // must not see it).
    double environmentNits = 0.0;
    std::string ambientExrPath;
    std::string blenderExrPath;  // where Blender writes its multilayer EXR
    std::string geometryPath;    // the binary geometry file the script reads
};

CyclesLight cyclesLightFrom(const scene::Light& light, ShadowMode shadows);
// The same with the light's IES profile and frame filled in from the scene (light index into s.lights).
CyclesLight cyclesLightFrom(const scene::Scene& s, size_t light, const CyclesExportOptions& options,
                            std::vector<std::string>& notes);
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
