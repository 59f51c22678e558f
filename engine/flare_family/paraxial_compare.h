#pragma once
// The cheap path against the physical one, for the sun: per ghost, the paraxial sprite (paraxial_ghosts.h,
// moments computed exactly from the aperture) against the ray-traced ghost (flare::FlareRenderer in sensor
// mode, flare/sensor_image.h, one ghost at a time on a fixed grid). Both in photograph orientation on the
// sensor, channel mean of the irradiance ratio: centroid (mm), extent (rms radius about the centroid, mm)
// and energy (image sum times pixel area, mm^2).

#include "flare/aperture.h"
#include "flare_family/paraxial_ghosts.h"
#include "gpu/context.h"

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
    bool insideSensor = false;        // the traced ghost lies within the sensor (moments not cropped)
};

struct ParaxialCompareSettings {
    flare::ApertureSettings aperture;
    std::vector<optics::Ghost> ghosts; // empty: the `top` brightest by the paraxial estimate
    int top = 8;
    double maxRelativeHeight = 0.9;    // choose among ghosts whose paraxial beam stays inside this fraction of
                                       // every clear aperture on axis (unclipped); <= 0: any ghost
    int width = 192;                   // sensor image width
    int grid = 64;                     // the traced ghosts' fixed grid
    int wavelengths = 3;
};

ImageMoments imageMoments(const std::vector<float>& rgba, int width, int height, double pixelWidthMm,
                          double pixelHeightMm);
// The paraxial ghost's moments at sun slope t = (light.x / light.z, light.y / light.z).
ImageMoments paraxialMoments(const ParaxialGhostSet& set, const ParaxialGhost& ghost, const glm::dvec2& slope,
                             const flare::ApertureSettings& aperture);

std::vector<ParaxialComparison> compareParaxialWithTraced(const gpu::Context& ctx, const optics::Lens& lens,
                                                          const std::vector<double>& sunAnglesDeg,
                                                          const ParaxialCompareSettings& settings = {});

} // namespace fl::flare_family
