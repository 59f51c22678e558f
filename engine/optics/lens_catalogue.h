#pragma once
// A folder of lens files as a catalogue: every .lens, .zmx, .dat and .csv file under it (recursively), read
// and summarised, or, for a file the readers refuse, its error. Sorted by focal length, refused files last.

#include <filesystem>
#include <string>
#include <vector>

namespace fl::optics {

struct CatalogueEntry {
    std::string path;        // as found under the folder
    std::string name;        // the lens's name ("" when refused)
    double eflMm = 0.0, fNumber = 0.0;
    int surfaces = 0;        // refracting surfaces
    int asphericSurfaces = 0;
    int ghosts = 0;          // two-bounce paths
    std::string error;       // the reader's "file:line: what" ("" when read)
    bool ok() const { return error.empty(); }
};

// Throws UserError when `folder` is not a readable folder. Files are read one by one; a refused file never
// stops the others.
std::vector<CatalogueEntry> readLensCatalogue(const std::filesystem::path& folder);

// The lens files of a folder (the catalogue's extensions, not recursive), sorted by path: what the viewer's
// next/previous lens keys walk.
std::vector<std::string> lensFilesIn(const std::filesystem::path& folder);

} // namespace fl::optics
