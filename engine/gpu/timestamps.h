#pragma once
// GPU timings per pass with timestamp queries: begin(name)/end() around a pass, results read once the
// frame's fence has signalled. Where the queue has no timestamps, times are reported as zero.
//
// Profiling (enableProfiling): every scope is submitted on its own and waited for, and its time is the wall
// clock from the end of the previous submission to its own fence. lavapipe writes timestamps after compute
// dispatches without waiting for them, so there only this mode splits a frame honestly. The work recorded
// between scopes is submitted too and reported as the scope kOutsideScopes; the part after the last scope is
// the caller's (the frame's own submission). The command buffer must come from a pool that allows resetting
// single buffers (it is ended, submitted and begun again in place), and no scope may begin or end inside a
// render pass instance.

#include "gpu/context.h"

#include <chrono>
#include <string>
#include <vector>

namespace fl::gpu {

class GpuTimer {
public:
    struct Scope {
        std::string name;
        double milliseconds = 0.0;
    };
    static constexpr uint32_t kMaxScopes = 32;
    static constexpr const char* kOutsideScopes = "(between passes)";

    void init(const Context& ctx);
    void destroy(const Context& ctx);
    // Wall-clock profiling from now on (timestamps off); see the header comment.
    void enableProfiling(const Context& ctx);
    bool profiling() const { return profileFence_ != VK_NULL_HANDLE; }
    void reset(VkCommandBuffer cmd); // at the start of the frame's command buffer
    void begin(VkCommandBuffer cmd, const std::string& name);
    void end(VkCommandBuffer cmd);
    // After the frame's fence: reads the results of the frame recorded last into this timer.
    std::vector<Scope> read(const Context& ctx);

private:
    double flush(VkCommandBuffer cmd); // profiling: submits what is recorded, waits, begins again; ms since last

    VkQueryPool pool_ = VK_NULL_HANDLE;
    std::vector<std::string> names_;
    uint32_t open_ = 0;
    bool enabled_ = false;
    // Profiling
    const Context* ctx_ = nullptr;
    VkFence profileFence_ = VK_NULL_HANDLE;
    std::vector<double> wallMs_;
    double outsideMs_ = 0.0;
    std::chrono::steady_clock::time_point mark_;
};

} // namespace fl::gpu
