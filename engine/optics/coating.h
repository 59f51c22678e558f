#pragma once
// Interface reflectance for unpolarised light (the mean of s and p):
//  - a bare interface: Fresnel equations;
//  - a single thin layer: the Airy sum R = |(r01 + r12 e^{i delta}) / (1 + r01 r12 e^{i delta})|^2 with
//    delta = (4 pi / lambda) n1 d cos(theta1) (Hecht, Optics, 9.7; docs/FACTS.md, "Single-layer coating");
//  - a multilayer stack: characteristic matrices (Macleod, Thin-Film Optical Filters, ch. 2), one complex
//    2x2 matrix per layer, tilted admittances eta_s = n cos(theta), eta_p = n / cos(theta).
// No absorption anywhere, so T = 1 - R. Total internal reflection gives R = 1.

#include "optics/lens.h"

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

} // namespace fl::optics
