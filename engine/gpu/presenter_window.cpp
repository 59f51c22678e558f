#include "gpu/presenter.h"

#include "gpu/resources.h"
#include "gpu/vk_check.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <algorithm>
#include <stdexcept>

namespace fl::gpu {

std::vector<std::string> windowInstanceExtensions() {
    uint32_t count = 0;
    const char** names = glfwGetRequiredInstanceExtensions(&count);
    if (!names)
        throw std::runtime_error("GLFW cannot create Vulkan surfaces here (no Vulkan loader or display)");
    return std::vector<std::string>(names, names + count);
}

namespace {

class WindowPresenter final : public Presenter {
public:
    WindowPresenter(Context& ctx, GLFWwindow* window, const WindowOptions& options)
        : ctx_(ctx), window_(window), vsync_(options.vsync) {
        VK_CHECK(glfwCreateWindowSurface(ctx.instance, window, nullptr, &surface_));
        VkBool32 supported = VK_FALSE;
        vkGetPhysicalDeviceSurfaceSupportKHR(ctx.physicalDevice, ctx.queueFamily, surface_, &supported);
        if (!supported)
            throw std::runtime_error("the chosen Vulkan device cannot present to this window");
        chooseFormat();
        createSwapchain();
    }

    VkFormat format() const override { return format_.format; }
    VkExtent2D extent() const override { return extent_; }

    bool acquire(VkSemaphore acquired, PresentTarget& target) override {
        int width = 0, height = 0;
        glfwGetFramebufferSize(window_, &width, &height);
        if (width == 0 || height == 0)
            return false; // minimised: draw nothing until it comes back
        if (uint32_t(width) != extent_.width || uint32_t(height) != extent_.height || outOfDate_)
            recreate();
        uint32_t index = 0;
        VkResult result = vkAcquireNextImageKHR(ctx_.device, swapchain_, UINT64_MAX, acquired, VK_NULL_HANDLE, &index);
        if (result == VK_ERROR_OUT_OF_DATE_KHR) {
            outOfDate_ = true;
            return false;
        }
        if (result != VK_SUBOPTIMAL_KHR)
            VK_CHECK(result);
        target = {};
        target.image = images_[index];
        target.view = views_[index];
        target.format = format_.format;
        target.extent = extent_;
        target.index = index;
        target.waitBeforeWriting = acquired;
        target.signalWhenDone = renderFinished_[index];
        target.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
        return true;
    }

