// KHR_lights_punctual, colour temperature (extras flarelab_kelvin), IES profiles (EXT_lights_ies or
// extras flarelab_ies) and the sun mark (name "sun" or extras flarelab_sun: true).
#include "scene/color_temperature.h"
#include "scene/gltf_internal.h"

#include "core/error.h"

#include <algorithm>
#include <cctype>
#include <map>

#include <glm/geometric.hpp>

namespace fl::scene::gltf {
namespace {

std::string lower(std::string s) {
    for (char& ch : s) ch = char(std::tolower((unsigned char)ch));
    return s;
}

bool boolOr(const tinygltf::Value& object, const char* key, bool fallback) {
    const tinygltf::Value* v = member(object, key);
    return v && v->IsBool() ? v->Get<bool>() : fallback;
}

std::string stringOr(const tinygltf::Value& object, const char* key) {
    const tinygltf::Value* v = member(object, key);
    return v && v->IsString() ? v->Get<std::string>() : std::string();
}

// Loads each IES file once; returns its index in Scene::iesProfiles.
int iesIndex(Context& c, std::map<std::string, int>& cache, const std::string& uri, const std::string& where) {
    auto it = cache.find(uri);
    if (it != cache.end()) return it->second;
    std::filesystem::path path = c.directory / uri;
    std::error_code ec; // a URI too long for a file name is the file's mistake, not a filesystem_error
    if (!std::filesystem::exists(path, ec)) fail(c, where, "IES file '" + uri + "' not found (" + path.string() + ")");
    c.scene.iesProfiles.push_back(loadIes(path)); // its own errors name the IES file and line
    int index = int(c.scene.iesProfiles.size()) - 1;
    cache[uri] = index;
    return index;
}

} // namespace

void loadLights(Context& c) {
    std::map<std::string, int> iesCache;
    const tinygltf::Value* iesRoot = extension(c.model.extensions, "EXT_lights_ies");
    for (size_t ni = 0; ni < c.scene.nodes.size(); ++ni) {
        const Node& node = c.scene.nodes[ni];
        if (!node.inScene) continue;
        const tinygltf::Node& in = c.model.nodes[ni];
        const std::string where = "nodes[" + std::to_string(ni) + "]";
        const tinygltf::Value* khr = extension(in.extensions, "KHR_lights_punctual");
        const tinygltf::Value* ies = extension(in.extensions, "EXT_lights_ies");
        if (!khr && !ies) continue;
        Light light;
        light.node = int32_t(ni);
        light.name = in.name;
        light.positionWorld = glm::vec3(node.worldFromNode[3]);
        glm::vec3 dir = -glm::vec3(node.worldFromNode[2]);
        light.directionWorld = glm::length(dir) > 0 ? glm::normalize(dir) : glm::vec3(0, 0, -1);
        float kelvin = float(numberOr(in.extras, "flarelab_kelvin", 0.0));
        light.markedSun = boolOr(in.extras, "flarelab_sun", false) || lower(in.name) == "sun";
        if (khr) {
            const std::string at = where + ".extensions.KHR_lights_punctual.light";
            int index = int(numberOr(*khr, "light", -1));
            checkIndex(c, at, "light", index, c.model.lights.size());
            const tinygltf::Light& l = c.model.lights[size_t(index)];
            if (!l.name.empty()) light.name = l.name;
            if (l.type == "directional") light.type = LightType::Directional;
            else if (l.type == "point") light.type = LightType::Point;
            else if (l.type == "spot") light.type = LightType::Spot;
            else fail(c, "extensions.KHR_lights_punctual.lights[" + std::to_string(index) + "].type",
                      "'" + l.type + "' is not directional, point or spot");
            if (l.color.size() == 3) light.colorLinear = {float(l.color[0]), float(l.color[1]), float(l.color[2])};
            light.intensity = float(l.intensity);
            light.rangeMeters = light.type == LightType::Directional ? 0.0f : float(std::max(l.range, 0.0));
            if (light.type == LightType::Spot) {
                light.innerConeRad = float(l.spot.innerConeAngle);
                light.outerConeRad = float(l.spot.outerConeAngle);
            }
            if (numberOr(l.extras, "flarelab_kelvin", 0.0) > 0.0) kelvin = float(numberOr(l.extras, "flarelab_kelvin", 0.0));
            light.markedSun = light.markedSun || boolOr(l.extras, "flarelab_sun", false) || lower(l.name) == "sun";
            std::string iesUri = stringOr(l.extras, "flarelab_ies");
            if (!iesUri.empty()) {
                light.ies = iesIndex(c, iesCache, iesUri, at + " extras.flarelab_ies");
                light.iesScale = float(numberOr(l.extras, "flarelab_ies_multiplier", 1.0));
            }
        } else {
            light.type = LightType::Point;
        }
        if (ies) {
            const std::string at = where + ".extensions.EXT_lights_ies";
            int index = int(numberOr(*ies, "light", -1));
            const tinygltf::Value* list = iesRoot ? member(*iesRoot, "lights") : nullptr;
            size_t count = list && list->IsArray() ? list->ArrayLen() : 0;
            checkIndex(c, at + ".light", "EXT_lights_ies light", index, count);
            const tinygltf::Value& entry = list->Get(index);
            std::string uri = stringOr(entry, "uri");
            if (uri.empty()) fail(c, "extensions.EXT_lights_ies.lights[" + std::to_string(index) + "]",
                                  "only profiles given by 'uri' are supported");
            light.ies = iesIndex(c, iesCache, uri, at);
            light.iesScale = float(numberOr(*ies, "multiplier", 1.0));
            if (const tinygltf::Value* col = member(*ies, "color"); col && col->IsArray() && col->ArrayLen() == 3)
                light.colorLinear *= glm::vec3(col->Get(0).GetNumberAsDouble(), col->Get(1).GetNumberAsDouble(),
                                               col->Get(2).GetNumberAsDouble());
        }
        if (light.ies >= 0) {
            if (light.type == LightType::Directional)
                fail(c, where, "an IES profile on a directional light");
            light.intensity = float(c.scene.iesProfiles[size_t(light.ies)].maxCandela) * light.iesScale;
        }
        if (kelvin > 0.0f) {
            if (kelvin < 500.0f || kelvin > 100000.0f)
                fail(c, where + " extras.flarelab_kelvin", "colour temperature " + std::to_string(kelvin) +
                                                              " K outside 500..100000");
            light.kelvin = kelvin;
            light.colorLinear *= blackbodyColor(kelvin).rgbLinear;
        }
        c.scene.lights.push_back(light);
    }
}

} // namespace fl::scene::gltf
