// `flarelab reference cycles` (the same scene rendered by Blender Cycles, in flarelab's layers and units) and
// `flarelab compare` (relative error of one EXR against a reference). docs/VALIDATION.md describes both.
#include "cli_checks.h"
#include "commands.h"

#include "bench/image_error.h"
#include "capture/image_io.h"
#include "core/error.h"
#include "scene/exposure.h"
#include "scene/scene.h"
#include "validation/compare.h"
#include "validation/cycles_export.h"
#include "validation/cycles_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace fl::app {
namespace {

namespace fs = std::filesystem;

struct CyclesArgs {
    std::string scene, out, scriptOnly, blender, shadows = "as-flarelab", iesGrid = "table";
    int camera = -1, samples = 64, width = 480, height = 270, maxBounces = 4, seed = 0;
    double ev100 = 15.0, environmentNits = 0.0;
    CLI::Option* ev100Option = nullptr;
    bool keep = false, cyclesSmith = false;
};

void runCycles(const CyclesArgs& a) {
    if (a.out.empty() && a.scriptOnly.empty())
        throwUserError("give --out FILE.exr (render) or --script-only FILE.py (write the script only)");
    if (!a.out.empty() && fs::path(a.out).extension() != ".exr")
        throwUserError(a.out, 0, "--out must end in .exr");
    scene::LoadOptions lo;
    lo.cameraIndex = a.camera;
    lo.loadImages = false;
    scene::Scene s = scene::loadGltf(a.scene, lo);
    for (const std::string& w : s.warnings)
        std::fprintf(stderr, "flarelab: warning: %s: %s\n", a.scene.c_str(), w.c_str());
    if (s.lights.empty())
        std::fprintf(stderr, "flarelab: warning: %s has no lights: flarelab render adds a default sun, this "
                             "reference does not\n", a.scene.c_str());
    const double ev = a.ev100Option->count() == 0 && s.hasSuggestedEv100 ? s.suggestedEv100 : a.ev100;
    const double exposure = scene::exposureFromEv100(float(ev));

    // Work files next to the output (or the script): NAME.cycles.py, NAME.geometry.bin, NAME.blender.exr.
    const fs::path base = !a.out.empty() ? fs::path(a.out).replace_extension("") : fs::path(a.scriptOnly).replace_extension("");
    const std::string script = !a.scriptOnly.empty() ? a.scriptOnly : base.string() + ".cycles.py";
    validation::CyclesExportOptions o;
    o.width = a.width, o.height = a.height, o.samples = a.samples, o.seed = a.seed, o.maxBounces = a.maxBounces;
    o.smithCorrelated = !a.cyclesSmith;
    o.iesGrid = a.iesGrid == "file" ? validation::IesGrid::File : validation::IesGrid::Table;
    o.shadows = a.shadows == "none" ? validation::ShadowMode::None : validation::ShadowMode::AsFlarelab;
    o.geometryPath = fs::absolute(base.string() + ".geometry.bin").string();
    o.blenderExrPath = fs::absolute(base.string() + ".blender.exr").string();
    o.environmentNits = a.environmentNits;
    if (a.environmentNits > 0.0)
        o.ambientExrPath = fs::absolute(base.string() + ".ambient.blender.exr").string();
    for (const std::string& note : validation::writeCyclesScript(s, o, script))
        std::fprintf(stderr, "flarelab: note: %s\n", note.c_str());
    std::printf("wrote %s (%zu lights, %zu materials)\n", script.c_str(), s.lights.size(), s.materials.size());
    if (a.out.empty())
        return;

    const std::string blender = validation::findBlender(a.blender);
    const auto start = std::chrono::steady_clock::now();
    validation::runBlender(blender, script);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    char exposureText[64];
    std::snprintf(exposureText, sizeof(exposureText), "%.9g", exposure);
    const std::map<std::string, std::string> attributes = {
        {"flarelab.version", FLARELAB_VERSION},
        {"flarelab.kind", "Cycles reference (Blender 3.4)"},
        {"flarelab.scene", a.scene},
        {"flarelab.ev100", std::to_string(ev)},
        {"flarelab.exposure", exposureText},
        {"flarelab.units", "pre-exposed linear Rec.709: radiance in nits times flarelab.exposure (Cycles * 683)"},
        {"flarelab.samples", std::to_string(a.samples)},
        {"flarelab.shadows", a.shadows},
        {"flarelab.cyclesSeconds", std::to_string(seconds)},
    };
    validation::convertCyclesExr(o.blenderExrPath, a.out, exposure, attributes, o.ambientExrPath);
    if (!a.keep) {
        std::error_code ec;
        fs::remove(o.blenderExrPath, ec);
        if (!o.ambientExrPath.empty())
            fs::remove(o.ambientExrPath, ec);
        fs::remove(o.geometryPath, ec);
        if (a.scriptOnly.empty())
            fs::remove(script, ec);
    }
    std::printf("wrote %s (Cycles %d samples, %dx%d, %.1f s)\n", a.out.c_str(), a.samples, a.width, a.height, seconds);
}

struct CompareArgs {
    std::string a, b, out, layer, mask, sideBySide;
    double threshold = -1.0, thresholdP95 = -1.0, floor = -1.0, scaleMax = 0.1, displayGain = 1.0;
};

const std::vector<float>& layerOf(const ExrImage& img, const std::string& path, const std::string& layer) {
    auto it = img.rgba.find(layer);
    if (it == img.rgba.end()) {
        std::string names;
        for (const std::string& l : img.layers)
            names += " '" + l + "'";
        throwUserError(path, 0, "no layer '" + layer + "'; layers:" + names);
    }
    return it->second;
}

uint8_t srgb8(double linear) {
    const double v = std::clamp(linear, 0.0, 1.0);
    const double e = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
    return uint8_t(std::lround(255.0 * e));
}

// A | B | false-colour relative error, pre-exposed values shown clamped at 1 (no tone curve, so that the
// two pictures compare pixel for pixel).
void writeSideBySide(const std::string& path, const std::vector<float>& a, const std::vector<float>& b,
                     const std::vector<uint8_t>& falseColor, int width, int height, int falseHeight, double gain) {
    const int w = width * 3;
    std::vector<uint8_t> img(size_t(w) * falseHeight * 4, 0);
    for (size_t i = 3; i < img.size(); i += 4)
        img[i] = 255;
    for (int y = 0; y < falseHeight; ++y)
        for (int x = 0; x < width; ++x) {
            uint8_t* fc = &img[(size_t(y) * w + 2 * width + x) * 4];
            const uint8_t* src = &falseColor[(size_t(y) * width + x) * 4];
            std::copy(src, src + 4, fc);
            if (y >= height)
                continue;
            for (int k = 0; k < 3; ++k) {
                img[(size_t(y) * w + x) * 4 + k] = srgb8(gain * a[(size_t(y) * width + x) * 4 + k]);
                img[(size_t(y) * w + width + x) * 4 + k] = srgb8(gain * b[(size_t(y) * width + x) * 4 + k]);
            }
        }
    writePng(path, w, falseHeight, img);
}

double exposureOf(const ExrImage& img) {
    auto it = img.attributes.find("flarelab.exposure");
    double e = 0.0;
    return it != img.attributes.end() && parseDouble(it->second, e) && e > 0.0 ? e : 0.0;
}

void runCompare(const CompareArgs& c) {
    const ExrImage a = readExr(c.a), b = readExr(c.b);
    if (a.width != b.width || a.height != b.height)
        throwUserError(c.b, 0, "size " + std::to_string(b.width) + "x" + std::to_string(b.height) + " differs from " +
                                   c.a + " (" + std::to_string(a.width) + "x" + std::to_string(a.height) + ")");
    std::vector<float> pa = layerOf(a, c.a, c.layer);
    const std::vector<float>& pb = layerOf(b, c.b, c.layer);
    // Both pre-exposed: bring A to B's exposure when they differ.
    const double ea = exposureOf(a), eb = exposureOf(b);
    if (ea > 0.0 && eb > 0.0 && std::abs(ea / eb - 1.0) > 1e-6) {
        std::printf("exposures differ (%.6g, %.6g): scaling %s by %.6g\n", ea, eb, c.a.c_str(), eb / ea);
        for (float& v : pa)
            v = float(v * (eb / ea));
    }
    validation::CompareOptions o;
    o.floor = c.floor;
    if (!c.mask.empty()) {
        PngImage m = readPng(c.mask);
        if (m.width != a.width || m.height != a.height)
            throwUserError(c.mask, 0, "mask size differs from the images");
        o.mask.resize(size_t(m.width) * m.height);
        for (size_t i = 0; i < o.mask.size(); ++i)
            o.mask[i] = m.rgba8[i * 4] > 127 ? 1 : 0;
    }
    std::vector<double> relative;
    const validation::CompareStats s = validation::compareImages(pa, pb, a.width, a.height, o, &relative);
    const std::string layerName = c.layer.empty() ? "beauty" : c.layer;
    std::printf("layer %s: %zu of %zu pixels compared (reference luminance > %.4g%s)\n", layerName.c_str(), s.pixels,
                s.total, s.floor, c.mask.empty() ? "" : ", inside the mask");
    std::printf("relative error: mean %.3f%%  p95 %.3f%%  max %.2f%%  bias %+.3f%%  ratio of means %.5f\n",
                100.0 * s.meanRelative, 100.0 * s.p95Relative, 100.0 * s.maxRelative, 100.0 * s.meanSigned,
                s.ratioOfMeans);
    // The whole image's error, every pixel (no floor, no mask): the measure of the flare benchmarks.
    std::printf("whole image: relative L1 %.3f%% (sum |A - B| / sum |B| over every pixel and RGB)\n",
                100.0 * bench::imageError(pa, pb).l1);
    if (!c.sideBySide.empty()) {
        int h = 0;
        std::vector<uint8_t> fc =
            validation::falseColorPicture(relative, validation::luminance(pb), a.width, a.height, c.scaleMax, h);
        writeSideBySide(c.sideBySide, pa, pb, fc, a.width, a.height, h, c.displayGain);
        std::printf("wrote %s\n", c.sideBySide.c_str());
    }
    if (!c.out.empty()) {
        const std::string ext = fs::path(c.out).extension().string();
        if (ext == ".png") {
            int h = 0;
            std::vector<uint8_t> img =
                validation::falseColorPicture(relative, validation::luminance(pb), a.width, a.height, c.scaleMax, h);
            writePng(c.out, a.width, h, img);
        } else if (ext == ".exr") {
            const size_t n = size_t(a.width) * a.height;
            std::vector<float> diff(n * 4, 1.0f), rel(n * 4, 1.0f);
            for (size_t i = 0; i < n; ++i)
                for (int k = 0; k < 3; ++k) {
                    diff[i * 4 + k] = pa[i * 4 + k] - pb[i * 4 + k];
                    rel[i * 4 + k] = float(relative[i]);
                }
            writeExr(c.out, a.width, a.height, {{"", diff.data()}, {"relative", rel.data()}},
                     {{"flarelab.kind", "difference A - B; layer relative: |Ya - Yb| / Yb, -1 where not compared"},
                      {"flarelab.a", c.a}, {"flarelab.b", c.b}, {"flarelab.layer", layerName}},
                     ExrPixelType::Float);
        } else {
            throwUserError(c.out, 0, "--out must end in .png (false colour) or .exr (difference and relative error)");
        }
        std::printf("wrote %s\n", c.out.c_str());
    }
    if (s.pixels == 0) {
        std::fprintf(stderr, "flarelab: compare: no pixel above the floor\n");
        commandExitCode() = 2;
    }
    const bool failMean = c.threshold >= 0.0 && s.meanRelative > c.threshold;
    const bool failP95 = c.thresholdP95 >= 0.0 && s.p95Relative > c.thresholdP95;
    if (failMean || failP95) {
        std::printf("FAIL: %s above the threshold\n", failMean ? "mean relative error" : "p95 relative error");
        commandExitCode() = 2;
    }
}

} // namespace

