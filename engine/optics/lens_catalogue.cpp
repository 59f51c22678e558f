#include "optics/lens_catalogue.h"

#include "core/error.h"
#include "optics/ghosts.h"
#include "optics/lens_io.h"
#include "optics/paraxial.h"

#include <algorithm>
#include <cmath>

namespace fl::optics {
namespace {

bool isLensFile(const std::filesystem::path& p) {
    std::string ext = p.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".lens" || ext == ".zmx" || ext == ".dat" || ext == ".csv";
}

CatalogueEntry summarise(const std::filesystem::path& path) {
    CatalogueEntry e;
    e.path = path.string();
    try {
        const Lens lens = readLens(path);
        const ParaxialResult p = analyseParaxial(lens);
        e.name = lens.name;
        e.eflMm = p.eflMm;
        e.fNumber = p.fNumber;
        e.surfaces = lens.refractingSurfaceCount();
        for (const Surface& s : lens.surfaces) e.asphericSurfaces += s.isAspheric() ? 1 : 0;
        e.ghosts = int(enumerateGhosts(lens).size());
        if (!std::isfinite(e.eflMm) || !std::isfinite(e.fNumber)) throwUserError(e.path + ": non-finite paraxial values");
    } catch (const std::exception& ex) {
        // UserError carries "file:line: what"; a paraxial error names the lens, not the file.
        const std::string what = ex.what();
        e = CatalogueEntry{};
        e.path = path.string();
        e.error = what.rfind(e.path, 0) == 0 ? what : e.path + ": " + what;
    }
    return e;
}

} // namespace

std::vector<CatalogueEntry> readLensCatalogue(const std::filesystem::path& folder) {
    std::error_code ec;
    if (!std::filesystem::is_directory(folder, ec)) throwUserError(folder.string() + ": not a folder");
    std::vector<std::filesystem::path> files;
    for (auto it = std::filesystem::recursive_directory_iterator(folder, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec))
        if (it->is_regular_file(ec) && isLensFile(it->path())) files.push_back(it->path());
    if (ec) throwUserError(folder.string() + ": cannot list the folder (" + ec.message() + ")");
    std::sort(files.begin(), files.end());
    std::vector<CatalogueEntry> entries;
    entries.reserve(files.size());
    for (const std::filesystem::path& f : files) entries.push_back(summarise(f));
    std::stable_sort(entries.begin(), entries.end(), [](const CatalogueEntry& a, const CatalogueEntry& b) {
        if (a.ok() != b.ok()) return a.ok();
        return a.ok() && a.eflMm < b.eflMm;
    });
    return entries;
}

std::vector<std::string> lensFilesIn(const std::filesystem::path& folder) {
    std::error_code ec;
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(folder, ec))
        if (e.is_regular_file(ec) && isLensFile(e.path())) files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    return files;
}

} // namespace fl::optics
