#include "bench/bench_reference.h"

#include "core/error.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>

namespace fl::bench {
namespace {

optics::ReferenceSettings baseSettings(const BenchReferenceSettings& s) {
    optics::ReferenceSettings r;
    r.sunXDeg = s.sunXDeg, r.sunYDeg = s.sunYDeg;
    r.sunDiameterDeg = 0.0; // the GPU methods trace a point sun
    r.width = s.width;
    r.wavelengths = s.wavelengths;
    r.threads = s.threads;
    r.includeDirect = false;
    r.aperture = s.aperture;
    r.pilotGrid = s.pilotGrid;
    return r;
}

void scaleImage(std::vector<float>& rgba, double scale) {
    for (size_t i = 0; i < rgba.size(); ++i)
        if (i % 4 != 3) rgba[i] = float(rgba[i] * scale);
}

} // namespace

BenchReference renderBenchReference(const optics::Lens& lens, const BenchReferenceSettings& s) {
    if (s.width < 8 || s.width > 4096) throwUserError("--compare-width must be 8..4096");
    if (s.raysPerHalf < 1 || s.minRaysPerGhost < 1 || s.pilotRaysPerGhost < 1)
        throwUserError("reference ray counts must be positive");
    const auto start = std::chrono::steady_clock::now();
    BenchReference out;
    out.ghosts = optics::enumerateGhosts(lens);
    const size_t count = out.ghosts.size();
    if (count == 0) throwUserError(lens.name + ": the lens has no two-reflection ghosts");

    // Pilot: every ghost's power from a few rays.
    optics::ReferenceSettings pilot = baseSettings(s);
    pilot.width = 32;
    pilot.raysPerPath = s.pilotRaysPerGhost;
    pilot.seed = s.seed + 1000003;
    pilot.ghosts = out.ghosts;
    const optics::ReferenceImage pilotImage = optics::renderGhostReference(lens, pilot);
    out.raysTotal += s.pilotRaysPerGhost * long(count);
    std::vector<double> weight(count, 0.0);
    for (size_t i = 0; i < count; ++i) weight[i] = std::pow(std::max(0.0, pilotImage.paths[i].powerMm2), 2.0 / 3.0);
    const double weightSum = std::accumulate(weight.begin(), weight.end(), 0.0);
    std::map<int, std::vector<size_t>> tiers; // tier k: minRaysPerGhost * 2^k rays
    out.raysPerHalf.assign(count, s.minRaysPerGhost);
    for (size_t i = 0; i < count; ++i) {
        const double wanted = weightSum > 0.0 ? double(s.raysPerHalf) * weight[i] / weightSum : 0.0;
        int k = 0;
        while (double(s.minRaysPerGhost) * std::ldexp(1.0, k) < wanted && k < 40) ++k;
        out.raysPerHalf[i] = long(double(s.minRaysPerGhost) * std::ldexp(1.0, k));
        tiers[k].push_back(i);
    }
    std::vector<size_t> order(count);
    std::iota(order.begin(), order.end(), size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        return pilotImage.paths[a].powerMm2 > pilotImage.paths[b].powerMm2;
    });
    for (size_t i = 0; i < order.size() && int(out.top.size()) < s.top; ++i)
        if (pilotImage.paths[order[i]].powerMm2 > 0.0) out.top.push_back(order[i]);

    std::vector<float> halves[2];
    std::vector<std::vector<float>> topHalves[2];
    std::vector<double> power(count, 0.0);
    for (int h = 0; h < 2; ++h) {
        topHalves[h].resize(out.top.size());
        int tierIndex = 0;
        for (const auto& [k, members] : tiers) {
            optics::ReferenceSettings r = baseSettings(s);
            r.raysPerPath = long(double(s.minRaysPerGhost) * std::ldexp(1.0, k));
            r.seed = s.seed + std::uint64_t(h) * 7919 + std::uint64_t(tierIndex++) * 104729;
            for (size_t m : members) r.ghosts.push_back(out.ghosts[m]);
            r.layerPerPath = std::any_of(members.begin(), members.end(), [&](size_t m) {
                return std::find(out.top.begin(), out.top.end(), m) != out.top.end();
            });
            if (s.log)
                s.log("reference half " + std::to_string(h + 1) + ": " + std::to_string(members.size()) +
                      " ghosts x " + std::to_string(r.raysPerPath) + " rays");
            const optics::ReferenceImage image = optics::renderGhostReference(lens, r);
            out.raysTotal += r.raysPerPath * long(members.size());
            if (halves[h].empty()) halves[h].assign(image.ghostsRgba.size(), 0.0f);
            for (size_t p = 0; p < image.ghostsRgba.size(); ++p)
                if (p % 4 != 3) halves[h][p] += image.ghostsRgba[p];
            for (size_t j = 0; j < members.size(); ++j) {
                power[members[j]] += 0.5 * image.paths[j].powerMm2;
                const auto t = std::find(out.top.begin(), out.top.end(), members[j]);
                if (t != out.top.end()) topHalves[h][size_t(t - out.top.begin())] = image.pathRgba[j];
            }
            out.width = image.width, out.height = image.height;
            out.pixelWidthMm = image.pixelWidthMm, out.pixelHeightMm = image.pixelHeightMm;
        }
        for (size_t p = 3; p < halves[h].size(); p += 4) halves[h][p] = 1.0f;
        scaleImage(halves[h], s.scale);
        for (std::vector<float>& t : topHalves[h]) scaleImage(t, s.scale);
    }
    out.powerMm2 = power;
    out.rgba = meanImage(halves[0], halves[1]);
    out.noise = halvesNoise(halves[0], halves[1]);
    for (size_t t = 0; t < out.top.size(); ++t) {
        out.topRgba.push_back(meanImage(topHalves[0][t], topHalves[1][t]));
        out.topNoise.push_back(halvesNoise(topHalves[0][t], topHalves[1][t]));
    }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

} // namespace fl::bench
