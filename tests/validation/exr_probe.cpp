// A debugging aid for validation work: prints a layer's luminance at pixels, or a coarse grid of the
// ratio of two files' layers. Usage: flarelab_exr_probe A.exr LAYER [B.exr] [grid columns]
#include "capture/image_io.h"
#include "validation/compare.h"

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: %s A.exr LAYER [B.exr [COLUMNS]]\n", argv[0]);
        return 1;
    }
    const fl::ExrImage a = fl::readExr(argv[1]);
    const std::string layer = argv[2] == std::string("beauty") ? "" : argv[2];
    const std::vector<double> ya = fl::validation::luminance(a.rgba.at(layer));
    std::vector<double> yb;
    if (argc > 3 && argv[3][0] != 0) // "" : A alone
        yb = fl::validation::luminance(fl::readExr(argv[3]).rgba.at(layer));
    const int columns = argc > 4 ? std::atoi(argv[4]) : 16;
    const int step = std::max(1, a.width / columns);
    for (int y = step / 2; y < a.height; y += step) {
        for (int x = step / 2; x < a.width; x += step) {
            const size_t i = size_t(y) * a.width + x;
            if (yb.empty())
                std::printf("%7.4f ", ya[i]);
            else
                std::printf(yb[i] > 1e-6 ? "%6.3f " : "   -   ", ya[i] / yb[i]);
        }
        std::printf("\n");
    }
    return 0;
}
