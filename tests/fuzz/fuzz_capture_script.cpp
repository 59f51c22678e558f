// Capture scripts: JSON, then the script's checks, then every frame's evaluation. The script is
// named as if it lay in scripts/captures/, so that its relative scene and lens paths find the
// project's files.
#include "fuzz_input.h"

#include "capture/script.h"
#include "core/error.h"

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = fl::fuzz::inputFile(data, size, "input.json");
    const std::string name = std::string(FLARELAB_REPO_DIR) + "/scripts/captures/fuzz-input.json";
    try {
        const fl::JsonValue root = fl::readJsonFile(path);
        const fl::CaptureScript script = fl::parseCaptureScript(root, name);
        // First, last and a few frames between: tracks are evaluated at every one in a capture.
        for (int f : {0, script.frameCount / 3, script.frameCount / 2, script.frameCount - 1}) {
            const fl::ScriptFrame frame = fl::evaluateFrame(script, f);
            if (frame.directionToSun && !std::isfinite(frame.directionToSun->x))
                std::abort();
            if (frame.cameraFovDeg && !std::isfinite(*frame.cameraFovDeg))
                std::abort();
        }
    } catch (const fl::UserError&) {
    }
    return 0;
}
