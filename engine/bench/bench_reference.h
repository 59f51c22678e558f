#pragma once
// The brute-force reference of the whole flare image (every ghost of the lens summed, in the sensor frame),
// for the benchmark: optics::renderGhostReference with the rays shared out by the ghosts' power. A pilot
// run (few rays per ghost) estimates each ghost's power P; a ghost then gets rays in proportion to P^(2/3)
// (which minimises the summed absolute noise sum_i P_i / sqrt(n_i) for a fixed total), at least
// minRaysPerGhost, rounded up to tiers of minRaysPerGhost * 2^k so that each tier is one reference call.
// Two halves with different seeds: the image is their mean and its noise half their difference
// (image_error.h). The brightest ghosts also keep their own layers, for the per-ghost errors.

#include "bench/image_error.h"
#include "optics/reference.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace fl::bench {

struct BenchReferenceSettings {
    double sunXDeg = 0.0, sunYDeg = 0.0;
    int width = 160;                 // image width; height from the sensor's aspect
    int wavelengths = 32;            // stratified bins over 380-780 nm
    long raysPerHalf = 20000000;     // over all ghosts, per half
    long minRaysPerGhost = 4096;
    long pilotRaysPerGhost = 4096;
    int pilotGrid = 64;              // optics::ReferenceSettings::pilotGrid (the entrance box search)
    int top = 8;                     // how many of the brightest ghosts keep their own layer
    std::uint64_t seed = 1;
    int threads = 0;
    optics::ApertureShape aperture;
    double scale = 1.0;              // multiplies the images (the benchmark's sun scale: display units)
    std::function<void(const std::string&)> log;
};

struct BenchReference {
    int width = 0, height = 0;
    double pixelWidthMm = 0.0, pixelHeightMm = 0.0;
    std::vector<float> rgba;                 // all ghosts, mean of the halves, times scale (RGBA, top row first)
    ImageError noise;                        // of rgba against the truth (halvesNoise)
    std::vector<optics::Ghost> ghosts;       // every ghost of the lens (optics::enumerateGhosts order)
    std::vector<double> powerMm2;            // per ghost, mean of the halves (not scaled)
    std::vector<long> raysPerHalf;           // per ghost
    std::vector<size_t> top;                 // indices into ghosts, brightest first
    std::vector<std::vector<float>> topRgba; // per top ghost, times scale
    std::vector<ImageError> topNoise;
    long raysTotal = 0;                      // both halves and the pilot
    double seconds = 0.0;
};

BenchReference renderBenchReference(const optics::Lens& lens, const BenchReferenceSettings& settings);

} // namespace fl::bench
