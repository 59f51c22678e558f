#pragma once
// The "sensor" output of the GPU ghosts: the ghosts alone rasterised into an image whose pixels cover the
// sensor exactly like optics::ReferenceImage (same size, photograph orientation, irradiance-ratio units),
// for the comparison with the brute-force reference and for benchmarks.

#include "flare/flare_renderer.h"

#include <vector>

namespace fl::flare {

struct SensorImage {
    int width = 0, height = 0;
    double pixelWidthMm = 0.0, pixelHeightMm = 0.0;
    std::vector<float> rgba;
};

// height 0: from the sensor's aspect ratio (as the reference). The renderer must target RGBA32F.
SensorImage renderSensorImage(const gpu::Context& ctx, FlareRenderer& renderer, const glm::dvec3& lightDirection,
                              int width, int height, int soloGhost = -1, const glm::dvec3& sunScale = glm::dvec3(1.0),
                              double sunDiameterDeg = 0.0);

} // namespace fl::flare
