#pragma once
// Helpers of the flare tests: lenses from the repository, a renderer in sensor mode, image measures.

#include "flare/compare.h"
#include "optics/lens_io.h"

#include <string>
#include <vector>

namespace fl::test {

optics::Lens repoLens(const std::string& relativePath);
// A sensor-mode renderer (RGBA32F target, no culling unless asked) for `ghosts` (empty: all).
flare::FlareConfig sensorConfig(int grid, int wavelengths, const std::vector<optics::Ghost>& ghosts = {});
optics::Ghost ghost(const optics::Lens& lens, const std::string& label);
bool allFinite(const std::vector<float>& values);
// Centroid in sensor mm relative to the centre (x right, y up, photograph orientation), and the total.
glm::dvec2 centroidMm(const flare::SensorImage& image, double& total);

} // namespace fl::test
