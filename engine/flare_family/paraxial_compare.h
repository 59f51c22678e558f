#pragma once
// The cheap path against the physical one, for the sun: per ghost, the paraxial sprite (paraxial_ghosts.h,
// moments computed exactly from the aperture) against the ray-traced ghost (traced_ghost.h: the exact CPU
// tracer on a regular grid of rays, moments from the ray hits on the unbounded sensor plane). Both measured the
// same way: photograph orientation, channel mean of the irradiance ratio, centroid (mm), extent = rms radius
// about the centroid (mm), energy (mm^2: power over the sun's irradiance). A ghost whose traced bundle loses
// more than `maxClippedFraction` of its rays to a clear aperture other than the stop is flagged `clipped`: the
// paraxial model knows only the stop, so it cannot agree there, and the comparison says so instead of hiding it.

#include "flare/aperture.h"
#include "flare_family/paraxial_ghosts.h"

#include <glm/glm.hpp>

#include <vector>

namespace fl::flare_family {

struct ImageMoments {
    glm::dvec2 centroidMm{0.0};
    double extentMm = 0.0;   // rms radius
    double energyMm2 = 0.0;
};

struct ParaxialComparison {
    optics::Ghost ghost;
    double sunAngleDeg = 0.0;  // along +x
    ImageMoments traced, paraxial;
    double centroidErrorMm = 0.0;     // |paraxial - traced|
    double centroidErrorRel = 0.0;    // over the traced extent
    double extentError = 0.0;         // paraxial / traced - 1
    double energyError = 0.0;         // paraxial / traced - 1
    double maxRelativeHeight = 0.0;   // paraxial, on axis: > 1 means clipped by a clear aperture
    double clippedFraction = 0.0;     // traced: share of the rays through the stop that a clear aperture removes
    bool clipped = false;             // clippedFraction > settings.maxClippedFraction
    double marginalIncidenceRad = 0.0; // paraxial: the marginal ray's largest angle of incidence (radians)
    double outsidePupilFraction = 0.0; // traced: share of the energy entering beyond 1.5 paraxial pupil radii
    bool otherBranch = false;          // outsidePupilFraction > maxClippedFraction: rays the model cannot know
    bool irisLimited = true;          // paraxial: the iris bounds the beam (else a lens rim: a disc)
};

struct ParaxialCompareSettings {
    flare::ApertureSettings aperture;
    std::vector<optics::Ghost> ghosts; // empty: the `top` brightest by the paraxial energy estimate
    int top = 8;
    double fNumber = 0.0;              // 0: the lens as written (flare::lensAtFNumber)
    double maxClippedFraction = 0.01;  // above it a ghost is flagged clipped
    int grid = 128;                    // traced rays per side of the bundle's box, per wavelength
    int pilotGrid = 64;                // rays per side over the front aperture that find the box
    int wavelengths = 3;
};

ImageMoments imageMoments(const std::vector<float>& rgba, int width, int height, double pixelWidthMm,
                          double pixelHeightMm);
// The paraxial ghost's moments at sun slope t = (light.x / light.z, light.y / light.z).
ImageMoments paraxialMoments(const ParaxialGhostSet& set, const ParaxialGhost& ghost, const glm::dvec2& slope,
                             const flare::ApertureSettings& aperture);

// Sun angles along +x. The ghosts are chosen once (on axis) and followed across the angles.
std::vector<ParaxialComparison> compareParaxialWithTraced(const optics::Lens& lens,
                                                          const std::vector<double>& sunAnglesDeg,
                                                          const ParaxialCompareSettings& settings = {});

} // namespace fl::flare_family
