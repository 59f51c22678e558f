#include "scene/dfg.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace fl::scene {
namespace {

constexpr double kPi = 3.14159265358979323846;

double radicalInverse(uint32_t bits) {
    bits = (bits << 16u) | (bits >> 16u);
    bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
    bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
    bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
    bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
    return double(bits) * 2.3283064365386963e-10;
}

// Smith Lambda for GGX (Heitz 2014, eq. 72), mu = cosine to the normal.
double smithLambda(double mu, double alpha) {
    double tan2 = (1.0 - mu * mu) / (mu * mu);
    return 0.5 * (std::sqrt(1.0 + alpha * alpha * tan2) - 1.0);
}

} // namespace

DfgValue integrateDfg(double nDotV, double roughness, int sampleCount) {
    // Visible-normal sampling (Heitz 2018, "Sampling the GGX Distribution of Visible Normals"): the
    // estimate of f * NoL / pdf is F * G2 / G1(V) = F * (1 + Lv) / (1 + Lv + Ll) <= F, so each sample
    // is bounded and the sum never exceeds the true albedo by more than rounding.
    nDotV = std::clamp(nDotV, 1e-4, 1.0);
    const double alpha = roughness * roughness;
    const double vx = std::sqrt(1.0 - nDotV * nDotV), vz = nDotV; // view in the tangent frame, N = +Z
    // Stretched view and its orthonormal basis.
    double shx = alpha * vx, shz = vz;
    double len = std::sqrt(shx * shx + shz * shz);
    shx /= len, shz /= len;
    // T1 = (-Vh.y, Vh.x, 0) / |.| = (0, 1, 0) as Vh.y = 0 (or (1, 0, 0) when Vh is the normal).
    const bool atNormal = shx == 0.0;
    const double lambdaV = smithLambda(nDotV, alpha);
    double a = 0.0, b = 0.0;
    for (int s = 0; s < sampleCount; ++s) {
        double u1 = (s + 0.5) / sampleCount, u2 = radicalInverse(uint32_t(s));
        double r = std::sqrt(u1), phi = 2.0 * kPi * u2;
        double t1 = r * std::cos(phi), t2 = r * std::sin(phi);
        double sh = 0.5 * (1.0 + shz);
        t2 = (1.0 - sh) * std::sqrt(std::max(0.0, 1.0 - t1 * t1)) + sh * t2;
        double tn = std::sqrt(std::max(0.0, 1.0 - t1 * t1 - t2 * t2));
        // Nh = t1 T1 + t2 T2 + tn Vh, with T2 = Vh x T1.
        double nx, ny, nz;
        if (atNormal) {
            nx = t1, ny = t2, nz = tn;
        } else {
            // T1 = (0,1,0), T2 = Vh x T1 = (-shz, 0, shx)
            nx = -t2 * shz + tn * shx, ny = t1, nz = t2 * shx + tn * shz;
        }
        // Unstretch.
        double hx = alpha * nx, hy = alpha * ny, hz = std::max(0.0, nz);
        double hl = std::sqrt(hx * hx + hy * hy + hz * hz);
        if (hl == 0.0) continue;
        hx /= hl, hz /= hl;
        double vDotH = vx * hx + vz * hz;
        double lz = 2.0 * vDotH * hz - vz;
        if (lz <= 0.0 || vDotH <= 0.0) continue;
        double weight = (1.0 + lambdaV) / (1.0 + lambdaV + smithLambda(lz, alpha));
        double fc = std::pow(1.0 - vDotH, 5.0);
        a += (1.0 - fc) * weight;
        b += fc * weight;
    }
    return {a / sampleCount, b / sampleCount};
}

double ggxDirectionalAlbedo(double nDotV, double roughness, int sampleCount) {
    DfgValue v = integrateDfg(nDotV, roughness, sampleCount);
    return v.scale + v.bias;
}

DfgLut generateDfgLut(int size, int sampleCount) {
    DfgLut lut;
    lut.size = size;
    lut.texels.resize(size_t(size) * size);
    for (int j = 0; j < size; ++j) {
        double roughness = (j + 0.5) / size;
        double average = 0.0;
        for (int i = 0; i < size; ++i) {
            double mu = (i + 0.5) / size;
            DfgValue v = integrateDfg(mu, roughness, sampleCount);
            DfgTexel& t = lut.texels[size_t(j) * size + i];
            t.scale = float(v.scale);
            t.bias = float(v.bias);
            t.albedo = float(v.scale + v.bias);
            average += 2.0 * (v.scale + v.bias) * mu / size; // midpoint rule
        }
        for (int i = 0; i < size; ++i) lut.texels[size_t(j) * size + i].average = float(average);
    }
    return lut;
}

} // namespace fl::scene
