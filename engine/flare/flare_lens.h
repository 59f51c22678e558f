#pragma once
// CPU side of the GPU ghosts, no Vulkan: what the flare passes upload for a lens (surfaces, per-wavelength
// reflectance tables of every coating, the ghost list) and the per-frame geometry (the sun's light
// direction in lens space, the entrance box). Reuses the optics definitions (optics/*.h) throughout.

#include "optics/ghosts.h"
#include "optics/lens.h"
#include "optics/spectrum.h"
#include "flare_shared.h"

#include <glm/glm.hpp>

#include <vector>

namespace fl::flare {

// Wavelengths the GPU traces: `requested` equal bins over 380-780 nm (as the reference), or, when 0, one
// (the d line's bin centre, 580 nm) for a lens without dispersion data and coatings, else 3.
int chooseWavelengthCount(const optics::Lens& lens, int requested);
bool lensHasCoatings(const optics::Lens& lens);
// How the GPU's few wavelengths are weighted into RGB (optics::SpectralWeighting): the quadratic weights for 2
// to 7 wavelengths on a lens without multilayer coatings, the intervals' otherwise. Through two single-layer
// or bare surfaces a ghost's throughput is smooth over the spectrum and the parabola through the samples
// integrates it far better (on the Nikon 28-75mm at 10 degrees the default's L1 3.60% -> 2.87%). A multilayer
// stack reflects least in the middle of the spectrum, where the parabola through three samples then puts a
// channel below zero (the fisheye's ghost 6,5 at 40 degrees: green -111%); past 7 samples the intervals are
// within 1% and the quadratic weights grow uneven at the spectrum's ends (docs/PERFORMANCE.md).
optics::SpectralWeighting chooseSpectralWeighting(const optics::Lens& lens, int wavelengths);
// The GPU ghosts' wavelengths and their RGB weights (optics::spectralSamples under chooseSpectralWeighting).
optics::SpectralSamples ghostSpectralSamples(const optics::Lens& lens, int wavelengths);

// The lens with its stop opened or closed to the f-number (the stop's semi-aperture scales with
// nominal / requested; the paraxial f-number is inversely proportional to it). fNumber 0: unchanged.
optics::Lens lensAtFNumber(const optics::Lens& lens, double fNumber);

struct LensUpload {
    gpu::FlareLensHeader header{};
    std::vector<gpu::FlareSurface> surfaces;
    std::vector<glm::vec4> iors;         // [w * S + s]: (n before, n after, before / after, after / before)
    std::vector<float> reflectance;      // [((w * S + s) * 2 + side) * samples + j], side 1: from the image side
    std::vector<gpu::FlareGhost> ghosts;
    std::vector<optics::Ghost> ghostList;
    std::vector<double> wavelengthsNm;
};

// maxAreaScale: fold clamp of the irradiance scale. gridSizes: the grid sizes a ghost may get (at most 6).
LensUpload buildLensUpload(const optics::Lens& lens, const std::vector<optics::Ghost>& ghosts, int wavelengths,
                           const std::vector<int>& gridSizes, double maxAreaScale);

// The full entrance box (x0, y0, x1, y1) in the entrance plane: every ray of direction `light` that meets
// the front surface's clear aperture starts in it (as the reference's).
glm::dvec4 fullEntranceBox(const optics::Lens& lens, double entranceZMm, const glm::dvec3& light);
double entrancePlaneZMm(const optics::Lens& lens);

// Light direction of a sun at angles (x, y) from the axis (the reference's convention).
glm::dvec3 lightFromSunAngles(double sunXDeg, double sunYDeg);
// The sun's angles from a light direction in lens space (z > 0), for reports.
glm::dvec2 sunAnglesDeg(const glm::dvec3& light);

} // namespace fl::flare
