#pragma once
// GPU ghosts against the brute-force reference (optics/reference.h): the same lens, sun, wavelengths and
// sensor; per ghost the total energy and the relative L1 difference over its pixels.

#include "flare/sensor_image.h"
#include "optics/reference.h"

#include <functional>
#include <string>
#include <vector>

namespace fl::flare {

struct CompareSettings {
    double sunXDeg = 0.0, sunYDeg = 0.0;
    double sunDiameterDeg = 0.0;  // the sun's disc, for the reference and (gpuSunDisc) the GPU
    bool gpuSunDisc = true;       // false: the GPU draws a point sun whatever the reference's disc
    int grid = 64;                // the GPU's fixed grid (0: the adaptive grids of `quality`)
    std::string quality;          // "draft", "default", "quality": that preset's grids and plan (empty: none)
    double cutLossBudget = -1.0;  // >= 0: FlareConfig::cutLossBudget (0: grids not raised at the cuts)
    bool boxFromCoarse = true;    // the GPU's fine grid over the coarse pass's box (else the full entrance box)
    long rays = 400000;           // reference rays per ghost (two halves of different seeds)
    long selectionRays = 20000;   // reference rays per ghost when finding the brightest ghosts
    int top = 10;                 // how many of the brightest ghosts (per the reference)
    std::vector<optics::Ghost> ghosts; // given: compare these instead of the brightest
    int width = 96;               // comparison image width (height from the sensor)
    int wavelengths = 8;
    std::uint64_t seed = 1;
    int threads = 0;
    optics::ApertureShape aperture; // the reference's; the GPU gets the same shape
};

struct GhostComparison {
    optics::Ghost ghost;
    double referenceMm2 = 0.0;     // image sum times pixel area (channel mean)
    double gpuMm2 = 0.0;
    double referenceRelativeError = 0.0; // the reference's own standard error / power
    double energyError = 0.0;      // gpu / reference - 1
    double l1 = 0.0;               // sum |gpu - ref| / sum |ref| over pixels and channels
    double referenceNoiseL1 = 0.0; // the reference's own L1 noise: half the L1 between its two halves
    int width = 0, height = 0;     // the two images (RGBA, top row first), for `flare compare --out`
    std::vector<float> gpuRgba, referenceRgba;
};

// The brightest `count` ghosts of the lens by the reference's power estimate.
std::vector<optics::Ghost> brightestGhosts(const optics::Lens& lens, const CompareSettings& settings, int count);

std::vector<GhostComparison> compareWithReference(const gpu::Context& ctx, const optics::Lens& lens,
                                                  const CompareSettings& settings);

// Image-space measures shared with the tests.
double imagePowerMm2(const std::vector<float>& rgba, double pixelAreaMm2);
double relativeL1(const std::vector<float>& value, const std::vector<float>& reference);

} // namespace fl::flare
