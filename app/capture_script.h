#pragma once
#include "frame_options.h"

#include <string>

namespace fl::app {

// Renders the frames [A, B] of a capture script (all when `frames` is empty) into base.out.
void runScriptCapture(const std::string& scriptPath, const FrameOptions& base, const std::string& frames, bool resume);

} // namespace fl::app
