#pragma once
#include "frame_options.h"
#include "frame_session.h"

#include "capture/script.h"

#include <string>

namespace fl::app {

struct ScriptRunOptions {
    std::string frames; // "A-B", "" for every frame
    std::string part;   // "I/N": only part I of N of those frames (a render farm's task), "" for all
    bool resume = false; // skip frames whose files are all there
    bool plan = false;   // print the frame count, rate, file names and this run's range; render nothing
};

// Renders the frames of a capture script that `run` selects into base.out.
void runScriptCapture(const std::string& scriptPath, const FrameOptions& base, const ScriptRunOptions& run);

// The frame options a script implies (scene, lens, size), on top of the command line's.
FrameOptions optionsFor(const CaptureScript& script, const FrameOptions& base);
// Camera, sun and lens parameters of one script frame into the settings (the flare is set up again when
// the aperture or the coating changes; `o` follows).
void applyScriptFrame(const ScriptFrame& frame, const render::Camera& sceneCamera, FrameOptions& o,
                      render::Session& session, render::FrameSettings& settings, FlareHook& flare,
                      render::LoadedScene& scene);

} // namespace fl::app
