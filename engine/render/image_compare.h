#pragma once
// The frame against a reference image (side by side, wipe, difference), drawn over the tone-mapped
// frame by the renderer's display pass (shaders/image_compare.frag). The reference is a pre-exposed linear
// HDR image, as `capture` writes it; a different size is sampled nearest. The difference mode shows the
// relative error max_c |frame - reference| / max(reference, floor) in false colour, black where equal.

#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "render/renderer.h"

#include <string>
#include <vector>

namespace fl::render {

enum class CompareMode { Off = 0, SideBySide = 1, Wipe = 2, Difference = 3 };
const char* compareModeName(CompareMode mode);
// "off", "side-by-side", "wipe", "difference"; throws UserError naming `option` else.
CompareMode parseCompareMode(const std::string& text, const std::string& option);
CompareMode nextCompareMode(CompareMode mode);

struct CompareSettings {
    CompareMode mode = CompareMode::Off;
    double wipeFraction = 0.5;        // split of the wipe, 0 (left edge) .. 1
    double errorScale = 0.1;          // relative error at the top of the false-colour scale
    double errorFloor = 0.01;         // relative to a reference of at least this value (display white = 1)
    float legendX = 0, legendY = 0, legendW = 0, legendH = 0; // the colour bar, pixels (w = 0: none)
};

class ImageCompare {
public:
    // The reference: width * height RGBA floats, top row first. Throws std::runtime_error for the shader.
    void init(gpu::Context& ctx, VkFormat outputFormat, int width, int height, const std::vector<float>& rgba);
    void destroy();
    bool initialised() const { return ctx_ != nullptr; }
    // The display pass for Renderer::setDisplayPass, reading `settings` each frame (not owned).
    DisplayPass pass(const CompareSettings* settings);
    int width() const { return int(reference_.extent.width); }
    int height() const { return int(reference_.extent.height); }

private:
    gpu::Context* ctx_ = nullptr;
    gpu::Image reference_;
    VkSampler sampler_ = VK_NULL_HANDLE;
    gpu::Pipeline pipeline_;
};

// A layer of an EXR file as RGBA floats ("" = the default layer); UserError "path: ..." when it is missing.
std::vector<float> readReferenceLayer(const std::string& path, const std::string& layer, int& width, int& height);

} // namespace fl::render
