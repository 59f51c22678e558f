// Environment maps: Radiance .hdr (stb_image through scene/environment) or OpenEXR
// (capture/image_io), FLARELAB_FUZZ_EXT picks the format.
#include "fuzz_input.h"

#include "capture/image_io.h"
#include "core/error.h"
#include "scene/environment.h"

#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string ext = FLARELAB_FUZZ_EXT;
    const std::string path = fl::fuzz::inputFile(data, size, "input" + ext);
    try {
        if (ext == ".hdr") {
            const fl::scene::EnvironmentMap env = fl::scene::loadEnvironmentHdr(path);
            if (env.rgb.size() != size_t(env.width) * env.height * 3)
                std::abort();
        } else {
            const fl::ExrImage img = fl::readExr(path);
            for (const auto& [layer, rgba] : img.rgba)
                if (rgba.size() != size_t(img.width) * img.height * 4)
                    std::abort();
        }
    } catch (const fl::UserError&) {
    }
    return 0;
}
