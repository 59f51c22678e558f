#include "capture/contact_sheet.h"

#include "capture/image_io.h"
#include "core/error.h"

#include <algorithm>

namespace fl {

void writeContactSheet(const std::vector<std::string>& paths, const std::string& outPath, int columns, int tileWidth) {
    if (paths.empty())
        throwUserError(outPath, 0, "contact sheet: no frames");
    PngImage first = readPng(paths.front());
    const int tileHeight = std::max(1, tileWidth * first.height / std::max(1, first.width));
    const int gap = 4;
    columns = std::max(1, std::min(columns, int(paths.size())));
    const int rows = (int(paths.size()) + columns - 1) / columns;
    const int width = columns * tileWidth + (columns + 1) * gap, height = rows * tileHeight + (rows + 1) * gap;
    std::vector<uint8_t> sheet(size_t(width) * height * 4, 24);
    for (size_t i = 3; i < sheet.size(); i += 4)
        sheet[i] = 255;
    for (size_t k = 0; k < paths.size(); ++k) {
        PngImage img = k == 0 ? first : readPng(paths[k]);
        const int ox = gap + int(k % columns) * (tileWidth + gap), oy = gap + int(k / columns) * (tileHeight + gap);
        for (int y = 0; y < tileHeight; ++y)
            for (int x = 0; x < tileWidth; ++x) {
                // Box filter over the source pixels this tile pixel covers.
                int x0 = x * img.width / tileWidth, x1 = std::max(x0 + 1, (x + 1) * img.width / tileWidth);
                int y0 = y * img.height / tileHeight, y1 = std::max(y0 + 1, (y + 1) * img.height / tileHeight);
                unsigned sum[3] = {0, 0, 0}, n = 0;
                for (int sy = y0; sy < y1; ++sy)
                    for (int sx = x0; sx < x1; ++sx, ++n)
                        for (int c = 0; c < 3; ++c)
                            sum[c] += img.rgba8[(size_t(sy) * img.width + sx) * 4 + c];
                uint8_t* out = &sheet[(size_t(oy + y) * width + ox + x) * 4];
                for (int c = 0; c < 3; ++c)
                    out[c] = uint8_t(sum[c] / n);
            }
    }
    writePng(outPath, width, height, sheet);
}

} // namespace fl
