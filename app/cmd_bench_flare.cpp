// `flarelab bench flare` (speed against accuracy of the flare methods) and `flarelab bench stability`
// (where each method breaks): thin wiring of engine/bench; the charts are drawn by scripts/plot_bench.sh.
#include "commands.h"

#include "bench/bench_files.h"
#include "bench/stability.h"
#include "core/error.h"
#include "core/paths.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace fl::app {
namespace {

struct BenchFlareArgs {
    bench::FlareBenchSettings settings;
    std::string out, size = "1280x720", device;
    long refRays = 0;
    bool quick = false, noPlot = false, validate = false;
};

struct BenchStabilityArgs {
    bench::StabilitySettings settings;
    std::string out, device;
    long refRays = 2000000;
    int pilotGrid = 64; // 16 missed narrow bundles at steep angles and closed stops (docs/PERFORMANCE.md)
    bool noPlot = false, validate = false;
};

void logLine(const std::string& s) {
    std::fprintf(stderr, "%s\n", s.c_str());
    std::fflush(stderr);
}

template <class F> void withContext(const std::string& device, bool validate, F&& f) {
    gpu::Context ctx;
    gpu::ContextOptions co;
    co.validate = validate || gpu::validationRequestedByEnvironment();
    co.deviceSelector = device;
    gpu::createContext(ctx, co);
    try {
        f(ctx);
    } catch (...) {
        destroyContext(ctx);
        throw;
    }
    const uint32_t messages = ctx.validation->total();
    destroyContext(ctx);
    if (messages > 0) {
        std::fprintf(stderr, "flarelab: %u validation message(s): failing\n", messages);
        commandExitCode() = kExitValidation;
    }
}

void plot(const std::string& dir, bool noPlot) {
    if (noPlot) return;
    const std::filesystem::path script = dataDir() / "scripts" / "plot_bench.sh";
    if (!std::filesystem::exists(script)) {
        std::fprintf(stderr, "bench: %s not found: no charts (run it by hand)\n", script.string().c_str());
        return;
    }
    const std::string command = "bash '" + script.string() + "' '" + dir + "'";
    if (std::system(command.c_str()) != 0)
        std::fprintf(stderr, "bench: the charts failed (%s); the CSV and JSON are written\n", command.c_str());
}

void runBenchFlare(BenchFlareArgs& a) {
    unsigned w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(a.size.c_str(), "%ux%u%c", &w, &h, &tail) != 2 || w < 16 || h < 16 || w > 16384 || h > 16384)
        throwUserError("--size: '" + a.size + "' is not WIDTHxHEIGHT (16..16384)");
    bench::FlareBenchSettings& s = a.settings;
    s.timing.width = w, s.timing.height = h;
    s.methods.quick = a.quick;
    s.reference.raysPerHalf = a.refRays > 0 ? a.refRays : a.quick ? 2000000 : s.reference.raysPerHalf;
    s.log = logLine;
    withContext(a.device, a.validate, [&](const gpu::Context& ctx) {
        const bench::FlareBenchResult r = bench::runFlareBench(ctx, s);
        bench::writeFlareBenchFiles(a.out, r);
        std::printf("bench flare on %s (%s), frame %ux%u, error images %d px wide\n", r.device.c_str(), r.date.c_str(),
                    w, h, s.compareWidth);
        for (const bench::ReferenceInfo& ref : r.references)
            std::printf("reference %s sun %g deg: %ld rays in %.1f s, noise L1 %.3f%% RMSE %.3g\n", ref.lens.c_str(),
                        ref.sunDeg, ref.rays, ref.seconds, 100.0 * ref.noise.l1, ref.noise.rmse);
        std::printf("%-24s %6s %9s %9s %9s %9s %9s %9s %9s\n", "method", "sun", "wall_ms", "mean_ms", "gpu_ms",
                    "cpu_ms", "l1_%", "rmse", "noise_%");
        for (const bench::BenchRow& row : r.rows)
            std::printf("%-24s %6g %9.2f %9.2f %9.2f %9.3f %9.3f %9.3g %9.3f%s\n", row.method.c_str(), row.sunDeg,
                        row.run.wallMs, row.run.wallMeanMs, row.run.gpuMs, row.run.cpuRecordMs, 100.0 * row.error.l1, row.error.rmse,
                        100.0 * row.referenceNoise.l1, row.run.nonFinite ? "  NaN/Inf!" : "");
    });
    plot(a.out, a.noPlot);
    std::printf("wrote %s/results.csv, results.json, ghosts.csv, references.csv\n", a.out.c_str());
}

