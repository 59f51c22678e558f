#pragma once
// Options shared by `capture`, `view` (and later `render`): one definition so they never drift apart.

#include "render/renderer.h"
#include "render/scene_setup.h"

#include <CLI/CLI.hpp>
#include <string>

namespace fl::app {

// Lens-flare options (engine/flare): active when --lens is given.
struct FlareOptions {
    std::string lens;               // --lens FILE
    int config = 1;                 // --config N (Zemax multi-configuration)
    std::string sunDeg;             // --sun-deg X,Y: the sun's angles from the optical axis (overrides the scene)
    int grid = 0;                   // --grid N: fixed grid (0: adaptive)
    std::string adaptiveGrid = "on";
    int wavelengths = 0;            // 0: one without dispersion data and coatings, else 3
    std::string view = "beauty";
    int apertureBlades = 0;
    double apertureRotationDeg = 0.0, apertureRounding = 0.0, apertureCurvature = 0.0, apertureRipple = 0.0,
           apertureSoftness = 0.0;
    std::string apertureImage;
    double fNumber = 0.0;
    double cullThreshold = 1e-3;    // display units; 0: off
    std::string ghostRaster = "splat"; // --ghost-raster splat|triangles: how the ghosts' beauty is drawn
    std::string ghostSunDisc = "on"; // --ghost-sun-disc on|off: ghosts of the sun's disc, or of a point sun
    bool layers = false;            // --flare-layers: EXR layers flare, reldist, area, aperture, grid
    bool stats = false;             // --flare-stats: per-ghost plan table
    std::string quality = "default"; // --flare-quality draft|default|quality (flare/flare_quality.h)
    int resolutionDivisor = 4;      // --flare-resolution: ghosts drawn at 1/N of the frame size
    double coatingOffsetNm = 0.0;   // --coating-offset-nm: added to every coating layer's thickness
    std::string coatings = "auto";  // --coatings auto|none|single|multi (optics/coating.h CoatingPolicy)
    std::string parts = "auto";     // --flare: ghosts,starburst,screen,anamorphic (auto: all but anamorphic,
                                    // which is on only for anamorphic lenses)
};

struct FrameOptions {
    uint32_t width = 1280;
    uint32_t height = 720;
    std::string out;
    std::string device;
    bool validate = false;
    double ev100 = 15.0;         // sunny 16: f/16, 1/125 s, ISO 100
    std::string tonemap = "pbr-neutral";
    std::string scene;              // positional: a .gltf/.glb scene ("" : the built-in demo scene)
    int camera = -1;                // --camera N
    std::string environment;        // --environment FILE.hdr|.exr
    float environmentNits = 1.0f;
    std::string ambient = "auto";   // auto: the sky when the scene has a sun or an environment is given
    std::string falloff = "physical";
    double clampedEpsilonMeters = 1.0;
    bool noShadows = false;
    std::string multiscatter = "on";
    bool timings = false;
    bool profile = false;           // --profile: each pass submitted alone and waited for (wall ms per pass)
    FlareOptions flare;
    CLI::Option* ev100Option = nullptr; // to tell a given --exposure-ev100 from the default
    double shutterSeconds = 0.0;    // --shutter-s and --iso: EV100 = log2(N^2 / t * 100 / S), with N the
    double iso = 0.0;               //   --f-number (else 16); used when either is given
};

// withSize: --width and --height (the benchmark takes --sizes instead).
void addFrameOptions(CLI::App* cmd, FrameOptions& options, bool withSize = true);
render::Tonemapper parseTonemapper(const std::string& name);
// FrameSettings from the options (after the scene set its camera and sun).
// The scene's suggested EV100 (scenes[].extras.flarelab_ev100) applies unless --exposure-ev100 was given.
void applyFrameOptions(const FrameOptions& options, const render::LoadedScene& scene, render::FrameSettings& settings);

} // namespace fl::app
