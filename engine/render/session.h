#pragma once
// Everything a running flarelab needs, created in order and destroyed in reverse: context, presenter
// (headless or window, chosen once here), renderer, frame loop. Capture and view both start from this.

#include "gpu/frame_loop.h"
#include "render/renderer.h"

#include <memory>
#include <string>

struct GLFWwindow;

namespace fl::render {

struct SessionOptions {
    bool window = false;
    uint32_t width = 1280;
    uint32_t height = 720;
    bool validate = false;
    std::string device;
    bool vsync = true;
    std::string title = "flarelab";
};

class Session {
public:
    // Throws std::runtime_error / UserError with a clear message (no display, no device).
    void init(const SessionOptions& options);
    // Destroys everything; returns the number of validation messages seen during the whole session.
    uint32_t shutdown();

    gpu::Context& context() { return ctx_; }
    gpu::Presenter& presenter() { return *presenter_; }
    Renderer& renderer() { return renderer_; }
    gpu::FrameLoop& frameLoop() { return loop_; }
    GLFWwindow* window() const { return window_; }

private:
    gpu::Context ctx_;
    std::unique_ptr<gpu::Presenter> presenter_;
    Renderer renderer_;
    gpu::FrameLoop loop_;
    GLFWwindow* window_ = nullptr;
    bool glfwStarted_ = false;
};

} // namespace fl::render
