#pragma once
// Interface reflectance for unpolarised light (the mean of s and p):
//  - a bare interface: Fresnel equations;
//  - a single thin layer: the Airy sum R = |(r01 + r12 e^{i delta}) / (1 + r01 r12 e^{i delta})|^2 with
//    delta = (4 pi / lambda) n1 d cos(theta1) (Hecht, Optics, 9.7; docs/FACTS.md, "Single-layer coating");
//  - a multilayer stack: characteristic matrices (Macleod, Thin-Film Optical Filters, ch. 2), one complex
//    2x2 matrix per layer, tilted admittances eta_s = n cos(theta), eta_p = n / cos(theta).
// No absorption anywhere, so T = 1 - R. Total internal reflection gives R = 1.

#include "optics/lens.h"

#include <string>

namespace fl::optics {

// cosIncident: cosine of the angle of incidence in medium n0 (0..1].
double fresnelReflectance(double n0, double n2, double cosIncident);

double singleLayerReflectance(double n0, double n1, double thicknessNm, double n2, double cosIncident,
                              double wavelengthNm);
double multilayerReflectance(double n0, const std::vector<CoatingLayer>& layers, double n2, double cosIncident,
                             double wavelengthNm);
// Energy transmittance of the stack computed from the matrices (4 eta0 Re(eta_sub) / |eta0 B + C|^2),
// independent of multilayerReflectance so that R + T = 1 can be tested.
double multilayerTransmittance(double n0, const std::vector<CoatingLayer>& layers, double n2, double cosIncident,
                               double wavelengthNm);

// Quarter-wave thickness for a layer of index n1 at the design wavelength: lambda0 / (4 n1).
inline double quarterWaveThicknessNm(double designWavelengthNm, double n1) { return designWavelengthNm / (4.0 * n1); }

// The layers a coating stands for (single layer resolved to index and thickness, with the lens's global
// thickness offset added), listed from the object side to the image side. Empty for no coating.
std::vector<CoatingLayer> coatingLayers(const Coating& coating, const Medium& before, const Medium& after,
                                        double thicknessOffsetNm);

// Reflectance of surface i's interface for light arriving from the object side (fromImageSide false) or
// from the image side, at the given wavelength and angle of incidence.
double surfaceReflectance(const Lens& lens, int surface, bool fromImageSide, double cosIncident, double wavelengthNm);

// Which coatings a lens is drawn with (--coatings):
//  Auto   each surface keeps the file's coating; an uncoated glass-air surface gets the typical multilayer
//         (Zemax and pbrt files carry no coatings, and bare glass reflects some 4-5 % at every surface:
//         ten to a hundred times the ghosts of the multi-coated lens such a file describes);
//  None   bare surfaces everywhere (Fresnel reflection only);
//  Single every glass-air surface a quarter-wave MgF2 layer at 550 nm (the CSV lenses' kind of coating);
//  Multi  every glass-air surface the typical multilayer stack (typicalMultilayerCoating).
// Cemented (glass-glass) and air-air surfaces are left as the file has them in every policy but None.
enum class CoatingPolicy { Auto, None, Single, Multi };
// "auto", "none", "single", "multi" (and the older "on" = auto, "off" = none); throws UserError otherwise.
CoatingPolicy parseCoatingPolicy(const std::string& text);
const char* coatingPolicyName(CoatingPolicy policy);
void applyCoatingPolicy(Lens& lens, CoatingPolicy policy);

// The typical broadband multilayer anti-reflection coating, the quarter-half-quarter stack (Macleod,
// Thin-Film Optical Filters, 4th ed. 2010, ch. 4): from the air side MgF2 (n1 = 1.38) a quarter wave, a
// high-index layer (ZrO2, 2.05) a half wave, and a medium-index layer of n3 = n1 sqrt(ns) a quarter wave,
// all at 520 nm, ns the glass's index there. At the design wavelength the half wave is an absentee layer
// and the two quarter waves reflect ((n3^2 - ns n1^2) / (n3^2 + ns n1^2))^2 = 0; the half wave flattens R
// across the visible (mean 0.25-0.4 % over 420-680 nm on glasses of index 1.45-2.0, about 1.1-1.4 % at
// 45 degrees). A fixed medium layer (Al2O3, 1.63) would leave high-index glass worse off than one MgF2
// layer; real coaters pick the material (or a mixture) for the glass. `airBefore`: the air is on the object
// side of the surface (layers are listed object side first).
Coating typicalMultilayerCoating(double glassIndex, bool airBefore);
constexpr double kTypicalMultilayerDesignNm = 520.0;

} // namespace fl::optics
