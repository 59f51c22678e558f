#include "scene/ibl.h"

#include <cmath>
#include <algorithm>
#include <random>

#include <glm/geometric.hpp>

namespace fl::scene {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Mip {
    uint32_t width, height;
    std::vector<float> rgb;
};

std::vector<Mip> downsampleChain(const EnvironmentMap& env) {
    std::vector<Mip> chain{{env.width, env.height, env.rgb}};
    while (chain.back().width > 4 && chain.back().height > 2) {
        const Mip& src = chain.back();
        Mip dst{src.width / 2, src.height / 2, {}};
        dst.rgb.resize(size_t(dst.width) * dst.height * 3);
        for (uint32_t y = 0; y < dst.height; ++y)
            for (uint32_t x = 0; x < dst.width; ++x)
                for (int c = 0; c < 3; ++c) {
                    float sum = 0.0f;
                    for (uint32_t dy = 0; dy < 2; ++dy)
                        for (uint32_t dx = 0; dx < 2; ++dx)
                            sum += src.rgb[((2 * y + dy) * src.width + 2 * x + dx) * 3 + c];
                    dst.rgb[(y * dst.width + x) * 3 + c] = sum * 0.25f;
                }
        chain.push_back(std::move(dst));
    }
    return chain;
}

glm::vec3 sampleBilinear(const Mip& m, glm::vec3 d) {
    double u = std::atan2(d.x, -d.z) / (2.0 * kPi) + 0.5;
    double v = std::acos(std::clamp<double>(d.y, -1.0, 1.0)) / kPi;
    double fx = u * m.width - 0.5, fy = std::clamp(v * m.height - 0.5, 0.0, double(m.height - 1));
    int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
    double tx = fx - x0, ty = fy - y0;
    auto at = [&](int x, int y) {
        x = ((x % int(m.width)) + int(m.width)) % int(m.width);
        y = std::clamp(y, 0, int(m.height) - 1);
        const float* p = &m.rgb[(size_t(y) * m.width + x) * 3];
        return glm::vec3(p[0], p[1], p[2]);
    };
    glm::vec3 a = at(x0, y0) * float(1 - tx) + at(x0 + 1, y0) * float(tx);
    glm::vec3 b = at(x0, y0 + 1) * float(1 - tx) + at(x0 + 1, y0 + 1) * float(tx);
    return a * float(1 - ty) + b * float(ty);
}

void basis(const glm::vec3& n, glm::vec3& t, glm::vec3& b) {
    glm::vec3 up = std::abs(n.y) < 0.999f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    t = glm::normalize(glm::cross(up, n));
    b = glm::cross(n, t);
}

} // namespace

glm::vec3 equirectDirection(double u, double v) {
    double theta = v * kPi, phi = (u - 0.5) * 2.0 * kPi;
    return glm::vec3(float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)),
                     float(-std::sin(theta) * std::cos(phi)));
}

PrefilteredEnvironment prefilterGgx(const EnvironmentMap& env, uint32_t baseWidth, uint32_t levelCount,
                                    uint32_t samples) {
    std::vector<Mip> chain = downsampleChain(env);
    PrefilteredEnvironment out;
    // A fixed low-discrepancy set of (xi1, xi2): Hammersley points.
    std::vector<std::pair<double, double>> xi(samples);
    for (uint32_t i = 0; i < samples; ++i) {
        uint32_t bits = i;
        bits = (bits << 16u) | (bits >> 16u);
        bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
        bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
        bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
        bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
        xi[i] = {(i + 0.5) / samples, double(bits) * 2.3283064365386963e-10};
    }
    for (uint32_t level = 0; level < levelCount; ++level) {
        PrefilteredLevel L;
        L.width = std::max(4u, baseWidth >> level);
        L.height = std::max(2u, L.width / 2);
        L.roughness = levelCount > 1 ? float(level) / float(levelCount - 1) : 0.0f;
        L.rgba.resize(size_t(L.width) * L.height * 4);
        // Source mip whose texels roughly match this level's footprint (filtered importance sampling).
        uint32_t srcMip = 0;
        while (srcMip + 1 < chain.size() && chain[srcMip + 1].width >= L.width)
            ++srcMip;
        srcMip = std::min<uint32_t>(srcMip + (level > 0 ? 1 : 0), uint32_t(chain.size() - 1));
        const Mip& src = chain[srcMip];
        double alpha = std::max(1e-4, double(L.roughness) * L.roughness);
        for (uint32_t y = 0; y < L.height; ++y)
            for (uint32_t x = 0; x < L.width; ++x) {
                glm::vec3 n = equirectDirection((x + 0.5) / L.width, (y + 0.5) / L.height);
                glm::vec3 color(0.0f);
                if (level == 0) {
                    color = sampleBilinear(src, n);
                } else {
                    glm::vec3 t, b;
                    basis(n, t, b);
                    double weight = 0.0;
                    glm::dvec3 sum(0.0);
                    for (uint32_t i = 0; i < samples; ++i) {
                        // GGX half-vector sampling with N = V = R (split-sum assumption).
                        double phi = 2.0 * kPi * xi[i].first;
                        double cosTheta = std::sqrt((1.0 - xi[i].second) / (1.0 + (alpha * alpha - 1.0) * xi[i].second));
                        double sinTheta = std::sqrt(std::max(0.0, 1.0 - cosTheta * cosTheta));
                        glm::vec3 h = glm::normalize(t * float(sinTheta * std::cos(phi)) +
                                                     b * float(sinTheta * std::sin(phi)) + n * float(cosTheta));
                        glm::vec3 l = 2.0f * glm::dot(n, h) * h - n;
                        double nl = glm::dot(n, l);
                        if (nl <= 0.0)
                            continue;
                        sum += glm::dvec3(sampleBilinear(src, l)) * nl;
                        weight += nl;
                    }
                    color = weight > 0.0 ? glm::vec3(sum / weight) : sampleBilinear(src, n);
                }
                float* p = &L.rgba[(size_t(y) * L.width + x) * 4];
                p[0] = color.r;
                p[1] = color.g;
                p[2] = color.b;
                p[3] = 1.0f;
            }
        out.levels.push_back(std::move(L));
    }
    return out;
}

