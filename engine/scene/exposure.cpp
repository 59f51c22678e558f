#include "scene/exposure.h"

#include <cmath>

namespace fl::scene {

float ev100FromCamera(const PhysicalCamera& camera) {
    double n = camera.fNumber, t = camera.shutterSeconds, s = camera.iso;
    return float(std::log2(n * n / t * 100.0 / s));
}

float exposureFromEv100(float ev100) { return float(1.0 / (1.2 * std::exp2(double(ev100)))); }

} // namespace fl::scene
