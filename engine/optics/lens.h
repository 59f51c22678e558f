#pragma once
// The lens model: an ordered list of surfaces from the object side to the sensor. Each surface's vertex
// lies thicknessMm behind the previous one on the optical axis (z toward the sensor, first vertex z = 0).
// The object and the image are not surfaces: the object is at infinity in air, the sensor is a plane at
// sensorGapMm() behind the last vertex (by default the paraxial focus for infinity, see paraxial.h).

#include "optics/glass.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace fl::optics {

enum class SurfaceKind {
    Spherical, // radiusMm != 0
    Flat,      // plane, no power
    Asphere,   // even asphere: base curvature, conic, coefficients of r^2 .. r^16
    Stop,      // the aperture stop: a flat opening, does not refract or reflect
    // Extended aspheres (Zemax OpticStudio "Extended Asphere" XASPHERE and "Extended Odd Asphere"
    // XOSPHERE): base curvature, conic and N terms A_i of the normalised radius rho = r / R:
    ExtendedAsphere, // sum A_i rho^(2i), i = 1..N (even powers only)
    OddAsphere,      // sum A_i rho^i, i = 1..N (every power: rho^1 is a cone, an axicon at the vertex)
};

enum class CoatingKind { None, SingleLayer, Multilayer };

struct CoatingLayer {
    double index = 1.38;
    double thicknessNm = 0.0;
    bool operator==(const CoatingLayer&) const = default;
};

// Coating of the interface. Layers are listed from the object side to the image side of the surface.
struct Coating {
    CoatingKind kind = CoatingKind::None;
    // Single layer: a quarter wave at designWavelengthNm unless thicknessNm > 0. layerIndex 0 means the
    // ideal index sqrt(n0 n2) of the two media at the design wavelength.
    double designWavelengthNm = 550.0;
    double layerIndex = 1.38;
    double thicknessNm = 0.0; // 0 = quarter wave: designWavelengthNm / (4 n1)
    std::vector<CoatingLayer> layers; // multilayer stack
    bool operator==(const Coating&) const = default;
};

constexpr int kAsphereTerms = 8; // coefficients of r^2, r^4, ..., r^16
// Terms of an extended asphere: the GPU surface holds this many (FL_SURFACE_MAX_TERMS in flare_shared.h).
constexpr int kMaxExtendedTerms = 32;

struct Surface {
    SurfaceKind kind = SurfaceKind::Spherical;
    double radiusMm = 0.0;     // signed radius of curvature; + = centre toward the sensor; 0 for flat/stop
                               // and for an asphere on a flat base
    double conic = 0.0;        // aspheres only
    std::array<double, kAsphereTerms> asphereCoefficients{}; // asphere only: r^2, r^4, ... r^16 (mm^(1-2i))
    double normRadiusMm = 0.0; // extended aspheres: normalisation radius R of rho = r / R
    std::vector<double> extendedTermsMm; // extended aspheres: A_1 .. A_N (mm, rho is dimensionless)
    double thicknessMm = 0.0;  // axial distance to the next vertex (last surface: the prescription's gap)
    Medium mediumAfter;        // medium between this surface and the next
    double semiApertureMm = 0.0; // clear semi-aperture (the stop's opening radius for the stop)
    Coating coating;
    bool operator==(const Surface&) const = default;

    double curvature() const { return radiusMm == 0.0 ? 0.0 : 1.0 / radiusMm; }
    bool isStop() const { return kind == SurfaceKind::Stop; }
    bool isExtended() const { return kind == SurfaceKind::ExtendedAsphere || kind == SurfaceKind::OddAsphere; }
    // Any polynomial departure from the base conic (even, extended or odd asphere).
    bool isAspheric() const { return kind == SurfaceKind::Asphere || isExtended(); }
};

struct Lens {
    std::string name;
    std::string source;            // patent or file it came from
    std::vector<std::string> notes; // provenance and remarks, one line each
    double nominalFocalLengthMm = 0.0; // 0 = not given
    double nominalFNumber = 0.0;       // 0 = not given
    double sensorWidthMm = 36.0;
    double sensorHeightMm = 24.0;
    std::optional<double> sensorDistanceMm; // explicit gap last vertex -> sensor; empty = paraxial focus
    double coatingThicknessOffsetNm = 0.0;  // added to every coating layer thickness (a global control)
    std::vector<Surface> surfaces;
    bool operator==(const Lens&) const = default;

    // Index of the aperture stop in surfaces, or -1.
    int stopIndex() const;
    // Surfaces that refract (and can reflect a ghost): all but the stop.
    int refractingSurfaceCount() const;
    // True when any medium carries an Abbe number (the GPU can use one wavelength otherwise).
    bool hasDispersionData() const;
    // Medium in front of surface i (air in front of the first).
    const Medium& mediumBefore(int i) const;
    // z of each vertex, first = 0.
    std::vector<double> vertexZMm() const;
    // Gap from the last vertex to the sensor: sensorDistanceMm if given, else the paraxial back focus.
    double sensorGapMm() const;
};

// Checks the physical sanity of a lens (positive thicknesses where needed, apertures, one stop at most,
// indices >= 1): throws UserError prefixed with `where`.
void validateLens(const Lens& lens, const std::string& where);

// Sag of a surface at radial distance r >= 0 (mm); NaN outside the domain of a conic.
double surfaceSagMm(const Surface& s, double rMm);
// d sag / d r at r >= 0 (dimensionless); infinite where the conic's root vanishes. An odd asphere's rho^1
// term gives the slope A_1 / R at r = 0 (the cone's), taken as the limit r -> 0+.
double surfaceSagSlope(const Surface& s, double rMm);
// Human name of a surface kind ("even asphere", "extended odd asphere", ...).
const char* surfaceKindLabel(SurfaceKind kind);

} // namespace fl::optics