std::array<glm::vec3, 9> irradianceSh9(const EnvironmentMap& env) {
    std::array<glm::dvec3, 9> L{};
    for (uint32_t y = 0; y < env.height; ++y) {
        double theta = (y + 0.5) / env.height * kPi;
        double dOmega = (2.0 * kPi / env.width) * (kPi / env.height) * std::sin(theta);
        for (uint32_t x = 0; x < env.width; ++x) {
            glm::dvec3 d(equirectDirection((x + 0.5) / env.width, (y + 0.5) / env.height));
            const float* p = &env.rgb[(size_t(y) * env.width + x) * 3];
            glm::dvec3 radiance(p[0], p[1], p[2]);
            double Y[9] = {0.282095,
                           0.488603 * d.y,
                           0.488603 * d.z,
                           0.488603 * d.x,
                           1.092548 * d.x * d.y,
                           1.092548 * d.y * d.z,
                           0.315392 * (3.0 * d.z * d.z - 1.0),
                           1.092548 * d.x * d.z,
                           0.546274 * (d.x * d.x - d.y * d.y)};
            for (int i = 0; i < 9; ++i)
                L[i] += radiance * Y[i] * dOmega;
        }
    }
    // E(n) = sum_l A_l L_lm Y_lm(n), A_0 = pi, A_1 = 2pi/3, A_2 = pi/4; fold Y's constants into k.
    const double A[9] = {kPi, 2 * kPi / 3, 2 * kPi / 3, 2 * kPi / 3, kPi / 4, kPi / 4, kPi / 4, kPi / 4, kPi / 4};
    const double c[9] = {0.282095, 0.488603, 0.488603, 0.488603, 1.092548, 1.092548, 0.315392, 1.092548, 0.546274};
    std::array<glm::vec3, 9> k;
    for (int i = 0; i < 9; ++i)
        k[i] = glm::vec3(L[i] * A[i] * c[i]);
    return k;
}

EnvironmentMap makeSkyEnvironment(const glm::vec3& zenith, const glm::vec3& horizon, uint32_t width) {
    EnvironmentMap env;
    env.width = width;
    env.height = width / 2;
    env.rgb.resize(size_t(env.width) * env.height * 3);
    for (uint32_t y = 0; y < env.height; ++y)
        for (uint32_t x = 0; x < env.width; ++x) {
            glm::vec3 d = equirectDirection((x + 0.5) / env.width, (y + 0.5) / env.height);
            glm::vec3 c = d.y >= 0.0f ? glm::mix(horizon, zenith, std::pow(d.y, 0.5f)) : horizon * 0.25f;
            for (int ch = 0; ch < 3; ++ch)
                env.rgb[(size_t(y) * env.width + x) * 3 + ch] = c[ch];
        }
    return env;
}

EnvironmentMap makeUniformEnvironment(const glm::vec3& radiance, uint32_t width) {
    EnvironmentMap env;
    env.width = width;
    env.height = width / 2;
    env.rgb.resize(size_t(env.width) * env.height * 3);
    for (size_t i = 0; i < env.rgb.size(); ++i)
        env.rgb[i] = radiance[int(i % 3)];
    return env;
}

} // namespace fl::scene
