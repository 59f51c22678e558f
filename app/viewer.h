#pragma once
// `flarelab view`: the viewer window. Its pieces, one file each:
//   viewer.cpp          - the command, the frame loop, lens and flare re-initialisation
//   viewer_keys.cpp     - the keys (and --keys names), the help panel's text
//   viewer_camera.cpp   - orbit and fly camera, dragging the sun
//   viewer_overlay.cpp  - what the overlay shows (text, ghost browser, time graph, cross-section, legend)
// The reference comparison and the cross-section are also options of `capture`.

#include "frame_options.h"
#include "frame_session.h"

#include "overlay/overlay.h"
#include "overlay/time_graph.h"
#include "render/image_compare.h"

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

namespace fl::app {

// Options of `view` and `capture` beyond FrameOptions.
struct ViewerExtras {
    bool crossSection = false;        // --cross-section: the lens cross-section panel
    std::string reference;            // --reference FILE.exr
    std::string referenceLayer;       // --reference-layer NAME ("" : the default layer)
    std::string compare;              // --compare off|side-by-side|wipe|difference ("" : side-by-side)
    double wipe = 0.5;                // --wipe F: the wipe's split, 0..1 of the width
};
void addViewerExtras(CLI::App* cmd, ViewerExtras& extras);
void registerViewCommand(CLI::App& app);

// `capture` with --cross-section or --reference: the overlay and the comparison pass of a headless frame.
struct CaptureExtras {
    overlay::OverlayBuilder overlay;
    render::ImageCompare compare;
    render::CompareSettings settings;
    int referenceWidth = 0, referenceHeight = 0;
    std::vector<float> reference;
    // Reads the reference (before any GPU work, so a bad file fails early).
    void load(const ViewerExtras& extras);
    void attach(HeadlessFrame& frame, const ViewerExtras& extras);
    void detach(HeadlessFrame& frame); // before frame.finish()
};

// The ghost browser: ghosts ranked by energy (from FlareStats), one selected.
struct GhostBrowser {
    std::vector<flare::GhostPlanInfo> ranked; // brightest first
    std::optional<optics::Ghost> selected;
    bool isolate = false;                     // draw the selected ghost alone
    void update(const flare::FlareStats& stats);
    int rankOf(const optics::Ghost& g) const; // 0-based; -1 when not ranked
    void step(int delta);                     // to the next (+1) or previous (-1) ghost by rank
};

// What the viewer shows over the frame; shared by the viewer and `capture --cross-section`.
struct OverlayContent {
    bool panel = true;                 // the text panel
    bool help = false;
    bool crossSection = false;
    const GhostBrowser* browser = nullptr;
    const overlay::TimeGraph* graph = nullptr;
    const render::CompareSettings* compare = nullptr;
    std::string message;               // a status line (last change, or a lens error)
    // The wall time between presented frames, over the last 16 (0: not shown): on lavapipe the GPU line's
    // timestamps miss most of the compute work, so this is the figure to read there.
    double frameWallMs = 0.0;
    std::string shaderError;
};
void buildViewerOverlay(overlay::OverlayBuilder& ov, const OverlayContent& content, const render::FrameSettings& settings,
                        const FlareHook& flare, const std::vector<gpu::GpuTimer::Scope>& timings, VkExtent2D extent);
// Only the cross-section panel (bottom right), for the selected ghost or the direct path.
void drawCrossSection(overlay::OverlayBuilder& ov, const render::FrameSettings& settings, const FlareHook& flare,
                      const std::optional<optics::Ghost>& ghost, VkExtent2D extent);
// The colour bar of the difference mode (pixels) and its labels.
void placeCompareLegend(render::CompareSettings& compare, VkExtent2D extent);
void drawCompareLabels(overlay::OverlayBuilder& ov, const render::CompareSettings& compare, VkExtent2D extent);

// The help panel's lines (every key).
const std::vector<std::string>& viewerHelpLines();
// A --keys name ("V", "Shift+N", "Left", "]" ...) as (GLFW key, mods); UserError for an unknown name. "Wait"
// is no key: that frame comes kWaitSeconds after the last, as a user resting (the progressive flare settles).
inline constexpr int kWaitKey = -1;
inline constexpr double kWaitSeconds = 0.5;
std::pair<int, int> keyFromName(const std::string& name);

} // namespace fl::app
