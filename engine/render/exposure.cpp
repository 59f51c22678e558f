#include "render/exposure.h"

#include <cmath>

namespace fl::render {

double ev100(const CameraExposure& e) {
    if (e.hasEv100Override)
        return e.ev100Override;
    return std::log2(e.fNumber * e.fNumber / e.shutterSeconds * 100.0 / e.iso);
}

double exposureFromEv100(double ev) { return 1.0 / (1.2 * std::exp2(ev)); }

} // namespace fl::render
