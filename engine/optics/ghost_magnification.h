#pragma once
// How far a ghost's image moves on the sensor when the light's direction turns: the scale of the ghost's
// image of an extended source such as the sun's disc. In the first-order (paraxial) model a ghost's path is a
// ray-transfer matrix from an entrance plane to the sensor, x = A y + B u (height y, angle u in radians), and
// to the stop, s = As y + Bs u. A bundle from direction u fills the stop, so its rays start at
// y = (s - Bs u) / As and land at x = (A / As) s + (B - A Bs / As) u: the stop's image, scaled by A / As and
// shifted by M = B - A Bs / As per radian, whatever the entrance plane. A source of angular radius alpha is
// then imaged by the ghost as its point image convolved with a disc of radius |M| alpha (docs/FLARE.md).

#include "optics/ghosts.h"
#include "optics/lens.h"

namespace fl::optics {

// |M| in mm on the sensor per radian of source direction, for the ghost's path (or the direct path when
// ghost is null), from exact rays a hair off the axis (the paraxial limit, central differences; aspheres
// included). Without a stop surface the paraxial aperture stop is used; a stop imaged at infinity from the
// front (As = 0) gives |B|. 0 when the near-axis rays do not reach the sensor (total internal reflection).
double ghostImageShiftMmPerRad(const Lens& lens, const Ghost* ghost, double wavelengthNm = kDLineNm);

} // namespace fl::optics
