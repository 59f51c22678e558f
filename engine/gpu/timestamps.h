#pragma once
// GPU timings per pass with timestamp queries: begin(name)/end() around a pass, results read once the
// frame's fence has signalled. Where the queue has no timestamps, times are reported as zero.

#include "gpu/context.h"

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

    void init(const Context& ctx);
    void destroy(const Context& ctx);
    void reset(VkCommandBuffer cmd); // at the start of the frame's command buffer
    void begin(VkCommandBuffer cmd, const std::string& name);
    void end(VkCommandBuffer cmd);
    // After the frame's fence: reads the results of the frame recorded last into this timer.
    std::vector<Scope> read(const Context& ctx);

private:
    VkQueryPool pool_ = VK_NULL_HANDLE;
    std::vector<std::string> names_;
    uint32_t open_ = 0;
    bool enabled_ = false;
};

} // namespace fl::gpu
