#include "optics/lens_io.h"

#include "core/error.h"

namespace fl::optics {

Lens readLens(const std::filesystem::path& path, const LensReadOptions& options) {
    std::string ext = path.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".lens" && ext != ".zmx" && ext != ".dat" && ext != ".csv")
        throwUserError(path.string() + ": unknown lens format '" + ext + "' (.lens, .zmx, .dat, .csv)");
    if (ext != ".zmx" && options.config != 1)
        throwUserError(path.string() + ": --config applies to Zemax multi-configuration files only");
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throwUserError(path.string() + ": file not found" + (ec ? " (" + ec.message() + ")" : ""));
    const TextFile file = readTextFile(path);
    if (ext == ".lens") return parseLensNative(file);
    if (ext == ".zmx") return parseLensZemax(file, options.config);
    if (ext == ".dat") return parseLensPbrt(file);
    return parseLensCsv(file);
}

} // namespace fl::optics
