#pragma once
#include "frame_options.h"
#include "frame_session.h"

#include "capture/script.h"

#include <string>

namespace fl::app {

// Renders the frames [A, B] of a capture script (all when `frames` is empty) into base.out.
void runScriptCapture(const std::string& scriptPath, const FrameOptions& base, const std::string& frames, bool resume);

// The frame options a script implies (scene, lens, size), on top of the command line's.
FrameOptions optionsFor(const CaptureScript& script, const FrameOptions& base);
// Camera, sun and lens parameters of one script frame into the settings (the flare is set up again when
// the aperture or the coating changes; `o` follows).
void applyScriptFrame(const ScriptFrame& frame, const render::Camera& sceneCamera, FrameOptions& o,
                      render::Session& session, render::FrameSettings& settings, FlareHook& flare,
                      render::LoadedScene& scene);

} // namespace fl::app
