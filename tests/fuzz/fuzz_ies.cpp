// IES LM-63 reader, then the GPU table built from the profile (samples every part of the grid).
#include "fuzz_input.h"

#include "core/error.h"
#include "scene/ies.h"

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = fl::fuzz::inputFile(data, size, "input.ies");
    try {
        const fl::scene::IesProfile p = fl::scene::loadIes(path);
        const fl::scene::IesTable t = fl::scene::makeIesTable(p, 19, 37);
        for (float c : t.candela)
            if (!std::isfinite(c) || c < 0.0f)
                std::abort();
    } catch (const fl::UserError&) {
    }
    return 0;
}
