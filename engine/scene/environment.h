#pragma once
// Equirectangular environment maps as linear float RGB, rows top (zenith) to bottom as stored in the
// file; the mapping of columns to azimuth is the renderer's convention, this file only decodes.
// .hdr (Radiance RGBE) is decoded here with stb_image; .exr is read by engine/capture into the same struct.

#include <cstdint>
#include <filesystem>
#include <vector>

namespace fl::scene {

struct EnvironmentMap {
    uint32_t width = 0, height = 0;
    std::vector<float> rgb; // [(y * width + x) * 3 + c], linear radiance (relative units in .hdr files)
};

// Throws UserError "path: ..." when the file is missing or not a Radiance .hdr image.
EnvironmentMap loadEnvironmentHdr(const std::filesystem::path& path);

} // namespace fl::scene
