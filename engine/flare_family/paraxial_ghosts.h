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

#include "optics/ghosts.h"
#include "optics/lens.h"

#include <glm/glm.hpp>

#include <vector>

namespace fl::flare_family {

struct ParaxialGhost {
    optics::Ghost ghost;
    std::vector<double> centerRatio;   // per wavelength: ghost centre / direct image position
    std::vector<double> scale;         // per wavelength: sensor mm per stop mm (signed)
    std::vector<double> ratio;         // per wavelength: irradiance ratio g inside the ghost
    std::vector<double> maxRelativeHeight; // per wavelength: on axis, largest |y| / semi-aperture of the
                                           // marginal beam over the path's surfaces but the stop (> 1: clipped)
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
