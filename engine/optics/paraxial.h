#pragma once
// Paraxial (first-order) analysis by y-nu ray transfer at the d line (or any wavelength).
// Conventions: distances in mm along z (toward the sensor); positions of planes are given relative to a
// vertex: *FromFirstVertexMm relative to the first surface, *FromLastVertexMm relative to the last.
// Paraxial ray: height y and reduced angle nu = n u; refraction nu' = nu - y (n' - n) c;
// transfer y' = y + t nu' / n'.

#include "optics/lens.h"

namespace fl::optics {

struct RayTransfer {
    double a = 1.0, b = 0.0, c = 0.0, d = 1.0; // [y; nu] out = [a b; c d] [y; nu] in
};

struct ParaxialResult {
    double eflMm = 0.0;             // effective focal length (image side)
    double bflMm = 0.0;             // back focal length: last vertex to the paraxial focus for infinity
    double ffdMm = 0.0;             // front focal distance: first vertex to the front focus (negative = in front)
    double frontPrincipalFromFirstVertexMm = 0.0;
    double rearPrincipalFromLastVertexMm = 0.0;
    double entrancePupilFromFirstVertexMm = 0.0;
    double entrancePupilDiameterMm = 0.0;
    double exitPupilFromLastVertexMm = 0.0;
    double exitPupilDiameterMm = 0.0;
    double fNumber = 0.0;             // EFL / entrance pupil diameter (object at infinity)
    double workingFNumber = 0.0;      // 1 / (2 n' |u'|) of the paraxial marginal ray at the sensor
    double fieldOfViewDiagonalDeg = 0.0; // 2 atan(half diagonal / EFL): the paraxial (rectilinear) field
    double totalTrackMm = 0.0;        // first vertex to last vertex
};

// The longest EFL a lens may have, in units of its size (the larger of its length and its largest clear
// semi-aperture): telephotos reach a few times their length; beyond 10^4 the lens is taken as afocal.
inline constexpr double kMaxFocalLengthPerSize = 1e4;

// Curvature seen by paraxial rays: the base curvature plus twice the r^2 coefficient of the polynomial
// (even asphere a1; extended asphere A1 / R^2; odd asphere A2 / R^2). An odd asphere's rho^1 term
// (A1 rho, a cone) has no paraxial equivalent: its slope A1 / R does not vanish on the axis, so it bends
// every ray by about the same angle (an axicon) and has no focal power. The paraxial analysis leaves it
// out (hasAxiconTerm says when it is there; `lens info` warns); the exact tracer includes it.
double paraxialCurvature(const Surface& s);
bool hasAxiconTerm(const Surface& s);

// The surface that limits an axial beam: the stop if there is one, else the tightest clear aperture.
int apertureStopIndex(const Lens& lens, double wavelengthNm = kDLineNm);

// Matrix of surfaces [first, last] inclusive (refraction at each, transfer after each but the last).
RayTransfer systemMatrix(const Lens& lens, int first, int last, double wavelengthNm = kDLineNm);
// Throws UserError when the lens has no power or is nearly afocal (see kMaxFocalLengthPerSize).
ParaxialResult analyseParaxial(const Lens& lens, double wavelengthNm = kDLineNm);

} // namespace fl::optics
