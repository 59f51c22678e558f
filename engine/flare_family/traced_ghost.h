#pragma once
// The ray-traced side of the cheap-against-physical comparison, on the CPU with the exact tracer
// (optics/trace.h, double precision: the tracer the reference and the GPU ghosts port). A ghost's rays for a
// parallel light start on a regular grid over the entrance plane (flare::entrancePlaneZMm), first a pilot grid
// over the front clear aperture, then `grid` x `grid` rays over the box of the pilot rays that pass every
// crossing of the stop (plus 1.5 pilot cells). Its moments are taken from the ray hits on the sensor plane,
// unbounded (nothing is cropped by the sensor's edge and nothing is blurred by pixels), weighted by the path's
// throughput and the wavelength's spectral weight: the same definitions as the paraxial sprite's
// (paraxial_compare.h: channel mean, rms radius about the centroid, photograph orientation).
//
// Clipping: the paraxial model knows the stop and no other clear aperture, so the traced bundle is measured
// twice: `stopOnly` holds every ray that passes the stop (other clear apertures ignored, as the paraxial model
// does) and `clipped` the fraction of its energy that a clear aperture stops (the real ghost: `passing`).
// Rays that miss a surface or meet total internal reflection count as clipped.
// Another branch: a strongly aberrated path can bring rays through the iris from far outside the paraxial
// entrance pupil (pupilCentreMm, pupilRadiusMm at the first vertex, e.g. from paraxial_ghosts.h): the share of
// the ghost's energy entering beyond 1.5 pupil radii is outsidePupilFraction (0 when no pupil is given).

#include "flare_family/paraxial_compare.h"
#include "optics/trace.h"

namespace fl::flare_family {

struct TracedGhost {
    ImageMoments stopOnly;   // rays through the stop, other clear apertures ignored
    ImageMoments passing;    // rays through every clear aperture (the ghost as drawn by the ray tracer)
    double clippedFraction = 0.0; // share of the rays through the stop that a clear aperture removes
    double outsidePupilFraction = 0.0; // share of `passing` energy entering outside 1.5 x the given pupil
    long rays = 0;
};

TracedGhost traceGhostMoments(const optics::Lens& lens, const optics::Ghost& ghost,
                              const std::vector<double>& wavelengthsNm, const std::vector<glm::dvec3>& weights,
                              const glm::dvec3& lightDirection, const optics::ApertureShape& aperture = {},
                              int grid = 128, int pilotGrid = 96, glm::dvec2 pupilCentreMm = {0.0, 0.0},
                              double pupilRadiusMm = 0.0);

} // namespace fl::flare_family