    void present(const PresentTarget& target) override {
        VkPresentInfoKHR info{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
        info.waitSemaphoreCount = 1;
        info.pWaitSemaphores = &target.signalWhenDone;
        info.swapchainCount = 1;
        info.pSwapchains = &swapchain_;
        info.pImageIndices = &target.index;
        VkResult result = vkQueuePresentKHR(ctx_.queue, &info);
        if (result == VK_ERROR_OUT_OF_DATE_KHR || result == VK_SUBOPTIMAL_KHR)
            outOfDate_ = true;
        else
            VK_CHECK(result);
    }

    bool pollEvents() override {
        glfwPollEvents();
        return !glfwWindowShouldClose(window_);
    }

    std::vector<uint8_t> readbackRgba8(const PresentTarget& target) override {
        vkQueueWaitIdle(ctx_.queue);
        std::vector<uint8_t> bytes = readbackImage(ctx_, target.image, target.finalLayout, extent_, 4);
        if (format_.format == VK_FORMAT_B8G8R8A8_SRGB || format_.format == VK_FORMAT_B8G8R8A8_UNORM)
            for (size_t i = 0; i + 3 < bytes.size(); i += 4)
                std::swap(bytes[i], bytes[i + 2]);
        return bytes;
    }

    GLFWwindow* window() const override { return window_; }

    void destroy() override {
        vkDeviceWaitIdle(ctx_.device);
        destroySwapchain();
        vkDestroySurfaceKHR(ctx_.instance, surface_, nullptr);
    }

private:
    void chooseFormat() {
        uint32_t count = 0;
        vkGetPhysicalDeviceSurfaceFormatsKHR(ctx_.physicalDevice, surface_, &count, nullptr);
        std::vector<VkSurfaceFormatKHR> formats(count);
        vkGetPhysicalDeviceSurfaceFormatsKHR(ctx_.physicalDevice, surface_, &count, formats.data());
        if (formats.empty())
            throw std::runtime_error("the window surface offers no formats");
        format_ = formats[0];
        for (const VkSurfaceFormatKHR& f : formats)
            if ((f.format == VK_FORMAT_B8G8R8A8_SRGB || f.format == VK_FORMAT_R8G8B8A8_SRGB) &&
                f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) {
                format_ = f;
                break;
            }
    }

    void createSwapchain() {
        VkSurfaceCapabilitiesKHR caps;
        VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx_.physicalDevice, surface_, &caps));
        int width = 0, height = 0;
        glfwGetFramebufferSize(window_, &width, &height);
        extent_ = caps.currentExtent;
        if (extent_.width == UINT32_MAX) {
            extent_.width = std::clamp(uint32_t(width), caps.minImageExtent.width, caps.maxImageExtent.width);
            extent_.height = std::clamp(uint32_t(height), caps.minImageExtent.height, caps.maxImageExtent.height);
        }
        uint32_t modeCount = 0;
        vkGetPhysicalDeviceSurfacePresentModesKHR(ctx_.physicalDevice, surface_, &modeCount, nullptr);
        std::vector<VkPresentModeKHR> modes(modeCount);
        vkGetPhysicalDeviceSurfacePresentModesKHR(ctx_.physicalDevice, surface_, &modeCount, modes.data());
        VkPresentModeKHR mode = VK_PRESENT_MODE_FIFO_KHR;
        if (!vsync_) {
            for (VkPresentModeKHR m : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR})
                if (std::find(modes.begin(), modes.end(), m) != modes.end()) {
                    mode = m;
                    break;
                }
        }
        uint32_t imageCount = std::max(caps.minImageCount + 1, 3u);
        if (caps.maxImageCount)
            imageCount = std::min(imageCount, caps.maxImageCount);
        VkImageUsageFlags usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
        if (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT)
            usage |= VK_IMAGE_USAGE_TRANSFER_SRC_BIT; // screenshots and the window test's readback
        VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
        info.surface = surface_;
        info.minImageCount = imageCount;
        info.imageFormat = format_.format;
        info.imageColorSpace = format_.colorSpace;
        info.imageExtent = extent_;
        info.imageArrayLayers = 1;
        info.imageUsage = usage;
        info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
        info.preTransform = caps.currentTransform;
        info.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
        info.presentMode = mode;
        info.clipped = VK_TRUE;
        VK_CHECK(vkCreateSwapchainKHR(ctx_.device, &info, nullptr, &swapchain_));
        uint32_t count = 0;
        vkGetSwapchainImagesKHR(ctx_.device, swapchain_, &count, nullptr);
        images_.resize(count);
        vkGetSwapchainImagesKHR(ctx_.device, swapchain_, &count, images_.data());
        views_.resize(count);
        renderFinished_.resize(count);
        for (uint32_t i = 0; i < count; ++i) {
            VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
            view.image = images_[i];
            view.viewType = VK_IMAGE_VIEW_TYPE_2D;
            view.format = format_.format;
            view.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
            VK_CHECK(vkCreateImageView(ctx_.device, &view, nullptr, &views_[i]));
            VkSemaphoreCreateInfo sem{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
            VK_CHECK(vkCreateSemaphore(ctx_.device, &sem, nullptr, &renderFinished_[i]));
        }
        outOfDate_ = false;
    }

    void destroySwapchain() {
        for (VkImageView v : views_)
            vkDestroyImageView(ctx_.device, v, nullptr);
        for (VkSemaphore s : renderFinished_)
            vkDestroySemaphore(ctx_.device, s, nullptr);
        views_.clear();
        renderFinished_.clear();
        images_.clear();
        if (swapchain_)
            vkDestroySwapchainKHR(ctx_.device, swapchain_, nullptr);
        swapchain_ = VK_NULL_HANDLE;
    }

    void recreate() {
        vkDeviceWaitIdle(ctx_.device);
        destroySwapchain();
        createSwapchain();
    }

    Context& ctx_;
    GLFWwindow* window_;
    bool vsync_;
    VkSurfaceKHR surface_ = VK_NULL_HANDLE;
    VkSurfaceFormatKHR format_{};
    VkExtent2D extent_{};
    VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
    std::vector<VkImage> images_;
    std::vector<VkImageView> views_;
    std::vector<VkSemaphore> renderFinished_;
    bool outOfDate_ = false;
};

} // namespace

std::unique_ptr<Presenter> createWindowPresenter(Context& ctx, GLFWwindow* window, const WindowOptions& options) {
    return std::make_unique<WindowPresenter>(ctx, window, options);
}

} // namespace fl::gpu