void registerValidationCommands(CLI::App& app) {
    CLI::App* ref = app.get_subcommand("reference"); // created by registerReferenceCommands
    auto a = std::make_shared<CyclesArgs>();
    CLI::App* cy = ref->add_subcommand("cycles", "Render the scene in Blender Cycles as a reference, in flarelab's "
                                                 "layers and units (docs/VALIDATION.md)");
    cy->add_option("scene", a->scene, "glTF 2.0 scene")->required()->check(CLI::ExistingFile);
    cy->add_option("--out", a->out, "Output .exr: beauty and direct/indirect diffuse/specular, emission");
    cy->add_option("--script-only", a->scriptOnly, "Write the Blender script (and its geometry file) only; with "
                                                   "--out, keep the script under this name");
    cy->add_option("--camera", a->camera, "Index of the scene's camera (default: its first)")->check(CLI::Range(0, 1 << 20));
    cy->add_option("--samples", a->samples, "Cycles samples per pixel")->check(CLI::Range(1, 1 << 16));
    cy->add_option("--width", a->width, "Width in pixels (use the same for flarelab render)")->check(CLI::Range(16, 16384));
    cy->add_option("--height", a->height, "Height in pixels")->check(CLI::Range(16, 16384));
    a->ev100Option = cy->add_option("--exposure-ev100", a->ev100, "Exposure as EV100 (default: the scene's "
                                                                  "flarelab_ev100, else 15)")
                         ->check(finiteNumber())
                         ->check(CLI::Range(-10.0, 30.0));
    cy->add_option("--shadows", a->shadows, "as-flarelab (the sun casts shadows, point and spot lights do not) or "
                                            "none (as `render --no-shadows`)")
        ->check(CLI::IsMember({"as-flarelab", "none"}));
    cy->add_option("--bounces", a->maxBounces, "Cycles bounces for the indirect passes")->check(CLI::Range(0, 64));
    cy->add_option("--seed", a->seed, "Cycles seed")->check(CLI::Range(0, 1 << 30));
    cy->add_option("--blender", a->blender, "Blender executable (default: $FLARELAB_BLENDER, else blender on PATH)");
    cy->add_flag("--cycles-smith", a->cyclesSmith, "Leave Cycles' separable Smith G uncorrected (to measure that "
                                                   "model difference)");
    cy->add_option("--ies-grid", a->iesGrid, "IES profiles as flarelab's 1-degree table (default: what the shader "
                                             "samples) or on the file's own grid (Cycles then interpolates it "
                                             "cubically where flarelab does linearly)")
        ->check(CLI::IsMember({"table", "file"}));
    cy->add_option("--environment-nits", a->environmentNits, "Also render the ambient term (layer ambient): a "
                                                             "constant white world of this luminance, unoccluded, "
                                                             "as render --environment CONSTANT_MAP "
                                                             "--environment-nits N --ambient on")
        ->check(finiteNumber())
        ->check(CLI::NonNegativeNumber);
    cy->add_flag("--keep", a->keep, "Keep the script, geometry and Blender's own EXR next to --out");
    cy->callback([a] { runCycles(*a); });

    auto c = std::make_shared<CompareArgs>();
    CLI::App* cmp = app.add_subcommand("compare", "Relative error of an EXR against a reference EXR (B), as numbers "
                                                  "and a false-colour picture");
    cmp->add_option("a", c->a, "Image under test (.exr)")->required()->check(CLI::ExistingFile);
    cmp->add_option("b", c->b, "Reference (.exr)")->required()->check(CLI::ExistingFile);
    cmp->add_option("--out", c->out, "DIFF.png (false-colour relative error with a legend) or DIFF.exr (A - B and "
                                     "a relative layer)");
    cmp->add_option("--side-by-side", c->sideBySide, "PNG: A | B | false-colour relative error (values clamped "
                                                    "at 1, sRGB); the viewer's modes are the viewer issue's");
    cmp->add_option("--display-gain", c->displayGain, "Multiplier for the two pictures of --side-by-side")
        ->check(finiteNumber())->check(CLI::PositiveNumber);
    cmp->add_option("--layer", c->layer, "Layer of both files (default: beauty)");
    cmp->add_option("--mask", c->mask, "PNG: pixels with red > 127 are compared")->check(CLI::ExistingFile);
    cmp->add_option("--threshold", c->threshold, "Exit 2 when the mean relative error is above this (0.02 = 2%)")
        ->check(finiteNumber())->check(CLI::NonNegativeNumber);
    cmp->add_option("--threshold-p95", c->thresholdP95, "Exit 2 when the 95th percentile is above this")
        ->check(finiteNumber())->check(CLI::NonNegativeNumber);
    cmp->add_option("--floor", c->floor, "Reference luminance below which pixels are left out (default: 2% of its "
                                         "99th percentile)")->check(finiteNumber());
    cmp->add_option("--scale", c->scaleMax, "Relative error at the top of the colour scale (0.1 = 10%)")
        ->check(finiteNumber())->check(CLI::PositiveNumber);
    cmp->callback([c] { runCompare(*c); });
}

} // namespace fl::app
