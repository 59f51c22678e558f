#pragma once
// A contact sheet: frames scaled down (box filter) and tiled left to right, top to bottom, into one PNG.

#include <string>
#include <vector>

namespace fl {

// Throws UserError when a frame cannot be read. tileWidth: pixels of each tile (height keeps the aspect).
void writeContactSheet(const std::vector<std::string>& pngPaths, const std::string& outPath, int columns = 4,
                       int tileWidth = 320);

} // namespace fl
