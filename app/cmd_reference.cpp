// flarelab reference ghosts: the brute-force Monte Carlo ghost reference, written as an EXR whose default
// layer is the sum of the ghosts (sensor irradiance / sun irradiance), with a "direct" layer and, on
// request, one layer per ghost. Progress and an ETA go to stderr; a table of the brightest ghosts with
// their standard errors to stdout.
#include "commands.h"

#include "capture/image_io.h"
#include "core/error.h"
#include "core/text_file.h"
#include "optics/coating.h"
#include "optics/lens_io.h"
#include "optics/reference.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

namespace fl::app {
namespace {

struct ReferenceArgs {
    std::string lens, out, sun = "0,0", report, coatings = "auto";
    std::vector<std::string> ghosts;
    int config = 1, threads = 0, blades = 0, top = 10;
    long rays = 20000;
    int width = 512, height = 0, wavelengths = 16;
    unsigned long long seed = 1;
    double sunDiameterDeg = 0.53, bladeRotationDeg = 0.0;
    bool layersPerGhost = false, noDirect = false;
};

void parsePair(const std::string& text, double& x, double& y) {
    const size_t comma = text.find(',');
    if (comma == std::string::npos || !parseDouble(trim(text.substr(0, comma)), x) || !parseDouble(trim(text.substr(comma + 1)), y))
        throwUserError("--sun-deg '" + text + "': expected two angles X,Y in degrees (e.g. 10,0)");
}

void runReference(const ReferenceArgs& a) {
    if (std::filesystem::path(a.out).extension() != ".exr") throwUserError(a.out + ": the output must be an .exr file");
    optics::Lens lens = optics::readLens(a.lens, {a.config});
    optics::applyCoatingPolicy(lens, optics::parseCoatingPolicy(a.coatings));
    optics::ReferenceSettings s;
    parsePair(a.sun, s.sunXDeg, s.sunYDeg);
    s.sunDiameterDeg = a.sunDiameterDeg;
    s.raysPerPath = a.rays;
    s.width = a.width, s.height = a.height, s.wavelengths = a.wavelengths;
    s.seed = a.seed, s.threads = a.threads;
    s.aperture = optics::ApertureShape{a.blades, a.bladeRotationDeg};
    for (const std::string& g : a.ghosts) s.ghosts.push_back(optics::parseGhost(lens, g));
    s.includeDirect = !a.noDirect;
    s.layerPerPath = a.layersPerGhost || !a.ghosts.empty();
    const auto start = std::chrono::steady_clock::now();
    s.progress = [start](double f) {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double eta = f > 0.0 ? elapsed * (1.0 - f) / f : 0.0;
        std::fprintf(stderr, "\rreference: %5.1f%%  elapsed %6.1f s  ETA %6.1f s ", 100.0 * f, elapsed, eta);
        std::fflush(stderr);
    };
    const optics::ReferenceImage img = optics::renderGhostReference(lens, s);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "\n");

    std::vector<ExrLayer> layers{{"", img.ghostsRgba.data()}};
    if (!img.directRgba.empty()) layers.push_back({"direct", img.directRgba.data()});
    std::vector<std::string> names;
    for (size_t p = 0; p < img.pathRgba.size(); ++p)
        if (!img.paths[p].direct) names.push_back("ghost_" + std::to_string(img.paths[p].ghost.a + 1) + "_" + std::to_string(img.paths[p].ghost.b + 1));
        else names.push_back("direct_path");
    for (size_t p = 0; p < img.pathRgba.size(); ++p)
        if (!img.paths[p].direct) layers.push_back({names[p], img.pathRgba[p].data()});
    double total = 0.0, totalVar = 0.0;
    for (const optics::PathEstimate& e : img.paths)
        if (!e.direct) total += e.powerMm2, totalVar += e.standardErrorMm2 * e.standardErrorMm2;
    const std::map<std::string, std::string> attributes = {
        {"flarelab.kind", "ghost reference"},
        {"flarelab.lens", lens.name},
        {"flarelab.sunDeg", a.sun},
        {"flarelab.sunDiameterDeg", optics::formatNumber(a.sunDiameterDeg)},
        {"flarelab.raysPerPath", std::to_string(a.rays)},
        {"flarelab.wavelengths", std::to_string(a.wavelengths) + " bins over 380-780 nm"},
        {"flarelab.seed", std::to_string(a.seed)},
        {"flarelab.units", "sensor irradiance / sun irradiance (normal to the sun), linear Rec.709, white = illuminant E"},
        {"flarelab.orientation", "upright photograph: sensor turned 180 degrees"},
        {"flarelab.ghostPowerMm2", optics::formatNumber(total)},
    };
    writeExr(a.out, img.width, img.height, layers, attributes, ExrPixelType::Float);

