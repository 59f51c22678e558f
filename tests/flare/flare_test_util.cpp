#include "flare_test_util.h"

#include <cmath>

namespace fl::test {

optics::Lens repoLens(const std::string& relativePath) {
    return optics::readLens(std::string(FLARELAB_REPO_DIR) + "/" + relativePath);
}

flare::FlareConfig sensorConfig(int grid, int wavelengths, const std::vector<optics::Ghost>& ghosts) {
    flare::FlareConfig c;
    c.fixedGrid = grid;
    c.wavelengths = wavelengths;
    c.cullThreshold = 0.0;
    c.ghosts = ghosts;
    c.targetFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
    c.maxVertices = 1u << 21;
    return c;
}

optics::Ghost ghost(const optics::Lens& lens, const std::string& label) { return optics::parseGhost(lens, label); }

bool allFinite(const std::vector<float>& values) {
    for (float v : values)
        if (!std::isfinite(v)) return false;
    return true;
}

glm::dvec2 centroidMm(const flare::SensorImage& im, double& total) {
    glm::dvec2 sum(0.0);
    total = 0.0;
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x) {
            const float* p = &im.rgba[(size_t(y) * size_t(im.width) + size_t(x)) * 4];
            const double v = (double(p[0]) + p[1] + p[2]) / 3.0;
            const glm::dvec2 mm((x + 0.5 - 0.5 * im.width) * im.pixelWidthMm, (0.5 * im.height - y - 0.5) * im.pixelHeightMm);
            sum += v * mm;
            total += v;
        }
    return total > 0.0 ? sum / total : glm::dvec2(0.0);
}

} // namespace fl::test
