#pragma once
// Brute-force Monte Carlo reference of the ghosts (the ground truth for the GPU ghosts).
//
// Light: a sun at infinity, a uniform disk of angular diameter sunDiameterDeg centred on the direction
// given by sunXDeg, sunYDeg (the sun's angles from the optical axis in x and y; light travels along
// normalize(-tan X, -tan Y, 1)), with an equal-energy spectrum.
// Sampling: per path (each ghost, and the direct path), rays start on an entrance plane in front of the
// first surface, uniformly over a box of that plane; a coarse pilot grid first finds the part of the plane
// whose rays survive the path (importance sampling), and the box is shrunk to it plus a margin. Each ray
// gets one wavelength of `wavelengths` (spectralSamples: each its interval's centroid, in turn) and one
// direction in the sun disk. A ray contributes only when it passes every clear aperture and every crossing
// of the stop, and lands on the sensor. Its weight carries the Fresnel/coating product along the path.
// Units: the image is the sensor irradiance relative to the sun's irradiance on a plane facing the sun,
// in front of the lens (an irradiance ratio, per RGB channel with spectralRgbWeights: white balanced to
// illuminant E, so a flat spectrum through a grey path gives equal channels). Power values are the power
// reaching the sensor divided by that irradiance: an area in mm^2.
// Image orientation: an upright photograph (the sensor image turned 180 degrees): column 0 at the left,
// row 0 at the top; a sun at +X appears right of the centre, a sun at +Y above it.
// Determinism: the work is split into fixed chunks of rays, each seeded from (seed, path, chunk) and merged
// in chunk order, so the result depends on the seed only, not on the thread count.

#include "optics/ghosts.h"
#include "optics/lens.h"
#include "optics/spectrum.h"
#include "optics/trace.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace fl::optics {

struct ReferenceSettings {
    double sunXDeg = 0.0, sunYDeg = 0.0;
    double sunDiameterDeg = 0.53;
    long raysPerPath = 100000;
    int width = 512, height = 0;   // height 0: from the sensor's aspect ratio
    int wavelengths = 16;
    // The wavelengths' RGB weights (spectrum.h). The intervals' by default; a comparison at the GPU's own few
    // wavelengths takes the GPU's (flare::chooseSpectralWeighting), so that both integrate the spectrum alike.
    SpectralWeighting weighting = SpectralWeighting::Intervals;
    double minWavelengthNm = 380.0, maxWavelengthNm = 780.0;
    std::uint64_t seed = 1;
    int threads = 0;               // 0: std::thread::hardware_concurrency()
    std::vector<Ghost> ghosts;     // empty: all ghosts of the lens
    bool includeDirect = true;     // trace the direct path too (its own layer, not in the ghost sum)
    bool layerPerPath = false;     // keep one image per path
    ApertureShape aperture;
    int pilotGrid = 64;            // pilot samples per side of the entrance region
    std::function<void(double fractionDone)> progress;
};

struct PathEstimate {
    bool direct = false;
    Ghost ghost;
    double powerMm2 = 0.0;          // power on the sensor / sun irradiance
    double standardErrorMm2 = 0.0;  // of powerMm2
    double sampledAreaMm2 = 0.0;    // area of the entrance box after the pilot pass (0: nothing survived)
    long rays = 0, raysArrived = 0;
    double relativeError() const { return powerMm2 > 0.0 ? standardErrorMm2 / powerMm2 : 0.0; }
};

struct ReferenceImage {
    int width = 0, height = 0;
    double pixelWidthMm = 0.0, pixelHeightMm = 0.0;
    std::vector<float> ghostsRgba;               // sum of all ghost paths (alpha 1)
    std::vector<float> directRgba;               // the direct path (empty when not traced)
    std::vector<std::vector<float>> pathRgba;    // per path when layerPerPath, in `paths` order
    std::vector<PathEstimate> paths;             // ghosts in the order asked, then the direct path
    double entrancePlaneZMm = 0.0;
};

ReferenceImage renderGhostReference(const Lens& lens, const ReferenceSettings& settings);

// Direction of the light of a sun at angles (x, y) from the axis, toward the lens.
glm::dvec3 sunLightDirection(double sunXDeg, double sunYDeg);

} // namespace fl::optics
