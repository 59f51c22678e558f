#pragma once
// `flarelab bench stability`: where each method breaks. For every lens, the sun from the axis to past the
// field of view and behind the camera, and the f-number from the lens's own stop to closed down (at one sun
// angle): the error of the whole flare against a cheap reference (bench_reference.h, its noise recorded),
// NaN/Inf in any output buffer (FlareRenderer::readOutputs, the sprites, the images), folded bundles
// (FlareStats::folds), the share of GPU grid vertices lost (missed or TIR), and from a CPU probe of the lens
// (optics::tracePath on a grid of every ghost) the shares of rays ending in total internal reflection and
// of rays lost. A method "jumps" where its total L1 rises by more than jumpL1 over the previous angle and
// at least doubles. Behind the camera there is no reference: the error is 0 when nothing is drawn, else 1.
// A method that throws is recorded with its message (a crash is a bug to report).

#include "bench/flare_bench.h"

#include <filesystem>

namespace fl::bench {

struct StabilitySettings {
    std::vector<std::string> lensPaths;
    std::vector<double> sunDeg{0, 5, 10, 20, 30, 45, 60, 75, 88, 95, 120, 150, 180};
    std::vector<double> fNumberFactors{1, 2, 4, 8}; // times the lens's own (paraxial) f-number
    double fNumberSunDeg = 10.0;
    std::vector<std::string> methods{"baseline-g32-w3", "adaptive-c1e-03", "paraxial-w3-c1e-03"};
    BenchReferenceSettings reference;               // rays per half etc. (sun, size, scale set per case)
    int compareWidth = 96;
    double sunLux = 100000.0, ev100 = 15.0;
    double jumpL1 = 0.25;
    std::function<void(const std::string&)> log;
};

struct StabilityRow {
    std::string lens, method;
    double sunDeg = 0.0, fNumber = 0.0;
    bool hasReference = false, jump = false;
    double l1 = 0.0, relativeRmse = 0.0, energyError = 0.0, referenceNoiseL1 = 0.0;
    size_t nonFinite = 0;
    std::string nonFiniteWhere, failure;   // failure: the exception's message when the method threw
    uint32_t folds = 0, drawn = 0, culled = 0, vertices = 0, sprites = 0;
    double gpuLostFraction = 0.0;          // traced: grid vertices missed or TIR / vertices
    double tirFraction = 0.0, lostFraction = 0.0; // CPU probe of the lens (all ghosts)
    double wallMs = 0.0;
};

struct StabilityResult {
    std::string device, date;
    std::vector<StabilityRow> rows;
};

StabilityResult runStability(const gpu::Context& ctx, const StabilitySettings& settings);
// stability.csv, stability.json, stability-<lens>.dat (L1 against sun angle per method, own f-number).
void writeStabilityFiles(const std::filesystem::path& dir, const StabilityResult& result);

} // namespace fl::bench
