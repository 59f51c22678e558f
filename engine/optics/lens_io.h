#pragma once
// Reading and writing lens prescriptions. The format is chosen by the file extension:
//   .lens  the native format (lenses/README.md), written by writeLensNative
//   .zmx   Zemax OpticStudio sequential files (STANDARD and EVENASPH surfaces, ___BLANK model glasses)
//   .dat   pbrt-v3/v4 lens tables (radius, thickness, eta, aperture diameter)
//   .csv   the project's prescription tables (radius_mm,thickness_mm,nd,abbe,semi_aperture_mm,coating_nm,kind)
// Every unsupported or malformed input throws UserError "file:line: what"; nothing is guessed.

#include "core/text_file.h"
#include "optics/lens.h"

#include <filesystem>
#include <string>

namespace fl::optics {

struct LensReadOptions {
    int config = 1; // Zemax multi-configuration files: which configuration (1-based)
};

Lens readLens(const std::filesystem::path& path, const LensReadOptions& options = {});

Lens parseLensNative(const TextFile& file);
Lens parseLensZemax(const TextFile& file, int config);
Lens parseLensPbrt(const TextFile& file);
Lens parseLensCsv(const TextFile& file);

std::string formatLensNative(const Lens& lens);
// Writes to path + ".tmp" and renames, so a failed write leaves no half file.
void writeLensNative(const Lens& lens, const std::filesystem::path& path);

// Shortest text that reads back as exactly the same double.
std::string formatNumber(double value);

// The index of a single-layer coating of MgF2, the default material of imported per-surface coatings.
constexpr double kMgF2Index = 1.38;

} // namespace fl::optics
