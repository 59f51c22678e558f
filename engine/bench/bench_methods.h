#pragma once
// The flare methods the benchmark compares, and one measured run of each: the GPU time of every pass
// (timestamp queries, median of the frames after warm-up), the CPU time to record a frame, the wall time of
// a submitted-and-waited frame (on lavapipe the "GPU" is the CPU, and its timestamps around compute passes
// are not always trustworthy, so the wall time is the figure to believe there), and the images the error
// is measured on: the whole flare in the sensor frame and each of the reference's brightest ghosts alone.
//   traced   - flare::FlareRenderer (the ray-traced ghosts) with a FlareConfig
//   paraxial - flare_family::ScreenGhostPass (paraxial sprites of the aperture) with the sun drawn by it

#include "flare/flare_renderer.h"
#include "optics/reference.h"

#include <string>
#include <vector>

namespace fl::bench {

enum class MethodKind { Traced, Paraxial };

struct BenchMethod {
    std::string series;           // the chart's series, e.g. "fixed grid, 3 wavelengths"
    std::string name;             // unique row name, e.g. "fixed-g32-w3"
    MethodKind kind = MethodKind::Traced;
    flare::FlareConfig config;    // traced: grid, wavelengths, culling (aperture and format set by the run)
    int wavelengths = 3;          // paraxial
    double cullThreshold = 1e-3;  // paraxial (display units)
    int resolutionDivisor = 1;    // the timed target is the frame size / this (the app's --flare-resolution)
    bool isDefault = false, isBaseline = false;
};

struct MethodListOptions {
    bool quick = false;              // a few small configurations (tests, a first look)
    std::vector<int> grids;          // empty: 8 16 32 64 128 (quick: 8 16 32)
    std::vector<int> wavelengths;    // empty: 1 3 7 11 (quick: 1 3)
    std::vector<double> culls;       // empty: 1e-2 1e-3 1e-4 1e-5 (quick: 1e-2 1e-3)
    uint64_t maxVertices = 1u << 24; // fixed grids needing more vertices are left out (memory)
    std::vector<std::string> only;   // method names to run (empty: all); an unknown name is a UserError
    int resolutionDivisor = 4;       // every method's flare target: the frame / this (the app's default 4);
                                     // when not 1, the baseline and the default also at full resolution
};
// ghostCount: the lens's ghosts (fixed grids trace all of them).
std::vector<BenchMethod> benchMethods(const MethodListOptions& options, size_t ghostCount);

struct BenchScene {
    glm::dvec3 lightDirection{0.0, 0.0, 1.0}; // lens space, as FlareFrameInput
    double sunScale = 1.0;                    // display value of a unit irradiance ratio
    int compareWidth = 160, compareHeight = 0; // the error images (the reference's size)
    std::vector<size_t> topGhosts;            // indices into optics::enumerateGhosts(lens)
    optics::ApertureShape aperture;
};

struct TimingSettings {
    uint32_t width = 1280, height = 720; // the frame; the flare target is this / resolutionDivisor
    int warmup = 2;
    int frames = 10;
    double budgetSeconds = 6.0;          // fewer frames (at least 3) when a method is slow
    bool checkOutputs = true;            // read every output buffer back for NaN/Inf
    bool profile = false;                // each pass submitted alone and waited for: wall ms per pass
    double sunStepDeg = 0.25;            // the sun turns this much further off the axis each frame (a capture,
                                         // a dragged sun: no frame sees the previous frame's sun)
};

struct PassTime {
    std::string name;
    double milliseconds = 0.0;
};

struct MethodRun {
    std::vector<PassTime> passes;         // GPU medians, in pass order
    double gpuMs = 0.0;                   // sum of the passes' medians
    double cpuRecordMs = 0.0;             // median CPU time recording a frame
    double wallMs = 0.0;                  // median wall time of a submitted-and-waited frame
    double wallMeanMs = 0.0;              // mean of the same (a plan kept over some frames is paid on others)
    int frames = 0;
    std::vector<float> image;             // the whole flare, sensor frame, display units (RGBA)
    std::vector<std::vector<float>> topImages; // traced only: each top ghost alone
    flare::FlareStats stats;              // traced only
    uint32_t sprites = 0;                 // paraxial only
    size_t nonFinite = 0;                 // NaN/Inf in the output buffers and images
    std::string nonFiniteWhere;           // which buffers ("vertices 12, areas 3")
    double lostFraction = 0.0;            // traced: grid vertices of the frame missed or TIR / all
    int wavelengths = 0;
};

MethodRun runMethod(const gpu::Context& ctx, const optics::Lens& lens, const BenchMethod& method,
                    const BenchScene& scene, const TimingSettings& timing);

flare::ApertureSettings apertureSettingsFor(const optics::ApertureShape& shape);

} // namespace fl::bench
