#include "scene/sun.h"

#include "scene/light_units.h"

#include <glm/geometric.hpp>

namespace fl::scene {

SunInfo findSun(const Scene& scene, float angularDiameterDeg) {
    SunInfo sun;
    int best = -1;
    for (size_t i = 0; i < scene.lights.size(); ++i) {
        const Light& l = scene.lights[i];
        if (l.type != LightType::Directional) continue;
        if (l.markedSun) {
            best = int(i);
            break;
        }
        if (best < 0 || l.intensity > scene.lights[size_t(best)].intensity) best = int(i);
    }
    if (best < 0) return sun;
    const Light& l = scene.lights[size_t(best)];
    sun.present = true;
    sun.light = best;
    sun.directionToSun = -glm::normalize(l.directionWorld);
    sun.illuminanceLux = l.intensity;
    sun.colorLinear = l.colorLinear;
    sun.angularDiameterDeg = angularDiameterDeg;
    sun.radianceNits = float(discRadianceNits(l.intensity, double(angularDiameterDeg) * 3.14159265358979323846 / 180.0));
    return sun;
}

} // namespace fl::scene
