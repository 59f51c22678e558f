#include "render/session.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <stdexcept>

namespace fl::render {

void Session::init(const SessionOptions& options) {
    gpu::ContextOptions contextOptions;
    contextOptions.validate = options.validate || gpu::validationRequestedByEnvironment();
    contextOptions.deviceSelector = options.device;
    if (options.window) {
        if (!glfwInit())
            throw std::runtime_error("cannot open a window: no display (set DISPLAY, or use `flarelab capture`)");
        glfwStarted_ = true;
        if (!glfwVulkanSupported())
            throw std::runtime_error("GLFW finds no Vulkan loader for window surfaces");
        contextOptions.instanceExtensions = gpu::windowInstanceExtensions();
        contextOptions.presentation = true;
        glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
        window_ = glfwCreateWindow(int(options.width), int(options.height), options.title.c_str(), nullptr, nullptr);
        if (!window_)
            throw std::runtime_error("cannot create the GLFW window");
    }
    gpu::createContext(ctx_, contextOptions);
    if (options.window) {
        gpu::WindowOptions windowOptions;
        windowOptions.width = options.width;
        windowOptions.height = options.height;
        windowOptions.vsync = options.vsync;
        presenter_ = gpu::createWindowPresenter(ctx_, window_, windowOptions);
    } else {
        presenter_ = gpu::createHeadlessPresenter(ctx_, {options.width, options.height});
    }
    renderer_.init(ctx_, presenter_->format());
    loop_.init(ctx_, *presenter_);
}

uint32_t Session::shutdown() {
    loop_.destroy();
    renderer_.destroy();
    if (presenter_) {
        presenter_->destroy();
        presenter_.reset();
    }
    uint32_t messages = ctx_.validation ? ctx_.validation->total() : 0;
    gpu::destroyContext(ctx_);
    messages = ctx_.validation ? ctx_.validation->total() : messages;
    if (window_)
        glfwDestroyWindow(window_);
    window_ = nullptr;
    if (glfwStarted_)
        glfwTerminate();
    glfwStarted_ = false;
    return messages;
}

} // namespace fl::render
