#include "scene/environment.h"

#include "core/error.h"
#include "core/input_limits.h"

#include <stb_image.h>

namespace fl::scene {

EnvironmentMap loadEnvironmentHdr(const std::filesystem::path& path) {
    const std::string name = path.string();
    int w = 0, h = 0, channels = 0;
    if (!stbi_info(name.c_str(), &w, &h, &channels))
        throwUserError(name + ": cannot read as an HDR image (" + stbi_failure_reason() + ")");
    limits::checkImageSize(name, w, h);
    float* data = stbi_loadf(name.c_str(), &w, &h, &channels, 3);
    if (!data) throwUserError(name + ": cannot read as an HDR image (" + stbi_failure_reason() + ")");
    EnvironmentMap env;
    env.width = uint32_t(w);
    env.height = uint32_t(h);
    env.rgb.assign(data, data + size_t(w) * h * 3);
    stbi_image_free(data);
    return env;
}

} // namespace fl::scene
