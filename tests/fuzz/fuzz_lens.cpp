// Lens readers (.lens, .zmx, .dat, .csv: FLARELAB_FUZZ_EXT picks one per target). A lens that reads
// must survive the native format's round trip exactly (lens_io.h promises it), and its paraxial
// analysis must give finite numbers.
#include "fuzz_input.h"

#include "core/error.h"
#include "optics/lens_io.h"
#include "optics/paraxial.h"

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path =
        fl::fuzz::inputFile(data, size, std::string("input") + FLARELAB_FUZZ_EXT);
    fl::optics::Lens lens;
    try {
        lens = fl::optics::readLens(path);
    } catch (const fl::UserError&) {
        return 0;
    }
    const fl::optics::ParaxialResult p =
        fl::optics::analyseParaxial(lens); // validateLens ran it already
    if (!std::isfinite(p.eflMm) || !std::isfinite(p.bflMm))
        std::abort();
    const std::string text = fl::optics::formatLensNative(lens);
    fl::TextFile again{"roundtrip.lens", {}};
    size_t start = 0;
    while (start <= text.size()) {
        const size_t end = text.find('\n', start);
        again.lines.push_back(
            text.substr(start, end == std::string::npos ? std::string::npos : end - start));
        if (end == std::string::npos)
            break;
        start = end + 1;
    }
    const fl::optics::Lens back =
        fl::optics::parseLensNative(again); // must not throw: it was valid
    if (!(back == lens))
        std::abort();
    return 0;
}