void runBenchStability(BenchStabilityArgs& a) {
    bench::StabilitySettings& s = a.settings;
    if (s.lensPaths.empty())
        for (const auto& e : std::filesystem::directory_iterator(dataDir() / "lenses"))
            if (e.path().extension() == ".lens") s.lensPaths.push_back(e.path().string());
    std::sort(s.lensPaths.begin(), s.lensPaths.end());
    s.reference.raysPerHalf = a.refRays;
    s.reference.minRaysPerGhost = 1024;
    s.reference.pilotRaysPerGhost = 1024;
    s.reference.pilotGrid = a.pilotGrid;
    s.log = logLine;
    withContext(a.device, a.validate, [&](const gpu::Context& ctx) {
        const bench::StabilityResult r = bench::runStability(ctx, s);
        bench::writeStabilityFiles(a.out, r);
        size_t bad = 0, jumps = 0, failed = 0;
        for (const bench::StabilityRow& row : r.rows) {
            bad += row.nonFinite > 0, jumps += row.jump, failed += !row.failure.empty();
            if (row.nonFinite > 0 || !row.failure.empty())
                std::printf("%s %s sun %g deg f/%.3g: %s%s\n", row.lens.c_str(), row.method.c_str(), row.sunDeg,
                            row.fNumber, row.nonFinite ? ("NaN/Inf in " + row.nonFiniteWhere + " ").c_str() : "",
                            row.failure.c_str());
        }
        std::printf("bench stability: %zu rows, %zu with NaN/Inf, %zu failed, %zu error jumps\n", r.rows.size(), bad,
                    failed, jumps);
    });
    plot(a.out, a.noPlot);
}

} // namespace

