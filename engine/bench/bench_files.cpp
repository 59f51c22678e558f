#include "bench/bench_files.h"

#include "capture/atomic_file.h"
#include "core/error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

namespace fl::bench {

std::vector<bool> paretoFront(const std::vector<double>& t, const std::vector<double>& e) {
    std::vector<bool> front(t.size(), true);
    for (size_t i = 0; i < t.size(); ++i)
        for (size_t j = 0; j < t.size() && front[i]; ++j)
            if (j != i && t[j] <= t[i] && e[j] <= e[i] && (t[j] < t[i] || e[j] < e[i])) front[i] = false;
    return front;
}

std::string fileStem(const std::string& text) {
    std::string out;
    for (char c : text) {
        const bool ok = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.';
        if (c >= 'A' && c <= 'Z') out += char(c - 'A' + 'a');
        else if (ok) out += c;
        else if (!out.empty() && out.back() != '-') out += '-';
    }
    while (!out.empty() && out.back() == '-') out.pop_back();
    return out.empty() ? "x" : out;
}

void writeTextFile(const std::filesystem::path& path, const std::string& text) {
    writeAtomically(path, [&](const std::string& temp) {
        std::ofstream out(temp, std::ios::binary);
        if (!out) throwUserError(temp, 0, "cannot write");
        out << text;
        if (!out.flush()) throwUserError(temp, 0, "write failed");
    });
}

std::string csvNumber(double v) {
    char b[40];
    std::snprintf(b, sizeof(b), "%.6g", std::isfinite(v) ? v : -1.0); // never NaN in a file (checked below)
    return b;
}

void appendCsvNumbers(std::string& line, const std::vector<double>& values) {
    for (double v : values) {
        line += ','; // appended apart: GCC 12 warns (-Wrestrict, a false positive) on "," + std::string
        line += csvNumber(v);
    }
}

namespace {

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

double passMs(const MethodRun& run, const std::string& name) {
    for (const PassTime& p : run.passes)
        if (p.name == name) return p.milliseconds;
    return 0.0;
}

// The plan's passes: the pilot round, the estimating round's trace, the plan pass over it and the allocation.
double planMs(const MethodRun& run) {
    return passMs(run, "flare.pilot") + passMs(run, "flare.coarse") + passMs(run, "flare.estimate") +
           passMs(run, "flare.alloc");
}

// The numbers of a row, in header order.
const char* kHeader =
    "lens,sun_deg,method,series,is_default,is_baseline,paraxial,grid,wavelengths,cull_threshold,"
    "resolution_divisor,target_width,target_height,frames,gpu_coarse_ms,gpu_pilot_ms,gpu_trace_ms,gpu_area_ms,"
    "gpu_raster_ms,"
    "gpu_sprites_ms,gpu_total_ms,cpu_record_ms,wall_frame_ms,l1,rmse,relative_rmse,energy_error,ref_noise_l1,"
    "ref_noise_rmse,ref_noise_relative_rmse,pareto,drawn,culled,lowered,folds,vertices,sprites,non_finite";

std::vector<double> rowNumbers(const BenchRow& r, bool pareto) {
    const MethodRun& m = r.run;
    return {r.sunDeg, double(r.isDefault), double(r.isBaseline), double(r.paraxial), double(r.grid),
            double(r.wavelengths), r.cullThreshold, double(r.resolutionDivisor), double(r.targetWidth),
            double(r.targetHeight), double(m.frames), planMs(m),
            passMs(m, "flare.pilot"), passMs(m, "flare.trace"), passMs(m, "flare.area"),
            passMs(m, "flare.raster") + passMs(m, "flare.splat") + passMs(m, "flare.resolve"),
            passMs(m, "screen flares"), m.gpuMs, m.cpuRecordMs,
            m.wallMeanMs, r.error.l1, r.error.rmse, r.error.relativeRmse, r.energyError, r.referenceNoise.l1,
            r.referenceNoise.rmse, r.referenceNoise.relativeRmse, double(pareto), double(m.stats.drawn),
            double(m.stats.culled), double(m.stats.lowered), double(m.stats.folds), double(m.stats.vertices),
            double(m.sprites), double(m.nonFinite)};
}

std::string csvRow(const BenchRow& r, bool pareto) {
    const std::vector<double> v = rowNumbers(r, pareto);
    std::string line = quoted(r.lens) + "," + csvNumber(v[0]) + "," + quoted(r.method) + "," + quoted(r.series);
    appendCsvNumbers(line, std::vector<double>(v.begin() + 1, v.end()));
    return line + "\n";
}

void checkFinite(const BenchRow& r) {
    for (double v : rowNumbers(r, false))
        if (!std::isfinite(v))
            throw std::runtime_error("bench flare: a non-finite figure in row " + r.lens + " " + r.method +
                                     " (a bug: please report it)");
}

} // namespace

void writeFlareBenchFiles(const std::filesystem::path& dir, const FlareBenchResult& result) {
    std::filesystem::create_directories(dir);
    for (const BenchRow& r : result.rows) checkFinite(r);
    // Pareto front per lens and sun angle, on (wall ms, total L1): the wall time is what lavapipe costs.
    std::map<std::pair<std::string, double>, std::vector<size_t>> cases;
    for (size_t i = 0; i < result.rows.size(); ++i) cases[{result.rows[i].lens, result.rows[i].sunDeg}].push_back(i);
    std::vector<bool> pareto(result.rows.size(), false);
    for (const auto& [key, rows] : cases) {
        std::vector<double> t, e;
        for (size_t i : rows) t.push_back(result.rows[i].run.wallMeanMs), e.push_back(result.rows[i].error.l1);
        const std::vector<bool> f = paretoFront(t, e);
        for (size_t k = 0; k < rows.size(); ++k) pareto[rows[k]] = f[k];
    }

    std::string csv = std::string(kHeader) + "\n";
    for (size_t i = 0; i < result.rows.size(); ++i) csv += csvRow(result.rows[i], pareto[i]);
    writeTextFile(dir / "results.csv", csv);

    std::string ghosts = "lens,sun_deg,method,rank,ghost,reference_power_mm2,energy_error,l1,rmse,relative_rmse,"
                         "ref_noise_l1,ref_noise_rmse\n";
    for (const BenchRow& r : result.rows)
        for (const GhostError& g : r.ghosts) {
            ghosts += quoted(r.lens) + "," + csvNumber(r.sunDeg) + "," + quoted(r.method) + "," + csvNumber(g.rank) +
                      "," + quoted(g.ghost);
            appendCsvNumbers(ghosts, {g.referencePowerMm2, g.energyError, g.error.l1, g.error.rmse,
                                      g.error.relativeRmse, g.referenceNoise.l1, g.referenceNoise.rmse});
            ghosts += "\n";
        }
    writeTextFile(dir / "ghosts.csv", ghosts);

    std::string refs = "lens,sun_deg,width,height,ghosts,rays,seconds,noise_l1,noise_rmse,noise_relative_rmse,sun_scale\n";
    for (const ReferenceInfo& r : result.references) {
        refs += quoted(r.lens);
        appendCsvNumbers(refs, {r.sunDeg, double(r.width), double(r.height), double(r.ghosts), double(r.rays), r.seconds,
                                r.noise.l1, r.noise.rmse, r.noise.relativeRmse, r.sunScale});
        refs += "\n";
    }
    writeTextFile(dir / "references.csv", refs);

    nlohmann::json j;
    j["device"] = result.device;
    j["date"] = result.date;
    for (const ReferenceInfo& r : result.references)
        j["references"].push_back({{"lens", r.lens}, {"sun_deg", r.sunDeg}, {"width", r.width}, {"height", r.height},
                                   {"ghosts", r.ghosts}, {"rays", r.rays}, {"seconds", r.seconds},
                                   {"noise_l1", r.noise.l1}, {"noise_rmse", r.noise.rmse},
                                   {"noise_relative_rmse", r.noise.relativeRmse}, {"sun_scale", r.sunScale}});
    std::stringstream header(kHeader);
    std::vector<std::string> names;
    for (std::string n; std::getline(header, n, ',');) names.push_back(n);
    for (size_t i = 0; i < result.rows.size(); ++i) {
        const BenchRow& r = result.rows[i];
        const std::vector<double> v = rowNumbers(r, pareto[i]);
        nlohmann::json row = {{"lens", r.lens}, {"method", r.method}, {"series", r.series}};
        row["sun_deg"] = v[0];
        for (size_t k = 1; k < v.size(); ++k) row[names[k + 3]] = v[k];
        row["non_finite_where"] = r.run.nonFiniteWhere;
        for (const GhostError& g : r.ghosts)
            row["ghosts"].push_back({{"ghost", g.ghost}, {"rank", g.rank}, {"reference_power_mm2", g.referencePowerMm2},
                                     {"energy_error", g.energyError}, {"l1", g.error.l1}, {"rmse", g.error.rmse},
                                     {"ref_noise_l1", g.referenceNoise.l1}});
        j["rows"].push_back(row);
    }
    writeTextFile(dir / "results.json", j.dump(1) + "\n");

    // Chart data: per case one block per series (in first-seen order), then the Pareto front.
    for (const auto& [key, rows] : cases) {
        std::vector<std::string> series;
        for (size_t i : rows)
            if (std::find(series.begin(), series.end(), result.rows[i].series) == series.end())
                series.push_back(result.rows[i].series);
        char title[256];
        std::snprintf(title, sizeof(title), "# title: %s, sun %g deg off axis, %s\n", key.first.c_str(), key.second,
                      result.device.c_str());
        std::string dat = std::string(title) +
                          "# wall_frame_ms total_l1 method; blocks: one per series, then the Pareto front and the "
                          "reference's noise\n";
        auto point = [&](const BenchRow& r) {
            return csvNumber(r.run.wallMeanMs) + " " + csvNumber(std::max(r.error.l1, 1e-6)) + " " + quoted(r.method) + "\n";
        };
        for (const std::string& s : series) {
            dat += quoted(s) + " \"wall_ms\" \"l1\"\n";
            std::vector<size_t> members;
            for (size_t i : rows)
                if (result.rows[i].series == s) members.push_back(i);
            std::sort(members.begin(), members.end(),
                      [&](size_t a, size_t b) { return result.rows[a].run.wallMeanMs < result.rows[b].run.wallMeanMs; });
            for (size_t i : members) dat += point(result.rows[i]);
            dat += "\n\n";
        }
        std::vector<size_t> front;
        for (size_t i : rows)
            if (pareto[i]) front.push_back(i);
        std::sort(front.begin(), front.end(),
                  [&](size_t a, size_t b) { return result.rows[a].run.wallMeanMs < result.rows[b].run.wallMeanMs; });
        dat += "\"Pareto front\" \"wall_ms\" \"l1\"\n";
        for (size_t i : front) dat += point(result.rows[i]);
        const double noise = result.rows[rows.front()].referenceNoise.l1;
        dat += "\n\n\"reference noise\" \"wall_ms\" \"l1\"\n";
        double tMin = 1e30, tMax = 0.0;
        for (size_t i : rows) tMin = std::min(tMin, result.rows[i].run.wallMeanMs), tMax = std::max(tMax, result.rows[i].run.wallMeanMs);
        dat += csvNumber(tMin) + " " + csvNumber(std::max(noise, 1e-6)) + " \"\"\n" + csvNumber(tMax) + " " + csvNumber(std::max(noise, 1e-6)) + " \"\"\n";
        writeTextFile(dir / ("chart-" + fileStem(key.first) + "-" + fileStem(csvNumber(key.second)) + "deg.dat"), dat);
    }
}

} // namespace fl::bench
