#pragma once
// Spectral to colour: the per-wavelength weights the ghost reference (and the GPU ghosts)
// use to turn a few traced wavelengths into RGB.

#include "core/colorimetry.h"

#include <glm/glm.hpp>

#include <vector>

namespace fl::optics {

using fl::cieXyzAt; // the CIE tables live in core/colorimetry.h
inline glm::dvec3 linearRec709FromXyz(const glm::dvec3& xyz) { return fl::rec709FromXyz(xyz); }

// Centres of `count` equal bins over [minNm, maxNm].
std::vector<double> wavelengthBinsNm(int count, double minNm = 380.0, double maxNm = 780.0);
// RGB weight of each wavelength of the set: linear Rec.709 of its colour-matching values, scaled per
// channel so that the weights sum to (1, 1, 1). A spectrally flat (equal-energy) light of irradiance E seen
// through a grey transmission t therefore gives RGB (t E, t E, t E): white balanced to illuminant E.
// Weights of deep-blue or deep-red wavelengths can have negative channels (outside the Rec.709 gamut).
std::vector<glm::dvec3> spectralRgbWeights(const std::vector<double>& wavelengthsNm);

// A K-sample quadrature of the visible spectrum for tracing a few wavelengths: [minNm, maxNm] cut into
// `count` intervals holding equal shares of the colour mass (|R| + |G| + |B| of linear Rec.709, each channel
// normalised: with three samples about one channel each); each is traced at the centroid of its mass and
// weighted by the integral of linear Rec.709 over the whole interval, the weights scaled per channel to sum
// to (1, 1, 1) (white balanced to illuminant E, as spectralRgbWeights). Unlike point weights at equal bin
// centres, every part of the spectrum counts in the channel it belongs to, so a coloured reflectance (a
// coating) keeps more of its colour and energy with few samples. Many samples converge to the integral.
//
// The weights, for the same samples: Intervals, each interval's integral (the interval's throughput taken as
// constant, its sample's); Quadratic, the integral of the piecewise-quadratic interpolant through the samples
// (each wavelength between samples takes the Lagrange basis of its three nearest: with three samples one
// parabola over the spectrum; two samples, a line). Quadratic integrates smooth spectra far better, such as
// a ghost's throughput through single-layer coatings (Spectrum.QuadraticWeightsIntegrateCoatedGhosts), but
// its weights can be negative in a channel where the intervals' are not (the middle sample's red), and a
// spectrum with a dip in the middle (a multilayer's) can come out below zero in that channel. Which the GPU
// ghosts use: flare::chooseSpectralWeighting.
enum class SpectralWeighting { Intervals, Quadratic };
struct SpectralSamples {
    std::vector<double> wavelengthsNm;
    std::vector<glm::dvec3> rgbWeights;
};
SpectralSamples spectralSamples(int count, SpectralWeighting weighting = SpectralWeighting::Intervals,
                                double minNm = 380.0, double maxNm = 780.0);

} // namespace fl::optics
