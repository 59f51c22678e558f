#include "gpu/frame_loop.h"

#include "gpu/vk_check.h"

namespace fl::gpu {

void FrameLoop::init(Context& ctx, Presenter& presenter) {
    ctx_ = &ctx;
    presenter_ = &presenter;
    for (Frame& f : frames_) {
        VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        poolInfo.queueFamilyIndex = ctx.queueFamily;
        // A profiling GpuTimer ends, submits and begins the frame's command buffer again in place.
        poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
        VK_CHECK(vkCreateCommandPool(ctx.device, &poolInfo, nullptr, &f.pool));
        VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        alloc.commandPool = f.pool;
        alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        alloc.commandBufferCount = 1;
        VK_CHECK(vkAllocateCommandBuffers(ctx.device, &alloc, &f.cmd));
        VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        fenceInfo.flags = VK_FENCE_CREATE_SIGNALED_BIT;
        VK_CHECK(vkCreateFence(ctx.device, &fenceInfo, nullptr, &f.fence));
        VkSemaphoreCreateInfo sem{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        VK_CHECK(vkCreateSemaphore(ctx.device, &sem, nullptr, &f.acquired));
        f.timer.init(ctx);
    }
}

void FrameLoop::enableProfiling() {
    for (Frame& f : frames_)
        f.timer.enableProfiling(*ctx_);
}

bool FrameLoop::runFrame(const RecordFn& record, PresentTarget* presented) {
    Frame& f = frames_[frameIndex_];
    VK_CHECK(vkWaitForFences(ctx_->device, 1, &f.fence, VK_TRUE, UINT64_MAX));
    if (f.submitted) {
        lastTimings_ = f.timer.read(*ctx_);
        f.submitted = false;
    }
    PresentTarget target;
    if (!presenter_->acquire(f.acquired, target))
        return false;
    VK_CHECK(vkResetFences(ctx_->device, 1, &f.fence));
    VK_CHECK(vkResetCommandPool(ctx_->device, f.pool, 0));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(f.cmd, &begin));
    f.timer.reset(f.cmd);
    record(f.cmd, target, f.timer);
    VK_CHECK(vkEndCommandBuffer(f.cmd));

    VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    wait.semaphore = target.waitBeforeWriting;
    wait.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    signal.semaphore = target.signalWhenDone;
    signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    VkCommandBufferSubmitInfo cmdInfo{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cmdInfo.commandBuffer = f.cmd;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.waitSemaphoreInfoCount = target.waitBeforeWriting ? 1 : 0;
    submit.pWaitSemaphoreInfos = &wait;
    submit.signalSemaphoreInfoCount = target.signalWhenDone ? 1 : 0;
    submit.pSignalSemaphoreInfos = &signal;
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &cmdInfo;
    VK_CHECK(vkQueueSubmit2(ctx_->queue, 1, &submit, f.fence));
    f.submitted = true;
    presenter_->present(target);
    if (presented)
        *presented = target;
    frameIndex_ = (frameIndex_ + 1) % kFramesInFlight;
    return true;
}

void FrameLoop::waitIdle() {
    vkDeviceWaitIdle(ctx_->device);
    // Collect the timings of the newest submitted frame.
    uint32_t newest = (frameIndex_ + kFramesInFlight - 1) % kFramesInFlight;
    if (frames_[newest].submitted) {
        lastTimings_ = frames_[newest].timer.read(*ctx_);
        frames_[newest].submitted = false;
    }
}

void FrameLoop::destroy() {
    if (!ctx_)
        return;
    vkDeviceWaitIdle(ctx_->device);
    for (Frame& f : frames_) {
        f.timer.destroy(*ctx_);
        vkDestroySemaphore(ctx_->device, f.acquired, nullptr);
        vkDestroyFence(ctx_->device, f.fence, nullptr);
        vkDestroyCommandPool(ctx_->device, f.pool, nullptr);
        f = Frame{};
    }
    ctx_ = nullptr;
}

} // namespace fl::gpu
