#include "optics/reference.h"

#include "core/error.h"
#include "optics/spectrum.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>
#include <thread>

namespace fl::optics {
namespace {

constexpr long kChunkRays = 4096;
constexpr double kDegToRad = std::numbers::pi / 180.0;

// SplitMix64 (Steele, Lea, Flood 2014): a small, well-mixed generator; one stream per chunk.
struct Rng {
    std::uint64_t state;
    std::uint64_t next() {
        std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

std::uint64_t chunkSeed(std::uint64_t seed, size_t path, long chunk) {
    Rng r{seed};
    r.state ^= 0xD1B54A32D192ED03ull * (path + 1);
    r.next();
    r.state ^= 0x8CB92BA72F3D8DD7ull * static_cast<std::uint64_t>(chunk + 1);
    return r.next();
}

struct Box {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    double area() const { return std::max(0.0, x1 - x0) * std::max(0.0, y1 - y0); }
};

struct PathJob {
    std::vector<PathStep> steps;
    Box box;
};

struct Splat {
    int pixel;
    float r, g, b;
};

struct ChunkResult {
    std::vector<Splat> splats;
    double sum = 0.0, sumSquares = 0.0;
    long arrived = 0;
};

struct Setup {
    const Lens* lens;
    const ReferenceSettings* settings;
    std::vector<TraceContext> contexts; // one per wavelength bin
    std::vector<glm::dvec3> rgbWeights;
    glm::dvec3 sunCentre, basisU, basisV;
    double cosSunHalfAngle = 1.0;
    double entranceZ = 0.0;
    int width = 0, height = 0;
    double pixelW = 0.0, pixelH = 0.0;
};

glm::dvec3 sampleSunDirection(const Setup& s, Rng& rng) {
    if (s.cosSunHalfAngle >= 1.0) return s.sunCentre;
    const double cosT = 1.0 - rng.uniform() * (1.0 - s.cosSunHalfAngle);
    const double sinT = std::sqrt(std::max(0.0, 1.0 - cosT * cosT));
    const double phi = 2.0 * std::numbers::pi * rng.uniform();
    return glm::normalize(cosT * s.sunCentre + sinT * (std::cos(phi) * s.basisU + std::sin(phi) * s.basisV));
}

// Traces one ray; returns the sensor pixel or -1, and the throughput.
int traceToPixel(const Setup& s, const TraceContext& ctx, const std::vector<PathStep>& steps, const Ray& ray,
                 double& throughput) {
    const TraceResult r = tracePath(ctx, steps, ray);
    if (!r.passes()) return -1;
    const double u = -r.ray.position.x, v = -r.ray.position.y; // photograph orientation
    const double col = (u + 0.5 * s.lens->sensorWidthMm) / s.pixelW;
    const double row = (0.5 * s.lens->sensorHeightMm - v) / s.pixelH;
    if (!(col >= 0.0 && col < s.width && row >= 0.0 && row < s.height)) return -1;
    throughput = r.throughput;
    return static_cast<int>(row) * s.width + static_cast<int>(col);
}

Box pilotBox(const Setup& s, const std::vector<PathStep>& steps, const Box& full) {
    const int g = std::max(4, s.settings->pilotGrid);
    const double cw = (full.x1 - full.x0) / g, ch = (full.y1 - full.y0) / g;
    Box found{INFINITY, INFINITY, -INFINITY, -INFINITY};
    const size_t k = s.contexts.size();
    for (size_t w : {size_t{0}, k / 2, k - 1})
        for (int j = 0; j < g; ++j)
            for (int i = 0; i < g; ++i) {
                const double x = full.x0 + (i + 0.5) * cw, y = full.y0 + (j + 0.5) * ch;
                double t = 0.0;
                if (traceToPixel(s, s.contexts[w], steps, Ray{{x, y, s.entranceZ}, s.sunCentre}, t) < 0) continue;
                found.x0 = std::min(found.x0, x), found.x1 = std::max(found.x1, x);
                found.y0 = std::min(found.y0, y), found.y1 = std::max(found.y1, y);
            }
    if (!(found.x0 <= found.x1)) return Box{};
    // A margin of 1.5 cells and the spread of the sun disk over the depth of the lens.
    const double spread = std::sqrt(std::max(0.0, 1.0 - s.cosSunHalfAngle * s.cosSunHalfAngle)) * 500.0;
    const double mx = 1.5 * cw + spread, my = 1.5 * ch + spread;
    return Box{std::max(full.x0, found.x0 - mx), std::max(full.y0, found.y0 - my), std::min(full.x1, found.x1 + mx),
               std::min(full.y1, found.y1 + my)};
}

ChunkResult runChunk(const Setup& s, const PathJob& job, size_t pathIndex, long chunk) {
    ChunkResult out;
    const ReferenceSettings& cfg = *s.settings;
    const long first = chunk * kChunkRays;
    const long count = std::min(kChunkRays, cfg.raysPerPath - first);
    const double area = job.box.area();
    if (area <= 0.0) return out;
    Rng rng{chunkSeed(cfg.seed, pathIndex, chunk)};
    const int k = static_cast<int>(s.contexts.size());
    // RGB splat scale: K wavelengths share the samples, N samples share the box, per pixel area.
    const double splatScale = static_cast<double>(k) / (static_cast<double>(cfg.raysPerPath) * s.pixelW * s.pixelH);
    for (long i = 0; i < count; ++i) {
        const int w = static_cast<int>((first + i) % k);
        const double x = job.box.x0 + rng.uniform() * (job.box.x1 - job.box.x0);
        const double y = job.box.y0 + rng.uniform() * (job.box.y1 - job.box.y0);
        const glm::dvec3 d = sampleSunDirection(s, rng);
        double throughput = 0.0;
        const int pixel = traceToPixel(s, s.contexts[static_cast<size_t>(w)], job.steps, Ray{{x, y, s.entranceZ}, d}, throughput);
        if (pixel < 0) continue;
        const double sample = area * d.z * throughput; // power of this sample times N
        out.sum += sample;
        out.sumSquares += sample * sample;
        ++out.arrived;
        const glm::dvec3 rgb = s.rgbWeights[static_cast<size_t>(w)] * (sample * splatScale);
        out.splats.push_back({pixel, static_cast<float>(rgb.r), static_cast<float>(rgb.g), static_cast<float>(rgb.b)});
    }
    return out;
}

template <class F> void parallelFor(int threads, size_t count, F&& f) {
    std::atomic<size_t> next{0};
    auto worker = [&] {
        for (size_t i; (i = next.fetch_add(1)) < count;) f(i);
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool) t.join();
}

} // namespace

glm::dvec3 sunLightDirection(double sunXDeg, double sunYDeg) {
    return glm::normalize(glm::dvec3(-std::tan(sunXDeg * kDegToRad), -std::tan(sunYDeg * kDegToRad), 1.0));
}

ReferenceImage renderGhostReference(const Lens& lens, const ReferenceSettings& cfg) {
    if (std::abs(cfg.sunXDeg) >= 89.0 || std::abs(cfg.sunYDeg) >= 89.0) throwUserError("sun angles must be below 89 degrees");
    if (cfg.raysPerPath < 1) throwUserError("the ray count must be at least 1");
    if (cfg.width < 1 || cfg.width > 16384 || cfg.height < 0 || cfg.height > 16384) throwUserError("bad image size");
    if (cfg.wavelengths < 1 || cfg.wavelengths > 1000) throwUserError("wavelength count must be 1..1000");
    if (!(cfg.sunDiameterDeg >= 0.0 && cfg.sunDiameterDeg < 20.0)) throwUserError("sun diameter must be 0..20 degrees");

    Setup s;
    s.lens = &lens;
    s.settings = &cfg;
    const SpectralSamples spectrum =
        spectralSamples(cfg.wavelengths, cfg.weighting, cfg.minWavelengthNm, cfg.maxWavelengthNm);
    for (double l : spectrum.wavelengthsNm) s.contexts.push_back(makeTraceContext(lens, l, cfg.aperture));
    s.rgbWeights = spectrum.rgbWeights;
    s.sunCentre = sunLightDirection(cfg.sunXDeg, cfg.sunYDeg);
    s.basisU = glm::normalize(glm::cross(std::abs(s.sunCentre.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0), s.sunCentre));
    s.basisV = glm::cross(s.sunCentre, s.basisU);
    s.cosSunHalfAngle = std::cos(0.5 * cfg.sunDiameterDeg * kDegToRad);
    s.width = cfg.width;
    s.height = cfg.height > 0 ? cfg.height : std::max(1, static_cast<int>(std::lround(cfg.width * lens.sensorHeightMm / lens.sensorWidthMm)));
    s.pixelW = lens.sensorWidthMm / s.width;
    s.pixelH = lens.sensorHeightMm / s.height;
    const Surface& front = lens.surfaces.front();
    const double frontSag = surfaceSagMm(front, front.semiApertureMm);
    s.entranceZ = std::min(0.0, std::isfinite(frontSag) ? frontSag : -front.semiApertureMm) - 1.0;

    // Everything that can reach the front surface's clear aperture.
    const double shiftX = -s.entranceZ * s.sunCentre.x / s.sunCentre.z, shiftY = -s.entranceZ * s.sunCentre.y / s.sunCentre.z;
    const double half = front.semiApertureMm * 1.02 + 0.01;
    const Box full{-shiftX - half, -shiftY - half, -shiftX + half, -shiftY + half};

    std::vector<PathJob> jobs;
    ReferenceImage image;
    const std::vector<Ghost> ghosts = cfg.ghosts.empty() ? enumerateGhosts(lens) : cfg.ghosts;
    for (const Ghost& g : ghosts) {
        jobs.push_back({ghostPath(lens, g), {}});
        image.paths.push_back(PathEstimate{false, g});
    }
    if (cfg.includeDirect) {
        jobs.push_back({directPath(lens), {}});
        image.paths.push_back(PathEstimate{true, {}});
    }
    const int threads = cfg.threads > 0 ? cfg.threads : std::max(1u, std::thread::hardware_concurrency());
    parallelFor(threads, jobs.size(), [&](size_t p) { jobs[p].box = pilotBox(s, jobs[p].steps, full); });

    const size_t pixels = static_cast<size_t>(s.width) * static_cast<size_t>(s.height);
    std::vector<double> ghostSum(pixels * 3, 0.0), directSum;
    if (cfg.includeDirect) directSum.assign(pixels * 3, 0.0);
    std::vector<std::vector<double>> layers(cfg.layerPerPath ? jobs.size() : 0, std::vector<double>(pixels * 3, 0.0));
    std::vector<double> sums(jobs.size(), 0.0), squares(jobs.size(), 0.0);

    const long chunksPerPath = (cfg.raysPerPath + kChunkRays - 1) / kChunkRays;
    const size_t units = jobs.size() * static_cast<size_t>(chunksPerPath);
    const size_t wave = static_cast<size_t>(threads) * 8;
    std::vector<ChunkResult> results(wave);
    for (size_t start = 0; start < units; start += wave) {
        const size_t n = std::min(wave, units - start);
        parallelFor(threads, n, [&](size_t i) {
            const size_t u = start + i;
            const size_t p = u / static_cast<size_t>(chunksPerPath);
            results[i] = runChunk(s, jobs[p], p, static_cast<long>(u % static_cast<size_t>(chunksPerPath)));
        });
        for (size_t i = 0; i < n; ++i) { // merged in unit order: independent of the thread count
            const size_t p = (start + i) / static_cast<size_t>(chunksPerPath);
            const ChunkResult& r = results[i];
            sums[p] += r.sum, squares[p] += r.sumSquares;
            image.paths[p].raysArrived += r.arrived;
            std::vector<double>& target = image.paths[p].direct ? directSum : ghostSum;
            for (const Splat& sp : r.splats) {
                const size_t o = static_cast<size_t>(sp.pixel) * 3;
                target[o] += sp.r, target[o + 1] += sp.g, target[o + 2] += sp.b;
                if (!layers.empty()) layers[p][o] += sp.r, layers[p][o + 1] += sp.g, layers[p][o + 2] += sp.b;
            }
        }
        if (cfg.progress) cfg.progress(static_cast<double>(start + n) / static_cast<double>(units));
    }

    const double n = static_cast<double>(cfg.raysPerPath);
    for (size_t p = 0; p < jobs.size(); ++p) {
        PathEstimate& e = image.paths[p];
        e.rays = cfg.raysPerPath;
        e.sampledAreaMm2 = jobs[p].box.area();
        e.powerMm2 = sums[p] / n;
        const double variance = std::max(0.0, squares[p] / n - e.powerMm2 * e.powerMm2);
        e.standardErrorMm2 = n > 1.0 ? std::sqrt(variance / (n - 1.0)) : 0.0;
    }
    auto toRgba = [&](const std::vector<double>& rgb) {
        std::vector<float> out(pixels * 4, 1.0f);
        for (size_t i = 0; i < pixels; ++i)
            for (size_t c = 0; c < 3; ++c) out[i * 4 + c] = static_cast<float>(rgb[i * 3 + c]);
        return out;
    };
    image.width = s.width, image.height = s.height;
    image.pixelWidthMm = s.pixelW, image.pixelHeightMm = s.pixelH;
    image.entrancePlaneZMm = s.entranceZ;
    image.ghostsRgba = toRgba(ghostSum);
    if (cfg.includeDirect) image.directRgba = toRgba(directSum);
    for (const std::vector<double>& l : layers) image.pathRgba.push_back(toRgba(l));
    return image;
}

} // namespace fl::optics
