#pragma once
// `flarelab bench flare`: for each lens and sun angle, the reference of the whole flare image
// (bench_reference.h) and every method of bench_methods.h timed and compared with it: per method the GPU
// time of each pass, the CPU and wall time of a frame, and the error of the whole flare (relative L1,
// RMSE) and of each of the brightest ghosts, with the reference's own noise beside it. Files: bench_files.h.
//
// Units: the images hold display values (the frame's pre-exposed radiance): the sun's irradiance ratio g
// times sunScale = sunLux * exposure(EV100) * 4 N^2 / pi, as the app's frame (flare/flare_camera.h), so that
// the culling thresholds mean what they mean in the app and RMSE is in display units (1 = white).

#include "bench/bench_methods.h"
#include "bench/bench_reference.h"

#include <functional>
#include <string>
#include <vector>

namespace fl::bench {

struct FlareBenchSettings {
    std::vector<std::string> lensPaths;
    std::vector<double> sunDeg{10.0};  // along +x
    MethodListOptions methods;
    TimingSettings timing;
    BenchReferenceSettings reference;  // sun, scale and size are set per case
    int compareWidth = 160;            // the error images' width (height from the sensor)
    double sunLux = 100000.0, ev100 = 15.0;
    // Tests: the lens the methods render (same ghosts as the reference's lens), e.g. with one IOR altered.
    std::string methodLensPath;
    std::function<void(const std::string&)> log;
};

struct GhostError {
    std::string ghost;            // label "A,B"
    int rank = 0;                 // 1 = the reference's brightest
    double referencePowerMm2 = 0.0;
    double energyError = 0.0;     // method / reference - 1
    ImageError error, referenceNoise;
};

struct BenchRow {
    std::string lens, method, series;
    double sunDeg = 0.0;
    bool isDefault = false, isBaseline = false, paraxial = false;
    int grid = 0;                 // fixed grid N; 0 adaptive (or sprites)
    int wavelengths = 0;
    double cullThreshold = 0.0;
    int resolutionDivisor = 1;
    uint32_t targetWidth = 0, targetHeight = 0;
    MethodRun run;                // images dropped after the comparison
    ImageError error;             // whole flare against the reference
    double energyError = 0.0;
    ImageError referenceNoise;
    std::vector<GhostError> ghosts;
};

struct ReferenceInfo {
    std::string lens;
    double sunDeg = 0.0;
    int width = 0, height = 0, ghosts = 0;
    long rays = 0;
    double seconds = 0.0;
    ImageError noise;
    double sunScale = 0.0;
};

struct FlareBenchResult {
    std::string device, date;
    std::vector<ReferenceInfo> references;
    std::vector<BenchRow> rows;
};

// Throws UserError for bad settings or files.
FlareBenchResult runFlareBench(const gpu::Context& ctx, const FlareBenchSettings& settings);

// The light direction of a sun `deg` degrees off the axis along +x; past 90 degrees it is behind the camera.
glm::dvec3 lightForSunDeg(double deg);
// The display value of a unit irradiance ratio for the lens (see the units above).
double benchSunScale(const optics::Lens& lens, double sunLux, double ev100, uint32_t width, uint32_t height);

} // namespace fl::bench
