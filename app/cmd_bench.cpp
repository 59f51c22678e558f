// `flarelab bench frame SCENE`: the time of a whole frame and of each pass at given sizes, measured with
// GPU timestamp queries (median of repeated frames after warm-up) and the CPU wall clock per frame.
#include "cli_checks.h"
#include "commands.h"
#include "frame_session.h"
#include "viewer.h"

#include "core/error.h"
#include "render/scene_setup.h"
#include "render/session.h"
#include "scene/exposure.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>

namespace fl::app {
namespace {

struct BenchFrameOptions {
    FrameOptions frame; // scene, lens, sun, flare and shading options, as `render` takes them
    std::vector<std::string> sizes = {"1280x720", "1920x1080"};
    uint32_t frames = 20;
    uint32_t warmup = 5;
    std::string overlay = "on";
    std::string csv;
    double sunStepDeg = 0.25; // with --sun-deg: the sun moves this much between frames (no frame repeats one)
};

double median(std::vector<double> v) {
    if (v.empty())
        return 0.0;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

struct SizeResult {
    uint32_t width, height;
    double cpuFrameMs;
    std::vector<std::pair<std::string, double>> passMs; // in pass order, plus "total"
};

// One size: the frame `render` would draw (scene, the lens's flare, and with a lens the cross-section
// overlay), drawn warmup + frames times, one at a time.
SizeResult benchSize(const BenchFrameOptions& o, uint32_t width, uint32_t height, std::string& deviceName) {
    FrameOptions fo = o.frame;
    fo.width = width;
    fo.height = height;
    HeadlessFrame frame(fo);
    deviceName = frame.session.context().properties.deviceName;
    ViewerExtras extras;
    extras.crossSection = o.overlay == "on" && frame.flare.enabled;
    CaptureExtras overlay;
    overlay.attach(frame, extras);
    std::map<std::string, std::vector<double>> passes;
    std::vector<std::string> order;
    std::vector<double> cpu;
    double sunX = 0.0, sunY = 0.0;
    if (!fo.flare.sunDeg.empty())
        parseSunPair(fo.flare.sunDeg, sunX, sunY);
    for (uint32_t i = 0; i < o.warmup + o.frames; ++i) {
        if (!fo.flare.sunDeg.empty() && o.sunStepDeg > 0.0)
            frame.settings.sun.directionToSunWorld =
                flare::sunWorldFromAngles(frame.settings.camera, sunX + o.sunStepDeg * i, sunY);
        auto start = std::chrono::steady_clock::now();
        frame.draw(); // waits for the frame: GPU times are not overlapped
        double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        if (i < o.warmup)
            continue;
        cpu.push_back(ms);
        double total = 0.0;
        for (const gpu::GpuTimer::Scope& s : frame.session.frameLoop().lastTimings()) {
            if (!passes.count(s.name))
                order.push_back(s.name);
            passes[s.name].push_back(s.milliseconds);
            total += s.milliseconds;
        }
        passes["total"].push_back(total);
    }
    order.push_back("total");
    SizeResult r{width, height, median(cpu), {}};
    for (const std::string& name : order)
        r.passMs.emplace_back(name, median(passes[name]));
    overlay.detach(frame);
    if (int rc = frame.finish(); rc != 0)
        commandExitCode() = rc;
    return r;
}

void runBenchFrame(const BenchFrameOptions& o) {
    std::string deviceName;
    std::vector<SizeResult> results;
    for (const std::string& size : o.sizes) {
        unsigned w = 0, h = 0;
        char tail = 0;
        if (std::sscanf(size.c_str(), "%ux%u%c", &w, &h, &tail) != 2 || w < 16 || h < 16 || w > 16384 || h > 16384)
            throwUserError("--sizes: '" + size + "' is not WIDTHxHEIGHT (16..16384)");
        results.push_back(benchSize(o, w, h, deviceName));
    }
    const std::string sceneName = o.frame.scene.empty() ? "demo" : o.frame.scene;
    const std::string lensName = o.frame.flare.lens.empty() ? "none" : o.frame.flare.lens;
    std::printf("bench frame: %s, lens %s, on %s, median of %u frames after %u warm-up\n", sceneName.c_str(),
                lensName.c_str(), deviceName.c_str(), o.frames, o.warmup);
    for (const SizeResult& r : results) {
        std::printf("  %ux%u: cpu frame %.2f ms", r.width, r.height, r.cpuFrameMs);
        for (const auto& [name, ms] : r.passMs)
            std::printf(", %s %.2f ms", name.c_str(), ms);
        std::printf("\n");
    }
    if (!o.csv.empty()) {
        std::ofstream out(o.csv);
        if (!out)
            throwUserError(o.csv, 0, "cannot write");
        out << "scene,lens,device,width,height,pass,gpu_ms_median,cpu_frame_ms_median\n";
        for (const SizeResult& r : results)
            for (const auto& [name, ms] : r.passMs)
                out << "\"" << sceneName << "\",\"" << lensName << "\",\"" << deviceName << "\"," << r.width << ","
                    << r.height << ",\"" << name << "\"," << ms << "," << r.cpuFrameMs << "\n";
    }
}

} // namespace

void registerBenchCommands(CLI::App& app) {
    CLI::App* bench = app.add_subcommand("bench", "Benchmarks (GPU timestamp queries, medians after warm-up)");
    bench->require_subcommand(1);
    static BenchFrameOptions frame;
    CLI::App* cmd = bench->add_subcommand("frame", "Time a whole frame and each pass at given sizes");
    addFrameOptions(cmd, frame.frame, false);
    cmd->add_option("--sizes", frame.sizes, "Frame sizes, e.g. 1280x720 1920x1080");
    cmd->add_option("--overlay", frame.overlay, "With a lens: draw the lens cross-section overlay too (on or off)")
        ->check(CLI::IsMember({"on", "off"}));
    cmd->add_option("--frames", frame.frames, "Measured frames")->check(CLI::Range(1u, 10000u));
    cmd->add_option("--warmup", frame.warmup, "Frames before measuring")->check(CLI::Range(0u, 10000u));
    cmd->add_option("--csv", frame.csv, "Also write the results as CSV");
    cmd->add_option("--sun-step-deg", frame.sunStepDeg,
                    "With --sun-deg: the sun moves this much (x angle) between frames (default 0.25; 0: still)")
        ->check(CLI::Range(0.0, 10.0));
    cmd->callback([] { runBenchFrame(frame); });
    registerBenchFlareCommands(*bench);
}

} // namespace fl::app
