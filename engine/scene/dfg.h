#pragma once
// Split-sum DFG lookup table (Karis 2013, "Real Shading in Unreal Engine 4"; Filament's documentation,
// section 5.3.4) for the glTF BRDF: GGX with alpha = roughness^2, height-correlated Smith visibility
// (Heitz 2014), Schlick Fresnel with f90 = 1. For f0 the specular IBL weight is f0 * A + B:
//   A = integral of (1 - Fc) * f_ss(F=1) * cos, B = integral of Fc * f_ss(F=1) * cos, Fc = (1 - VoH)^5.
// A + B is the single-scatter directional albedo E(mu) for F = 1; multiscatter energy compensation
// (Fdez-Aguera 2019, Filament) scales the specular by 1 + f0 * (1 / (A + B) - 1).

#include <vector>

namespace fl::scene {

struct DfgTexel {
    float scale;   // A
    float bias;    // B
    float albedo;  // E = A + B, single-scatter directional albedo at F = 1
    float average; // E_avg(roughness) = 2 * integral of E(mu) mu dmu (Kulla-Conty), same for the row
};
static_assert(sizeof(DfgTexel) == 16, "RGBA32F texel");

// Texel (i, j) of a size x size table is at NdotV = (i + 0.5) / size, roughness = (j + 0.5) / size:
// sample a linear-filtered, clamped RGBA32F texture at uv = (NdotV, roughness).
struct DfgLut {
    int size = 0;
    std::vector<DfgTexel> texels; // [j * size + i]
};

// Importance-sampled integrals (Hammersley points, GGX distribution sampling).
struct DfgValue {
    double scale, bias;
};
DfgValue integrateDfg(double nDotV, double roughness, int sampleCount);
// Single-scatter GGX directional albedo at F = 1, for the furnace test: equals scale + bias.
double ggxDirectionalAlbedo(double nDotV, double roughness, int sampleCount = 1024);

DfgLut generateDfgLut(int size = 64, int sampleCount = 512);

} // namespace fl::scene
