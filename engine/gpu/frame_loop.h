#pragma once
// Frames in flight: a command buffer, a fence and an acquire semaphore per frame, submitted against whatever
// Presenter is in use. The caller records the frame's commands into the callback.

#include "gpu/presenter.h"
#include "gpu/timestamps.h"

#include <array>
#include <functional>

namespace fl::gpu {

class FrameLoop {
public:
    static constexpr uint32_t kFramesInFlight = 2;
    using RecordFn = std::function<void(VkCommandBuffer, const PresentTarget&, GpuTimer&)>;

    void init(Context& ctx, Presenter& presenter);
    // Acquires, records, submits and presents one frame. False when the frame was skipped (minimised).
    // `presented` receives the target (for a readback after waitIdle()).
    bool runFrame(const RecordFn& record, PresentTarget* presented = nullptr);
    void waitIdle();
    // Every timed scope submitted on its own and waited for (GpuTimer::enableProfiling): wall times per pass.
    void enableProfiling();
    void destroy();
    // Timings of the most recently completed frame (ms per named scope).
    const std::vector<GpuTimer::Scope>& lastTimings() const { return lastTimings_; }

private:
    struct Frame {
        VkCommandPool pool = VK_NULL_HANDLE;
        VkCommandBuffer cmd = VK_NULL_HANDLE;
        VkFence fence = VK_NULL_HANDLE;
        VkSemaphore acquired = VK_NULL_HANDLE;
        GpuTimer timer;
        bool submitted = false;
    };
    Context* ctx_ = nullptr;
    Presenter* presenter_ = nullptr;
    std::array<Frame, kFramesInFlight> frames_;
    uint32_t frameIndex_ = 0;
    std::vector<GpuTimer::Scope> lastTimings_;
};

} // namespace fl::gpu
