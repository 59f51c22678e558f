#pragma once
// Paraxial ghosts (Lee and Eisemann, "Practical Real-Time Lens-Flare Rendering", EGSR 2013), no Vulkan:
// per ghost and wavelength, the 2x2 ray transfer (y, u = dy/dz) along the ghost's path (optics::ghostPath)
// from the first vertex to the sensor (A_g, B_g) and to each crossing of the stop (A_s, B_s). A collimated
// beam of slope t fills the stop (|A_s y + B_s t| <= r_stop), so on the sensor the ghost is the stop's image
//   y = (A_g / A_s) * stop point + (B_g - A_g B_s / A_s) t,
// i.e. a copy of the aperture scaled by A_g / A_s (signed: negative = point-mirrored), centred at a fixed
// multiple of the direct image (B_d - A_d B_sd / A_sd) t: every ghost lies on the line through the image
// centre and the light. Its irradiance ratio (sensor irradiance / irradiance at the lens) is
//   g = R_a R_b prod T_i / A_g^2      (energy of the beam over the stop's image area),
// with coating reflectances R and transmittances T = 1 - R at normal incidence per wavelength. With three
// stop crossings (b < stop < a) the most restrictive crossing (largest |A_s|) bounds the beam.
// Formulas in the slope form are direction-independent: refraction n2 u2 = n1 u1 - y c (n2 - n1),
// reflection u2 = -u1 - 2 c y, transfer y2 = y1 + u dz (dz < 0 going back).
// The aperture that bounds the beam is the ghost path's own aperture stop: among every clear aperture on the
// path and every crossing of the iris, the one with the largest |A_i| / semi-aperture_i (the textbook rule
// for a system's aperture stop). Usually the iris: then the ghost is the iris's image (its blades); when a
// lens rim limits the beam (a ghost whose path images the iris larger than the front element) the ghost is a
// disc, the image of that rim, centred by the same formula with that rim's (A_i, B_i).

#include "optics/ghosts.h"
#include "optics/lens.h"

#include <glm/glm.hpp>

#include <vector>

namespace fl::flare_family {

struct ParaxialGhost {
    optics::Ghost ghost;
    std::vector<double> centerRatio;   // per wavelength: ghost centre / direct image position
    std::vector<double> scale;         // per wavelength: the sprite's radius over the iris radius (signed:
                                       // negative = point-mirrored); sensor mm per iris mm when stopLimited
    std::vector<double> pupilRadiusMm;       // per wavelength: the ghost's entrance pupil at the first vertex
    std::vector<double> pupilShiftPerSlopeMm; // per wavelength: its centre per unit slope t of the light
    std::vector<bool> stopLimited;     // per wavelength: the iris bounds the beam (else a lens rim: a disc)
    std::vector<double> ratio;         // per wavelength: irradiance ratio g inside the ghost
    std::vector<double> maxRelativeHeight; // per wavelength: on axis, the next most restrictive aperture's
                                           // |y| / semi-aperture for the marginal beam (<= 1; near 1: vignetted
                                           // as soon as the light leaves the axis)
    std::vector<double> marginalIncidenceRad; // per wavelength: on axis, the marginal ray's largest paraxial
                                              // angle of incidence |u + y c| over the path: the model's own
                                              // measure of how paraxial the ghost is (aberrations grow as its
                                              // square)
    bool valid = false;                // false: the stop is imaged to a point or at infinity (A_s ~ 0)
    glm::dvec3 peakRgb{0.0};           // sum_k weight_k g_k (an upper bound of the ghost's peak)
};

struct ParaxialGhostSet {
    std::vector<double> wavelengthsNm;
    std::vector<glm::dvec3> weights;   // optics::spectralRgbWeights
    double stopRadiusMm = 0.0;
    double directImagePerSlopeMm = 0.0; // sensor mm per unit tan(angle) at the d line (about -EFL)
    std::vector<ParaxialGhost> ghosts;
};

// wavelengths: as flare::chooseWavelengthCount (0: automatic). ghosts empty: all of the lens.
ParaxialGhostSet paraxialGhosts(const optics::Lens& lens, int wavelengths,
                                const std::vector<optics::Ghost>& ghosts = {});

} // namespace fl::flare_family
