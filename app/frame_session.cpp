#include "frame_session.h"

#include "core/error.h"
#include "core/text_file.h"

#include <cmath>
#include <cstdio>

namespace fl::app {

render::SessionOptions sessionOptions(const FrameOptions& o, bool window) {
    render::SessionOptions s;
    s.window = window;
    s.width = o.width;
    s.height = o.height;
    s.validate = o.validate;
    s.device = o.device;
    return s;
}

int finish(render::Session& session) {
    uint32_t messages = session.shutdown();
    if (messages > 0) {
        std::fprintf(stderr, "flarelab: %u validation message(s): failing\n", messages);
        return kExitValidation;
    }
    return kExitOk;
}

std::map<std::string, std::string> frameAttributes(const FrameOptions& o, const render::FrameSettings& s,
                                                   const std::string& scene) {
    char camera[256];
    std::snprintf(camera, sizeof(camera), "position %.4f %.4f %.4f target %.4f %.4f %.4f vfov_deg %.3f",
                  s.camera.positionWorld.x, s.camera.positionWorld.y, s.camera.positionWorld.z,
                  s.camera.targetWorld.x, s.camera.targetWorld.y, s.camera.targetWorld.z, s.camera.verticalFovDeg);
    char exposure[128];
    std::snprintf(exposure, sizeof(exposure), "%.9g", s.exposure);
    return {{"flarelab.version", FLARELAB_VERSION},
            {"flarelab.scene", scene},
            {"flarelab.camera", camera},
            {"flarelab.ev100", std::to_string(s.ev100)},
            {"flarelab.exposure", exposure},
            {"flarelab.units", "pre-exposed linear Rec.709: radiance in nits times flarelab.exposure"},
            {"flarelab.falloff", o.falloff},
            {"flarelab.tonemap", o.tonemap}};
}

void parseSunPair(const std::string& text, double& x, double& y, bool allowBehind) {
    const size_t comma = text.find(',');
    if (comma == std::string::npos || !parseDouble(trim(text.substr(0, comma)), x) ||
        !parseDouble(trim(text.substr(comma + 1)), y))
        throwUserError("--sun-deg '" + text + "': expected two angles X,Y in degrees (e.g. 10,0)");
    if (!allowBehind) {
        if (std::abs(x) >= 89.0 || std::abs(y) >= 89.0) throwUserError("--sun-deg: angles must be below 89 degrees");
        return;
    }
    // Past 90 degrees the sun is behind the camera (flare::sunWorldFromAngles); at X and Y both +-90 the
    // direction is undefined (the two angles name no one direction).
    if (std::abs(x) > 180.0 || std::abs(y) > 180.0)
        throwUserError("--sun-deg '" + text + "': angles must lie in -180..180 degrees");
    if (std::abs(x) == 90.0 && std::abs(y) == 90.0)
        throwUserError("--sun-deg '" + text + "': X and Y both at 90 degrees name no direction");
}


void checkFinite(const std::vector<float>& pixels, const std::string& what) {
    for (float v : pixels)
        if (!std::isfinite(v))
            throw std::runtime_error(what + ": the rendered frame holds NaN or Inf; nothing was written");
}

} // namespace fl::app