    std::vector<size_t> order;
    for (size_t p = 0; p < img.paths.size(); ++p)
        if (!img.paths[p].direct) order.push_back(p);
    std::sort(order.begin(), order.end(), [&](size_t x, size_t y) { return img.paths[x].powerMm2 > img.paths[y].powerMm2; });
    std::printf("lens %s, sun %s deg, %ld rays per path, %d wavelengths: %.1f s\n", lens.name.c_str(), a.sun.c_str(),
                a.rays, a.wavelengths, seconds);
    std::printf("ghost power (sensor power / sun irradiance): %.6g mm^2 +- %.2g\n", total, std::sqrt(totalVar));
    std::printf("%-8s %14s %10s %10s %12s\n", "ghost", "power_mm2", "rel_err", "arrived", "box_mm2");
    double worstTop = 0.0;
    for (size_t i = 0; i < order.size() && i < static_cast<size_t>(a.top); ++i) {
        const optics::PathEstimate& e = img.paths[order[i]];
        worstTop = std::max(worstTop, e.relativeError());
        std::printf("%-8s %14.6g %9.3f%% %10ld %12.4g\n", optics::ghostLabel(e.ghost).c_str(), e.powerMm2,
                    100.0 * e.relativeError(), e.raysArrived, e.sampledAreaMm2);
    }
    for (const optics::PathEstimate& e : img.paths)
        if (e.direct) std::printf("direct   %14.6g %9.3f%% %10ld %12.4g\n", e.powerMm2, 100.0 * e.relativeError(), e.raysArrived, e.sampledAreaMm2);
    std::printf("largest relative standard error among the %d brightest ghosts: %.3f%%\n", a.top, 100.0 * worstTop);
    std::printf("wrote %s\n", a.out.c_str());

    if (!a.report.empty()) {
        nlohmann::ordered_json j;
        j["lens"] = lens.name;
        j["seconds"] = seconds;
        j["rays_per_path"] = a.rays;
        j["ghost_power_mm2"] = total;
        for (const optics::PathEstimate& e : img.paths)
            j["paths"].push_back({{"ghost", e.direct ? "direct" : optics::ghostLabel(e.ghost)}, {"power_mm2", e.powerMm2},
                                  {"standard_error_mm2", e.standardErrorMm2}, {"rays_arrived", e.raysArrived},
                                  {"sampled_area_mm2", e.sampledAreaMm2}});
        std::ofstream(a.report) << j.dump(2) << "\n";
    }
}

} // namespace

void registerReferenceCommands(CLI::App& app) {
    CLI::App* ref = app.add_subcommand("reference", "Brute-force references");
    ref->require_subcommand(1);
    auto a = std::make_shared<ReferenceArgs>();
    CLI::App* g = ref->add_subcommand("ghosts", "Monte Carlo ghost reference image of a lens and a sun");
    g->add_option("--lens", a->lens, "Lens file")->required();
    g->add_option("--config", a->config, "Zemax configuration")->check(CLI::PositiveNumber);
    g->add_option("--coatings", a->coatings, "Lens coatings: auto (the file's, else a typical multilayer on every "
                                      "glass-air surface), none, single (quarter-wave MgF2) or multi")
        ->check(CLI::IsMember({"auto", "none", "single", "multi"}));

    g->add_option("--sun-deg", a->sun, "Sun angles from the axis in x and y, degrees: X,Y")->required();
    g->add_option("--sun-diameter-deg", a->sunDiameterDeg, "Angular diameter of the sun disk (0.53)");
    g->add_option("--rays", a->rays, "Rays per path (each ghost and the direct path)")->check(CLI::PositiveNumber);
    g->add_option("--out", a->out, "Output .exr")->required();
    g->add_option("--ghost", a->ghosts, "Only this ghost A,B (1-based surface numbers); repeatable; one layer each");
    g->add_option("--seed", a->seed, "Random seed");
    g->add_option("--width", a->width, "Image width in pixels")->check(CLI::Range(1, 16384));
    g->add_option("--height", a->height, "Image height (default: sensor aspect)")->check(CLI::Range(1, 16384));
    g->add_option("--wavelengths", a->wavelengths, "Wavelength bins over 380-780 nm")->check(CLI::Range(1, 1000));
    g->add_option("--threads", a->threads, "Worker threads (results do not depend on it)")->check(CLI::Range(1, 256));
    g->add_option("--blades", a->blades, "Aperture blades (0 = circular)")->check(CLI::Range(0, 64));
    g->add_option("--blade-rotation-deg", a->bladeRotationDeg, "Rotation of the first blade corner from +x");
    g->add_flag("--layers-per-ghost", a->layersPerGhost, "One EXR layer per ghost");
    g->add_flag("--no-direct", a->noDirect, "Skip the direct path");
    g->add_option("--top", a->top, "How many of the brightest ghosts to list")->check(CLI::PositiveNumber);
    g->add_option("--report", a->report, "Write per-path power and standard error as JSON");
    g->callback([a] {
        if (a->blades == 1 || a->blades == 2) throwUserError("--blades must be 0 (circular) or at least 3");
        runReference(*a);
    });
}

} // namespace fl::app
