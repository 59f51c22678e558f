#pragma once
// Where finished frames go. Two implementations behind this one interface: offscreen images read back to the
// host (headless: no X, no surface) and a GLFW window with a swapchain. The renderer only ever sees a
// PresentTarget; nothing else in the code asks which presenter it has.

#include "gpu/context.h"

#include <memory>
#include <string>
#include <vector>

struct GLFWwindow;

namespace fl::gpu {

struct PresentTarget {
    VkImage image = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkExtent2D extent{};
    uint32_t index = 0;
    VkSemaphore waitBeforeWriting = VK_NULL_HANDLE; // signalled when the image may be written (swapchain)
    VkSemaphore signalWhenDone = VK_NULL_HANDLE;    // to signal when rendering is finished (swapchain)
    VkImageLayout finalLayout = VK_IMAGE_LAYOUT_UNDEFINED; // layout the frame must leave the image in
};

class Presenter {
public:
    virtual ~Presenter() = default;
    virtual VkFormat format() const = 0;
    virtual VkExtent2D extent() const = 0;
    // Gets the next image. `acquired` is signalled when it may be written (window only). False: skip this
    // frame (window minimised or being resized).
    virtual bool acquire(VkSemaphore acquired, PresentTarget& target) = 0;
    // After the frame's commands are submitted: show it (window) or nothing (headless).
    virtual void present(const PresentTarget& target) = 0;
    // Window events; false once the user asked to close.
    virtual bool pollEvents() = 0;
    // Readback of the last presented image as RGBA8 (sRGB-encoded), tightly packed, top row first.
    virtual std::vector<uint8_t> readbackRgba8(const PresentTarget& target) = 0;
    virtual GLFWwindow* window() const { return nullptr; }
    virtual void destroy() = 0;
};

struct WindowOptions {
    uint32_t width = 1280;
    uint32_t height = 720;
    bool vsync = true;
    std::string title = "flarelab";
};

// Headless: a ring of offscreen RGBA8 sRGB images of a fixed size.
std::unique_ptr<Presenter> createHeadlessPresenter(Context& ctx, VkExtent2D extent);
// Window: GLFW must be initialised and the context created with windowInstanceExtensions().
std::unique_ptr<Presenter> createWindowPresenter(Context& ctx, GLFWwindow* window, const WindowOptions& options);

// The instance extensions GLFW needs for a surface; throws when no display can be opened.
std::vector<std::string> windowInstanceExtensions();

} // namespace fl::gpu
