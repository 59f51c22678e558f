#pragma once
// The lens flare of a frame: reads the lens, fits the camera to it, and draws its ghosts (and the flare
// family: starburst, screen ghosts, anamorphic streaks) as HDR passes of the session's renderer.
// Progressive (the viewer): a second renderer at the draft quality draws while the sun moves in lens space
// (the sun or the camera turning), the chosen quality once it has been still for kStillSeconds; a still
// frame then re-traces nothing (FlareRenderer keeps its image).

#include "frame_options.h"

#include "flare/flare_camera.h"
#include "flare/flare_composite.h"
#include "flare/flare_renderer.h"
#include "flare_family/flare_family.h"
#include "render/scene_setup.h"
#include "render/session.h"

#include <chrono>
#include <vector>

namespace fl::app {

struct FlareHook {
    static constexpr double kStillSeconds = 0.25; // a sun still this long gets the chosen quality

    flare::FlareRenderer renderer;  // the chosen quality (--flare-quality)
    flare::FlareRenderer draft;     // progressive only: the draft preset, while the sun moves
    flare::FlareComposite composite;
    flare::LensCamera camera;
    flare::FlareView view = flare::FlareView::Beauty;
    int solo = -1;
    bool enabled = false;
    bool sunDisc = true; // ghosts of the sun's disc (--ghost-sun-disc); false: of a point sun
    bool progressive = false;        // set before init (the viewer)
    const scene::Scene* occluders = nullptr; // the scene's geometry hides the sun (nullptr: never hidden)
    const std::vector<scene::Light>* lights = nullptr; // the scene's lights, for the cheap flares
    flare_family::FlareFamily family;
    bool ghosts = true, familyOn = false;
    render::HdrPass familyPass;
    double sunVisibility = 1.0;      // of the last frame: the visible fraction of the sun's disc
    render::HdrPass pass;

    // Throws UserError for bad options or files.
    void init(const FrameOptions& o, render::Session& session, render::FrameSettings& settings);
    // The flare on or off for the next frames (the "scene" layer of a capture is drawn detached).
    void attach(render::Session& session) const;
    static void detach(render::Session& session) { session.renderer().setHdrPasses({}); }
    void printSummary(const render::FrameSettings& settings, bool perGhost) const;
    // One line: frames, plans made, traces and image reuses of both renderers (what a frame re-traced).
    void printReuse() const;
    void destroy();

private:
    // The settings with the fraction of the sun's disc the scene leaves visible (render/sun_visibility.h),
    // the one visibility of the ghosts, the starburst and the sprites; cast once per camera, sun and scene.
    render::FrameSettings withSunVisibility(const render::FrameSettings& settings);
    struct VisibilityKey {
        const scene::Scene* scene = nullptr;
        glm::vec3 camera{0.0f}, sun{0.0f};
        double diameterDeg = -1.0;
        bool operator==(const VisibilityKey&) const = default;
    } visibilityKey_;
    void recordGhosts(VkCommandBuffer cmd, const render::HdrPassInfo& info, gpu::GpuTimer& timer,
                      const render::FrameSettings& settings);
    glm::dvec3 lastLight_{0.0};
    std::chrono::steady_clock::time_point lastMove_{};
};

} // namespace fl::app
