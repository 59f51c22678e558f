#include "bench/stability.h"

#include "bench/bench_files.h"
#include "core/error.h"
#include "flare/flare_lens.h"
#include "optics/lens_io.h"
#include "optics/paraxial.h"
#include "optics/trace.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>

namespace fl::bench {
namespace {

// Every ghost on a 16x16 grid over the full entrance box at the middle wavelength.
void probeLens(const optics::Lens& lens, const glm::dvec3& light, double& tir, double& lost) {
    tir = lost = 0.0;
    if (light.z <= 0.02) return;
    const optics::TraceContext ctx = optics::makeTraceContext(lens, 580.0);
    const double z = flare::entrancePlaneZMm(lens);
    const glm::dvec4 box = flare::fullEntranceBox(lens, z, light);
    const int n = 16;
    long total = 0, tirCount = 0, lostCount = 0;
    optics::TraceOptions options;
    options.throughput = false;
    for (const optics::Ghost& g : optics::enumerateGhosts(lens)) {
        const std::vector<optics::PathStep> path = optics::ghostPath(lens, g);
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const glm::dvec3 p(box.x + (i + 0.5) / n * (box.z - box.x), box.y + (j + 0.5) / n * (box.w - box.y), z);
                const optics::TraceResult r = optics::tracePath(ctx, path, optics::Ray{p, light}, options);
                ++total;
                tirCount += r.status == optics::TraceStatus::TotalInternalReflection ? 1 : 0;
                lostCount += r.passes() ? 0 : 1;
            }
    }
    if (total > 0) tir = double(tirCount) / double(total), lost = double(lostCount) / double(total);
}

} // namespace

StabilityResult runStability(const gpu::Context& ctx, const StabilitySettings& s) {
    if (s.lensPaths.empty()) throwUserError("bench stability: give at least one --lens");
    StabilityResult result;
    result.device = ctx.properties.deviceName;
    {
        const std::time_t now = std::time(nullptr);
        char b[32];
        std::strftime(b, sizeof(b), "%Y-%m-%dT%H:%MZ", std::gmtime(&now));
        result.date = b;
    }
    MethodListOptions mo;
    mo.quick = true;
    mo.maxVertices = std::min<uint64_t>(mo.maxVertices, ctx.properties.limits.maxStorageBufferRange /
                                                            sizeof(gpu::FlareVertex));
    TimingSettings timing;
    timing.warmup = 0;
    timing.frames = 1;
    timing.width = 160, timing.height = 90; // the images are what counts here, not the time
    mo.resolutionDivisor = 1;
    for (const std::string& path : s.lensPaths) {
        const optics::Lens own = optics::readLens(path);
        const std::vector<BenchMethod> all = benchMethods(mo, optics::enumerateGhosts(own).size());
        std::vector<BenchMethod> methods;
        for (const std::string& name : s.methods) {
            const auto it = std::find_if(all.begin(), all.end(), [&](const BenchMethod& m) { return m.name == name; });
            if (it == all.end()) throwUserError("bench stability: unknown method '" + name + "'");
            methods.push_back(*it);
        }
        const double nominal = optics::analyseParaxial(own).fNumber;
        std::vector<std::pair<double, double>> cases; // (sun deg, f-number factor)
        for (double a : s.sunDeg) cases.push_back({a, 1.0});
        for (double f : s.fNumberFactors)
            if (f != 1.0) cases.push_back({s.fNumberSunDeg, f});
        std::map<std::string, double> previous; // method -> L1 at the previous angle (own f-number)
        for (const auto& [deg, factor] : cases) {
            const optics::Lens lens = factor == 1.0 ? own : flare::lensAtFNumber(own, nominal * factor);
            const double sunScale = benchSunScale(lens, s.sunLux, s.ev100, timing.width, timing.height);
            const glm::dvec3 light = lightForSunDeg(deg);
            if (s.log) s.log(own.name + ": sun " + csvNumber(deg) + " deg, f/" + csvNumber(nominal * factor));
            BenchReference ref;
            const bool hasReference = std::abs(deg) < 89.0;
            BenchReferenceSettings rs = s.reference;
            rs.sunXDeg = deg;
            rs.width = s.compareWidth;
            rs.scale = sunScale;
            rs.top = 0;
            if (hasReference) ref = renderBenchReference(lens, rs);
            double tir = 0.0, lost = 0.0;
            probeLens(lens, light, tir, lost);
            BenchScene scene;
            scene.lightDirection = light;
            scene.sunScale = sunScale;
            scene.compareWidth = s.compareWidth;
            scene.aperture = rs.aperture;
            for (const BenchMethod& m : methods) {
                StabilityRow row;
                row.lens = own.name, row.method = m.name, row.sunDeg = deg, row.fNumber = nominal * factor;
                row.hasReference = hasReference;
                row.tirFraction = tir, row.lostFraction = lost;
                try {
                    const MethodRun run = runMethod(ctx, lens, m, scene, timing);
                    row.nonFinite = run.nonFinite, row.nonFiniteWhere = run.nonFiniteWhere;
                    row.folds = run.stats.folds, row.drawn = run.stats.drawn, row.culled = run.stats.culled;
                    row.vertices = run.stats.vertices, row.sprites = run.sprites;
                    row.gpuLostFraction = run.lostFraction;
                    row.wallMs = run.wallMs;
                    const double sum = imageSum(run.image);
                    if (hasReference) {
                        const ImageError e = imageError(run.image, ref.rgba);
                        const double refSum = imageSum(ref.rgba);
                        row.l1 = e.l1, row.relativeRmse = e.relativeRmse;
                        row.energyError = refSum > 0.0 ? sum / refSum - 1.0 : (sum > 0.0 ? 1.0 : 0.0);
                        row.referenceNoiseL1 = ref.noise.l1;
                    } else {
                        row.l1 = row.relativeRmse = row.energyError = sum > 0.0 ? 1.0 : 0.0;
                    }
                } catch (const std::exception& e) {
                    row.failure = e.what();
                    row.l1 = row.relativeRmse = row.energyError = 1.0;
                }
                if (factor == 1.0) {
                    const auto p = previous.find(m.name);
                    row.jump = p != previous.end() && row.l1 > p->second + s.jumpL1 && row.l1 > 2.0 * p->second;
                    previous[m.name] = row.l1;
                }
                if (s.log && (row.nonFinite > 0 || !row.failure.empty() || row.jump))
                    s.log("  " + m.name + ": " + (row.jump ? "error jumps; " : "") +
                          (row.nonFinite ? "NaN/Inf in " + row.nonFiniteWhere + "; " : "") + row.failure);
                result.rows.push_back(row);
            }
        }
    }
    return result;
}

