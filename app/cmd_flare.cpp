// flarelab flare ...: checks of the GPU ghosts against the optics core's brute-force reference, and of the
// screen-space ghosts' paraxial sprites against the exact ray tracer (paraxial-compare).
#include "commands.h"
#include "frame_session.h"

#include "capture/image_io.h"
#include "core/error.h"
#include "flare/compare.h"
#include "flare_family/paraxial_compare.h"
#include "gpu/context.h"
#include "optics/coating.h"
#include "optics/ghosts.h"
#include "optics/lens_io.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace fl::app {

namespace {

struct CompareArgs {
    std::string lens, sun = "5,0", device, out, coatings = "auto";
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
    optics::Lens lens = optics::readLens(a.lens, {a.config});
    optics::applyCoatingPolicy(lens, optics::parseCoatingPolicy(a.coatings));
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
    const std::string grid = s.grid > 0 ? std::to_string(s.grid) : "adaptive";
    std::printf("lens %s, sun %g,%g deg, grid %s%s%s, %d wavelengths, reference %ld rays/ghost, %dpx wide (%.1f s)\n",
                lens.name.c_str(), s.sunXDeg, s.sunYDeg, grid.c_str(), s.quality.empty() ? "" : ", preset ",
                s.quality.c_str(), s.wavelengths, s.rays, s.width, seconds);
    std::printf("sun disc %g deg: reference %s, GPU %s\n", s.sunDiameterDeg, s.sunDiameterDeg > 0.0 ? "disc" : "point",
                s.sunDiameterDeg > 0.0 && s.gpuSunDisc ? "disc" : "point");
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

struct ParaxialArgs {
    std::string lens, angles = "0:25:1", dat, coatings = "auto";
    std::vector<std::string> ghosts;
    int config = 1;
    flare_family::ParaxialCompareSettings settings;
};

std::vector<double> parseAngleRange(const std::string& text) {
    // "A:B:STEP" or a comma list.
    std::vector<double> out;
    double a = 0, b = 0, step = 0;
    if (std::sscanf(text.c_str(), "%lf:%lf:%lf", &a, &b, &step) == 3) {
        if (!(step > 0.0) || b < a || (b - a) / step > 1000)
            throwUserError("--angles '" + text + "': expected FROM:TO:STEP with STEP > 0, TO >= FROM");
        for (int i = 0; a + i * step <= b + 1e-9; ++i) out.push_back(a + i * step);
        return out;
    }
    size_t start = 0;
    while (start <= text.size()) {
        const size_t end = text.find(',', start);
        double v = 0.0;
        if (!parseDouble(trim(text.substr(start, end - start)), v) || std::abs(v) >= 89.0)
            throwUserError("--angles '" + text + "': expected FROM:TO:STEP or angles below 89 degrees, comma separated");
        out.push_back(v);
        if (end == std::string::npos) break;
        start = end + 1;
    }
    return out;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// flarelab flare paraxial-compare: the screen-space ghosts' paraxial sprites against the exact ray tracer
// (CPU, no GPU), per sun angle along +x and ghost: centre and rms size errors, clipping.
void runParaxialCompare(const ParaxialArgs& a) {
    optics::Lens lens = optics::readLens(a.lens, {a.config});
    optics::applyCoatingPolicy(lens, optics::parseCoatingPolicy(a.coatings));
    flare_family::ParaxialCompareSettings s = a.settings;
    for (const std::string& g : a.ghosts) s.ghosts.push_back(optics::parseGhost(lens, g));
    const std::vector<double> angles = parseAngleRange(a.angles);
    const auto rows = flare_family::compareParaxialWithTraced(lens, angles, s);
    std::printf("lens %s, f-number %s, %zu ghosts, %d wavelengths, %d^2 traced rays per wavelength\n",
                lens.name.c_str(), s.fNumber > 0 ? std::to_string(s.fNumber).c_str() : "as written",
                rows.size() / std::max<size_t>(1, angles.size()), s.wavelengths, s.grid);
    std::printf("centre error: |sprite - traced centroid| over max(traced distance from the centre, traced rms)\n");
    std::printf("clipped: rays through the iris lost to another aperture; branch: traced energy entering beyond 1.5\n"
                "paraxial pupil radii; incid: the paraxial marginal ray's largest angle of incidence (rad)\n");
    std::printf("%6s %7s %7s %7s %6s %9s %9s %9s %8s %8s %8s %8s\n", "sun", "ghost", "clipped", "branch", "incid", "trace_x",
                "sprite_x", "centre_e", "trace_r", "sprite_r", "size_e", "energy_e");
    std::ofstream dat;
    if (!a.dat.empty()) {
        dat.open(a.dat);
        if (!dat) throwUserError(a.dat + ": cannot write");
        dat << "# flarelab flare paraxial-compare --lens " << a.lens << " --angles " << a.angles << "\n"
            << "# per angle: sun_deg median_abs_size_err_pct median_centre_err_pct (unclipped ghosts)\n";
    }
    for (double angle : angles) {
        std::vector<double> sizeErr, centreErr;
        for (const auto& c : rows) {
            if (c.sunAngleDeg != angle) continue;
            const double centreScale = std::max(c.traced.extentMm, glm::length(c.traced.centroidMm));
            const double ce = centreScale > 0.0 ? c.centroidErrorMm / centreScale : 0.0;
            std::printf("%6.1f %7s %6.1f%% %6.1f%% %6.3f %9.3f %9.3f %8.1f%% %8.3f %8.3f %+7.1f%% %+7.1f%%\n", angle,
                        optics::ghostLabel(c.ghost).c_str(), 100.0 * c.clippedFraction, 100.0 * c.outsidePupilFraction,
                        c.marginalIncidenceRad,
                        c.traced.centroidMm.x, c.paraxial.centroidMm.x, 100.0 * ce, c.traced.extentMm,
                        c.paraxial.extentMm, 100.0 * c.extentError, 100.0 * c.energyError);
            if (c.clipped || c.traced.energyMm2 <= 0.0) continue;
            sizeErr.push_back(100.0 * std::abs(c.extentError));
            centreErr.push_back(100.0 * ce);
        }
        std::printf("%6.1f median over %zu unclipped ghosts: size %.1f%%, centre %.1f%%\n", angle, sizeErr.size(),
                    median(sizeErr), median(centreErr));
        if (dat) dat << angle << " " << median(sizeErr) << " " << median(centreErr) << " " << sizeErr.size() << "\n";
    }
    if (dat) {
        // One block per ghost: sun_deg size_err_pct centre_err_pct clipped_pct.
        std::vector<optics::Ghost> seen;
        for (const auto& c : rows)
            if (std::find(seen.begin(), seen.end(), c.ghost) == seen.end()) seen.push_back(c.ghost);
        for (const optics::Ghost& g : seen) {
            dat << "\n\n\"" << optics::ghostLabel(g) << "\"\n";
            for (const auto& c : rows) {
                if (!(c.ghost == g)) continue;
                const double centreScale = std::max(c.traced.extentMm, glm::length(c.traced.centroidMm));
                dat << c.sunAngleDeg << " " << 100.0 * c.extentError << " "
                    << (centreScale > 0.0 ? 100.0 * c.centroidErrorMm / centreScale : 0.0) << " "
                    << 100.0 * c.clippedFraction << "\n";
            }
        }
        std::printf("wrote %s\n", a.dat.c_str());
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
    cmp->add_option("--coatings", compare.coatings, "Lens coatings: auto (the file's, else a typical multilayer on every "
                                      "glass-air surface), none, single (quarter-wave MgF2) or multi")
        ->check(CLI::IsMember({"auto", "none", "single", "multi"}));

    cmp->add_option("--sun-deg", compare.sun, "Sun angles X,Y from the axis, degrees");
    cmp->add_option("--grid", compare.settings.grid, "GPU grid N x N per ghost (0 with --flare-quality: that "
                                                     "preset's adaptive grids)")
        ->check(CLI::Range(0, 256));
    cmp->add_option("--flare-quality", compare.settings.quality, "The GPU's grids and plan from this preset: draft, "
                                                                 "default or quality (with --grid 0: its adaptive grids)")
        ->check(CLI::IsMember({"draft", "default", "quality"}));
    cmp->add_option("--cut-loss-budget", compare.settings.cutLossBudget, "Adaptive grids: the share of a ghost's "
                                                                         "energy its grid may be predicted to misplace "
                                                                         "at the cuts before it is raised (0: never)")
        ->check(CLI::Range(0.0, 0.5));
    cmp->add_option("--rays", compare.settings.rays, "Reference rays per ghost")->check(CLI::Range(1000L, 1000000000L));
    cmp->add_option("--selection-rays", compare.settings.selectionRays, "Reference rays per ghost to find the "
                                                                         "brightest")
        ->check(CLI::Range(100L, 100000000L));
    cmp->add_option("--top", compare.settings.top, "How many of the brightest ghosts")->check(CLI::Range(1, 1000));
    cmp->add_option("--ghost", compare.ghosts, "Compare this ghost A,B instead (repeatable)");
    cmp->add_option("--width", compare.settings.width, "Comparison image width")->check(CLI::Range(8, 4096));
    cmp->add_option("--wavelengths", compare.settings.wavelengths, "Wavelengths (both sides)")
        ->check(CLI::Range(1, FL_FLARE_MAX_WAVELENGTHS));
    cmp->add_option("--sun-diameter-deg", compare.settings.sunDiameterDeg, "The sun's disc, for the reference and "
                                                                            "the GPU (0: a point sun)")
        ->check(CLI::Range(0.0, 5.0));
    cmp->add_flag("!--gpu-point-sun", compare.settings.gpuSunDisc, "The GPU draws a point sun whatever the "
                                                                    "reference's disc");
    cmp->add_option("--blades", compare.blades, "Aperture blades (0: circular)")->check(CLI::Range(0, 64));
    cmp->add_option("--seed", compare.settings.seed, "Reference seed");
    cmp->add_option("--threads", compare.settings.threads, "Reference threads")->check(CLI::Range(0, 256));
    cmp->add_option("--device", compare.device, "Vulkan device");
    cmp->add_flag("--validate", compare.validate, "Enable the validation layer");
    cmp->add_flag("!--full-box", compare.settings.boxFromCoarse, "Trace the GPU's grid over the full entrance box "
                                                                  "(not the coarse pass's)");
    cmp->add_option("--out", compare.out, "Folder for one EXR per ghost (layers gpu, reference, difference)");
    cmp->callback([] { runCompare(compare); });

    static ParaxialArgs par;
    CLI::App* pc = flareCmd->add_subcommand("paraxial-compare", "The screen-space ghosts' paraxial sprites against "
                                                                "the exact ray tracer (CPU) across sun angles");
    pc->add_option("--lens", par.lens, "Lens file")->required()->check(CLI::ExistingFile);
    pc->add_option("--config", par.config, "Zemax configuration")->check(CLI::PositiveNumber);
    pc->add_option("--coatings", par.coatings, "Lens coatings: auto (the file's, else a typical multilayer on every "
                                      "glass-air surface), none, single (quarter-wave MgF2) or multi")
        ->check(CLI::IsMember({"auto", "none", "single", "multi"}));

    pc->add_option("--angles", par.angles, "Sun angles along x, degrees: FROM:TO:STEP or a comma list");
    pc->add_option("--top", par.settings.top, "How many of the brightest ghosts (paraxial estimate)")
        ->check(CLI::Range(1, 1000));
    pc->add_option("--ghost", par.ghosts, "Compare this ghost A,B instead (repeatable)");
    pc->add_option("--f-number", par.settings.fNumber, "Open or close the stop to this f-number (0: as written)")
        ->check(CLI::Range(0.0, 256.0));
    pc->add_option("--grid", par.settings.grid, "Traced rays per side of each ghost's bundle, per wavelength")
        ->check(CLI::Range(8, 2048));
    pc->add_option("--wavelengths", par.settings.wavelengths, "Wavelengths (both sides)")->check(CLI::Range(1, 16));
    pc->add_option("--max-clipped", par.settings.maxClippedFraction, "Share of the rays through the iris a clear "
                                                                      "aperture may remove before a ghost counts as clipped")
        ->check(CLI::Range(0.0, 1.0));
    pc->add_option("--dat", par.dat, "gnuplot data file (scripts/plot_paraxial.sh draws it)");
    pc->callback([] { runParaxialCompare(par); });
}

} // namespace fl::app
