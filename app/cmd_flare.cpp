// flarelab flare ...: checks of the GPU ghosts against the optics core's brute-force reference.
#include "commands.h"
#include "frame_session.h"

#include "capture/image_io.h"
#include "core/error.h"
#include "flare/compare.h"
#include "gpu/context.h"
#include "optics/ghosts.h"
#include "optics/lens_io.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace fl::app {

namespace {

struct CompareArgs {
    std::string lens, sun = "5,0", device, out;
    std::vector<std::string> ghosts;
    int config = 1, blades = 0;
    bool validate = false;
    flare::CompareSettings settings;
};

// One EXR per ghost: layers gpu, reference and difference (gpu - reference), in irradiance ratios.
void writeComparisonImages(const std::string& dir, const optics::Lens& lens, const flare::CompareSettings& s,
                           const std::vector<flare::GhostComparison>& rows) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throwUserError(dir + ": cannot create the folder (" + ec.message() + ")");
    for (const flare::GhostComparison& c : rows) {
        std::vector<float> diff(c.gpuRgba.size());
        for (size_t i = 0; i < diff.size(); ++i) diff[i] = i % 4 == 3 ? 1.0f : c.gpuRgba[i] - c.referenceRgba[i];
        std::string label = optics::ghostLabel(c.ghost);
        for (char& ch : label)
            if (ch == ',') ch = '-';
        char sun[64];
        std::snprintf(sun, sizeof(sun), "%g,%g", s.sunXDeg, s.sunYDeg);
        const std::string path = (std::filesystem::path(dir) / ("ghost-" + label + ".exr")).string();
        writeExr(path, c.width, c.height,
                 {{"gpu", c.gpuRgba.data()}, {"reference", c.referenceRgba.data()}, {"difference", diff.data()}},
                 {{"flarelab.lens", lens.name}, {"flarelab.ghost", optics::ghostLabel(c.ghost)},
                  {"flarelab.sunDeg", sun}, {"flarelab.grid", std::to_string(s.grid)},
                  {"flarelab.units", "sensor irradiance / sun irradiance"}},
                 ExrPixelType::Float);
        std::printf("wrote %s\n", path.c_str());
    }
}

// flarelab flare compare: each of the brightest ghosts on the GPU (sensor mode) against the reference.
void runCompare(const CompareArgs& a) {
    const optics::Lens lens = optics::readLens(a.lens, {a.config});
    flare::CompareSettings s = a.settings;
    parseSunPair(a.sun, s.sunXDeg, s.sunYDeg);
    s.aperture.blades = a.blades;
    for (const std::string& g : a.ghosts)
        s.ghosts.push_back(optics::parseGhost(lens, g));
    gpu::Context ctx;
    gpu::ContextOptions co;
    co.validate = a.validate || gpu::validationRequestedByEnvironment();
    co.deviceSelector = a.device;
    gpu::createContext(ctx, co);
    const auto start = std::chrono::steady_clock::now();
    std::vector<flare::GhostComparison> rows;
    try {
        rows = flare::compareWithReference(ctx, lens, s);
    } catch (...) {
        destroyContext(ctx);
        throw;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("lens %s, sun %g,%g deg, grid %d, %d wavelengths, reference %ld rays/ghost, %dpx wide (%.1f s)\n",
                lens.name.c_str(), s.sunXDeg, s.sunYDeg, s.grid, s.wavelengths, s.rays, s.width, seconds);
    std::printf("%8s %14s %14s %10s %10s %10s %10s\n", "ghost", "reference_mm2", "gpu_mm2", "ref_stderr",
                "energy_err", "l1", "ref_noise");
    double worstEnergy = 0.0, worstL1 = 0.0;
    for (const flare::GhostComparison& c : rows) {
        std::printf("%8s %14.6g %14.6g %9.2f%% %9.2f%% %9.2f%% %9.2f%%\n", optics::ghostLabel(c.ghost).c_str(),
                    c.referenceMm2, c.gpuMm2, 100.0 * c.referenceRelativeError, 100.0 * c.energyError, 100.0 * c.l1,
                    100.0 * c.referenceNoiseL1);
        worstEnergy = std::max(worstEnergy, std::abs(c.energyError));
        worstL1 = std::max(worstL1, c.l1);
    }
    std::printf("worst: energy %.2f%%, L1 %.2f%%\n", 100.0 * worstEnergy, 100.0 * worstL1);
    if (!a.out.empty()) writeComparisonImages(a.out, lens, s, rows);
    const uint32_t messages = ctx.validation->total();
    destroyContext(ctx);
    if (messages > 0) {
        std::fprintf(stderr, "flarelab: %u validation message(s): failing\n", messages);
        commandExitCode() = kExitValidation;
    }
}

} // namespace

void registerFlareCommands(CLI::App& app) {
    CLI::App* flareCmd = app.add_subcommand("flare", "GPU lens-flare ghosts: checks against the optics reference");
    flareCmd->require_subcommand(1);
    static CompareArgs compare;
    CLI::App* cmp = flareCmd->add_subcommand("compare", "Each of the brightest ghosts rendered by the GPU (sensor "
                                                        "image) against the Monte Carlo reference: energy and L1");
    cmp->add_option("--lens", compare.lens, "Lens file")->required()->check(CLI::ExistingFile);
    cmp->add_option("--config", compare.config, "Zemax configuration")->check(CLI::PositiveNumber);
    cmp->add_option("--sun-deg", compare.sun, "Sun angles X,Y from the axis, degrees");
    cmp->add_option("--grid", compare.settings.grid, "GPU grid N x N per ghost")->check(CLI::Range(4, 256));
    cmp->add_option("--rays", compare.settings.rays, "Reference rays per ghost")->check(CLI::Range(1000L, 1000000000L));
    cmp->add_option("--selection-rays", compare.settings.selectionRays, "Reference rays per ghost to find the "
                                                                         "brightest")
        ->check(CLI::Range(100L, 100000000L));
    cmp->add_option("--top", compare.settings.top, "How many of the brightest ghosts")->check(CLI::Range(1, 1000));
    cmp->add_option("--ghost", compare.ghosts, "Compare this ghost A,B instead (repeatable)");
    cmp->add_option("--width", compare.settings.width, "Comparison image width")->check(CLI::Range(8, 4096));
    cmp->add_option("--wavelengths", compare.settings.wavelengths, "Wavelengths (both sides)")
        ->check(CLI::Range(1, FL_FLARE_MAX_WAVELENGTHS));
    cmp->add_option("--sun-diameter-deg", compare.settings.sunDiameterDeg, "The reference's sun disc (0: a point "
                                                                            "sun, as the GPU)")
        ->check(CLI::Range(0.0, 5.0));
    cmp->add_option("--blades", compare.blades, "Aperture blades (0: circular)")->check(CLI::Range(0, 64));
    cmp->add_option("--seed", compare.settings.seed, "Reference seed");
    cmp->add_option("--threads", compare.settings.threads, "Reference threads")->check(CLI::Range(0, 256));
    cmp->add_option("--device", compare.device, "Vulkan device");
    cmp->add_flag("--validate", compare.validate, "Enable the validation layer");
    cmp->add_option("--out", compare.out, "Folder for one EXR per ghost (layers gpu, reference, difference)");
    cmp->callback([] { runCompare(compare); });
}

} // namespace fl::app