void writeStabilityFiles(const std::filesystem::path& dir, const StabilityResult& r) {
    std::filesystem::create_directories(dir);
    std::string csv = "lens,method,sun_deg,f_number,has_reference,l1,relative_rmse,energy_error,ref_noise_l1,jump,"
                      "non_finite,failed,folds,drawn,culled,vertices,sprites,gpu_lost_fraction,tir_fraction,"
                      "lost_fraction,wall_ms\n";
    nlohmann::json j;
    j["device"] = r.device;
    j["date"] = r.date;
    for (const StabilityRow& w : r.rows) {
        const std::vector<double> v = {w.sunDeg, w.fNumber, double(w.hasReference), w.l1, w.relativeRmse,
                                       w.energyError, w.referenceNoiseL1, double(w.jump), double(w.nonFinite),
                                       double(!w.failure.empty()), double(w.folds), double(w.drawn), double(w.culled),
                                       double(w.vertices), double(w.sprites), w.gpuLostFraction, w.tirFraction,
                                       w.lostFraction, w.wallMs};
        csv += "\"" + w.lens + "\",\"" + w.method + "\"";
        appendCsvNumbers(csv, v);
        csv += "\n";
        j["rows"].push_back({{"lens", w.lens}, {"method", w.method}, {"sun_deg", w.sunDeg}, {"f_number", w.fNumber},
                             {"has_reference", w.hasReference}, {"l1", w.l1}, {"relative_rmse", w.relativeRmse},
                             {"energy_error", w.energyError}, {"ref_noise_l1", w.referenceNoiseL1}, {"jump", w.jump},
                             {"non_finite", w.nonFinite}, {"non_finite_where", w.nonFiniteWhere},
                             {"failure", w.failure}, {"folds", w.folds}, {"drawn", w.drawn}, {"culled", w.culled},
                             {"vertices", w.vertices}, {"sprites", w.sprites},
                             {"gpu_lost_fraction", w.gpuLostFraction}, {"tir_fraction", w.tirFraction},
                             {"lost_fraction", w.lostFraction}, {"wall_ms", w.wallMs}});
    }
    writeTextFile(dir / "stability.csv", csv);
    writeTextFile(dir / "stability.json", j.dump(1) + "\n");
    // Chart data per lens: L1 against the sun angle per method (the lens's own stop, angles with a reference).
    std::map<std::string, std::vector<const StabilityRow*>> lenses;
    for (const StabilityRow& w : r.rows) lenses[w.lens].push_back(&w);
    for (const auto& [lens, rows] : lenses) {
        std::vector<std::string> methods;
        for (const StabilityRow* w : rows)
            if (std::find(methods.begin(), methods.end(), w->method) == methods.end()) methods.push_back(w->method);
        std::string dat = "# title: " + lens + ": whole-flare L1 against sun angle\n";
        for (const std::string& m : methods) {
            dat += "\"" + m + "\" \"sun_deg\" \"l1\"\n";
            for (const StabilityRow* w : rows)
                if (w->method == m && w->hasReference && std::abs(w->fNumber - rows.front()->fNumber) < 1e-9)
                    dat += csvNumber(w->sunDeg) + " " + csvNumber(std::max(w->l1, 1e-6)) + "\n";
            dat += "\n\n";
        }
        writeTextFile(dir / ("stability-" + fileStem(lens) + ".dat"), dat);
    }
}

} // namespace fl::bench
