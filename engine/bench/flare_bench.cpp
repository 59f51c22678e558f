#include "bench/flare_bench.h"

#include "core/error.h"
#include "flare/flare_camera.h"
#include "optics/lens_io.h"
#include "scene/exposure.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <numbers>

namespace fl::bench {

glm::dvec3 lightForSunDeg(double deg) {
    const double r = deg * std::numbers::pi / 180.0;
    if (std::abs(deg) < 89.0) return flare::lightFromSunAngles(deg, 0.0);
    return glm::dvec3(-std::sin(r), 0.0, std::cos(r)); // toward the sensor; z <= 0 behind the camera
}

double benchSunScale(const optics::Lens& lens, double sunLux, double ev100, uint32_t width, uint32_t height) {
    const flare::LensCamera camera = flare::lensCamera(lens, width, height);
    return sunLux * double(scene::exposureFromEv100(float(ev100))) * flare::radiancePerIrradiance(camera.workingFNumber);
}

namespace {

std::string isoDate() {
    const std::time_t now = std::time(nullptr);
    char b[32];
    std::strftime(b, sizeof(b), "%Y-%m-%dT%H:%MZ", std::gmtime(&now));
    return b;
}

void compare(const BenchReference& ref, const MethodRun& run, BenchRow& row) {
    row.error = imageError(run.image, ref.rgba);
    const double refSum = imageSum(ref.rgba), sum = imageSum(run.image);
    row.energyError = refSum > 0.0 ? sum / refSum - 1.0 : (sum > 0.0 ? 1.0 : 0.0);
    row.referenceNoise = ref.noise;
    for (size_t t = 0; t < run.topImages.size() && t < ref.top.size(); ++t) {
        GhostError g;
        g.ghost = optics::ghostLabel(ref.ghosts[ref.top[t]]);
        g.rank = int(t) + 1;
        g.referencePowerMm2 = ref.powerMm2[ref.top[t]];
        g.error = imageError(run.topImages[t], ref.topRgba[t]);
        const double rs = imageSum(ref.topRgba[t]), ms = imageSum(run.topImages[t]);
        g.energyError = rs > 0.0 ? ms / rs - 1.0 : (ms > 0.0 ? 1.0 : 0.0);
        g.referenceNoise = ref.topNoise[t];
        row.ghosts.push_back(g);
    }
}

} // namespace

FlareBenchResult runFlareBench(const gpu::Context& ctx, const FlareBenchSettings& s) {
    if (s.lensPaths.empty()) throwUserError("bench flare: give at least one --lens");
    if (s.sunDeg.empty()) throwUserError("bench flare: give at least one --sun-deg angle");
    for (double a : s.sunDeg)
        if (!(std::abs(a) < 89.0)) throwUserError("--sun-deg: " + std::to_string(a) + " is not below 89 degrees");
    FlareBenchResult result;
    result.device = ctx.properties.deviceName;
    result.date = isoDate();
    for (const std::string& path : s.lensPaths) {
        const optics::Lens lens = optics::readLens(path);
        const optics::Lens methodLens = s.methodLensPath.empty() ? lens : optics::readLens(s.methodLensPath);
        // Fixed grids the device cannot hold (one storage-buffer binding of vertices) would be drawn with
        // lowered grids and dropped ghosts: left out rather than charted as the method's error.
        MethodListOptions mo = s.methods;
        mo.maxVertices = std::min<uint64_t>(mo.maxVertices, ctx.properties.limits.maxStorageBufferRange /
                                                                sizeof(gpu::FlareVertex));
        const std::vector<BenchMethod> methods = benchMethods(mo, optics::enumerateGhosts(methodLens).size());
        const double sunScale = benchSunScale(lens, s.sunLux, s.ev100, s.timing.width, s.timing.height);
        for (double deg : s.sunDeg) {
            BenchReferenceSettings rs = s.reference;
            rs.sunXDeg = deg, rs.sunYDeg = 0.0;
            rs.width = s.compareWidth;
            rs.scale = sunScale;
            rs.log = s.log;
            if (s.log) s.log(lens.name + ", sun " + std::to_string(deg) + " deg: reference");
            const BenchReference ref = renderBenchReference(lens, rs);
            ReferenceInfo info{lens.name, deg, ref.width, ref.height, int(ref.ghosts.size()), ref.raysTotal,
                               ref.seconds, ref.noise, sunScale};
            result.references.push_back(info);
            if (s.log)
                s.log("reference: " + std::to_string(ref.raysTotal) + " rays, " + std::to_string(ref.seconds) +
                      " s, noise L1 " + std::to_string(100.0 * ref.noise.l1) + "%");
            BenchScene scene;
            scene.lightDirection = lightForSunDeg(deg);
            scene.sunScale = sunScale;
            scene.compareWidth = ref.width, scene.compareHeight = ref.height;
            scene.topGhosts = ref.top;
            scene.aperture = rs.aperture;
            for (const BenchMethod& m : methods) {
                if (s.log) s.log("  " + m.name);
                BenchRow row;
                row.lens = lens.name, row.method = m.name, row.series = m.series, row.sunDeg = deg;
                row.isDefault = m.isDefault, row.isBaseline = m.isBaseline;
                row.paraxial = m.kind == MethodKind::Paraxial;
                row.grid = row.paraxial ? 0 : m.config.fixedGrid;
                row.cullThreshold = row.paraxial ? m.cullThreshold : m.config.cullThreshold;
                row.resolutionDivisor = m.resolutionDivisor;
                row.targetWidth = std::max(1u, s.timing.width / uint32_t(m.resolutionDivisor));
                row.targetHeight = std::max(1u, s.timing.height / uint32_t(m.resolutionDivisor));
                row.run = runMethod(ctx, methodLens, m, scene, s.timing);
                row.wavelengths = row.run.wavelengths;
                compare(ref, row.run, row);
                row.run.image.clear(), row.run.topImages.clear();
                row.run.stats.ghosts.clear();
                result.rows.push_back(std::move(row));
            }
        }
    }
    return result;
}

} // namespace fl::bench
