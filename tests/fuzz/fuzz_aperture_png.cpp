// --aperture-image: a PNG read (capture/image_io, stb_image) and turned into the aperture field.
#include "fuzz_input.h"

#include "core/error.h"
#include "flare/aperture.h"

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    fl::flare::ApertureSettings settings;
    settings.imagePath = fl::fuzz::inputFile(data, size, "input.png");
    try {
        const std::vector<float> field = fl::flare::apertureField(settings, 32);
        for (float v : field)
            if (!std::isfinite(v))
                std::abort();
    } catch (const fl::UserError&) {
    }
    return 0;
}
