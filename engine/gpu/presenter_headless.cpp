#include "gpu/presenter.h"

#include "gpu/resources.h"

namespace fl::gpu {
namespace {

class HeadlessPresenter final : public Presenter {
public:
    HeadlessPresenter(Context& ctx, VkExtent2D extent) : ctx_(ctx), extent_(extent) {
        image_ = createImage2D(ctx, extent, kFormat,
                               VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    }
    VkFormat format() const override { return kFormat; }
    VkExtent2D extent() const override { return extent_; }
    bool acquire(VkSemaphore, PresentTarget& target) override {
        target = {};
        target.image = image_.image;
        target.view = image_.view;
        target.format = kFormat;
        target.extent = extent_;
        target.finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        return true;
    }
    void present(const PresentTarget&) override {}
    bool pollEvents() override { return true; }
    std::vector<uint8_t> readbackRgba8(const PresentTarget& target) override {
        vkQueueWaitIdle(ctx_.queue);
        return readbackImage(ctx_, target.image, target.finalLayout, extent_, 4);
    }
    void destroy() override { destroyImage(ctx_, image_); }

private:
    static constexpr VkFormat kFormat = VK_FORMAT_R8G8B8A8_SRGB;
    Context& ctx_;
    VkExtent2D extent_;
    Image image_;
};

} // namespace

std::unique_ptr<Presenter> createHeadlessPresenter(Context& ctx, VkExtent2D extent) {
    return std::make_unique<HeadlessPresenter>(ctx, extent);
}

} // namespace fl::gpu