void registerBenchFlareCommands(CLI::App& bench) {
    static BenchFlareArgs f;
    CLI::App* cmd = bench.add_subcommand("flare", "Speed against accuracy of the flare methods (CSV, JSON, charts)");
    cmd->add_option("--lens", f.settings.lensPaths, "Lens file (repeatable)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--sun-deg", f.settings.sunDeg, "Sun angles off the axis, degrees (comma list)")
        ->delimiter(',')->required();
    cmd->add_option("--out", f.out, "Output folder")->required();
    cmd->add_flag("--quick", f.quick, "A few small configurations and a cheap reference");
    cmd->add_option("--size", f.size, "Frame size the flare is timed at (WIDTHxHEIGHT)");
    cmd->add_option("--flare-resolution", f.settings.methods.resolutionDivisor,
                    "Flare target = frame / N, as the app's --flare-resolution (default 4); 1 = full")
        ->check(CLI::Range(1, 16));
    cmd->add_option("--compare-width", f.settings.compareWidth, "Width of the error images (px)")
        ->check(CLI::Range(8, 4096));
    cmd->add_option("--ref-rays", f.refRays, "Reference rays per half over all ghosts (default 2e7, quick 2e6)")
        ->check(CLI::Range(1L, 100000000000L));
    cmd->add_option("--ref-min-rays", f.settings.reference.minRaysPerGhost, "Reference rays per ghost at least")
        ->check(CLI::Range(1L, 1000000000L));
    cmd->add_option("--ref-pilot-rays", f.settings.reference.pilotRaysPerGhost, "Pilot rays per ghost")
        ->check(CLI::Range(1L, 1000000000L));
    cmd->add_option("--ref-pilot-grid", f.settings.reference.pilotGrid, "Reference entrance-box search grid per side")
        ->check(CLI::Range(4, 1024));
    cmd->add_option("--ref-wavelengths", f.settings.reference.wavelengths, "Reference wavelength bins")
        ->check(CLI::Range(1, 1000));
    cmd->add_option("--top", f.settings.reference.top, "Brightest ghosts with their own errors")->check(CLI::Range(0, 64));
    cmd->add_option("--grids", f.settings.methods.grids, "Fixed grids (comma list)")->delimiter(',')
        ->check(CLI::Range(4, 256));
    cmd->add_option("--wavelengths", f.settings.methods.wavelengths, "Wavelength counts (comma list)")->delimiter(',')
        ->check(CLI::Range(1, 16));
    cmd->add_option("--methods", f.settings.methods.only, "Only these methods (comma list of row names, e.g. "
                                                          "preset-default,baseline-g32-w3)")->delimiter(',');
    cmd->add_option("--culls", f.settings.methods.culls, "Culling thresholds (comma list)")->delimiter(',');
    cmd->add_option("--frames", f.settings.timing.frames, "Measured frames per method")->check(CLI::Range(1, 10000));
    cmd->add_option("--warmup", f.settings.timing.warmup, "Frames before measuring")->check(CLI::Range(0, 10000));
    cmd->add_option("--seed", f.settings.reference.seed, "Reference seed");
    cmd->add_flag("--profile", f.settings.timing.profile,
                  "Submit every pass on its own and wait for it: wall-clock ms per pass");
    cmd->add_option("--sun-step-deg", f.settings.timing.sunStepDeg,
                    "The sun turns this much further off the axis between timed frames (default 0.25)")
        ->check(CLI::Range(0.0, 10.0));
    cmd->add_option("--method-lens", f.settings.methodLensPath,
                    "Render the methods with this lens instead (same ghosts; tests: a deliberately wrong lens)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--device", f.device, "Vulkan device: index or part of its name");
    cmd->add_flag("--no-plot", f.noPlot, "Do not run scripts/plot_bench.sh");
    cmd->add_flag("--validate", f.validate, "Khronos validation layer on (any message fails)");
    cmd->callback([] { runBenchFlare(f); });

    static BenchStabilityArgs st;
    CLI::App* s = bench.add_subcommand("stability", "Where each flare method breaks: sun angle and f-number sweeps");
    s->add_option("--lens", st.settings.lensPaths, "Lens file (repeatable; default every lens of lenses/)")
        ->check(CLI::ExistingFile);
    s->add_option("--out", st.out, "Output folder")->required();
    s->add_option("--sun-deg", st.settings.sunDeg, "Sun angles, degrees (comma list; past 90: behind the camera)")
        ->delimiter(',')->check(CLI::Range(-180.0, 180.0));
    s->add_option("--f-factors", st.settings.fNumberFactors, "F-numbers as multiples of the lens's own (comma list)")
        ->delimiter(',')->check(CLI::Range(0.25, 64.0));
    s->add_option("--f-sun-deg", st.settings.fNumberSunDeg, "Sun angle of the f-number sweep")
        ->check(CLI::Range(-88.0, 88.0));
    s->add_option("--methods", st.settings.methods, "Method names of bench flare (comma list)")->delimiter(',');
    s->add_option("--ref-rays", st.refRays, "Reference rays per half over all ghosts")
        ->check(CLI::Range(1L, 100000000000L));
    s->add_option("--ref-pilot-grid", st.pilotGrid, "Reference entrance-box search grid per side (default 64; 16 misses narrow bundles)")
        ->check(CLI::Range(4, 1024));
    s->add_option("--compare-width", st.settings.compareWidth, "Width of the error images (px)")
        ->check(CLI::Range(8, 4096));
    s->add_option("--jump-l1", st.settings.jumpL1, "Rise of total L1 counted as a jump")->check(CLI::Range(0.0, 100.0));
    s->add_option("--device", st.device, "Vulkan device: index or part of its name");
    s->add_flag("--no-plot", st.noPlot, "Do not run scripts/plot_bench.sh");
    s->add_flag("--validate", st.validate, "Khronos validation layer on (any message fails)");
    s->callback([] { runBenchStability(st); });
}

} // namespace fl::app
