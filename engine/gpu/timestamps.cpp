#include "gpu/timestamps.h"

#include "gpu/vk_check.h"

namespace fl::gpu {

void GpuTimer::init(const Context& ctx) {
    enabled_ = ctx.timestampsSupported;
    if (!enabled_)
        return;
    VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    info.queryCount = kMaxScopes * 2;
    VK_CHECK(vkCreateQueryPool(ctx.device, &info, nullptr, &pool_));
}

void GpuTimer::destroy(const Context& ctx) {
    if (pool_)
        vkDestroyQueryPool(ctx.device, pool_, nullptr);
    pool_ = VK_NULL_HANDLE;
    if (profileFence_)
        vkDestroyFence(ctx.device, profileFence_, nullptr);
    profileFence_ = VK_NULL_HANDLE;
}

void GpuTimer::enableProfiling(const Context& ctx) {
    if (profileFence_)
        return;
    ctx_ = &ctx;
    enabled_ = false; // wall clock instead of timestamps
    VkFenceCreateInfo info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VK_CHECK(vkCreateFence(ctx.device, &info, nullptr, &profileFence_));
}

void GpuTimer::reset(VkCommandBuffer cmd) {
    names_.clear();
    wallMs_.clear();
    outsideMs_ = 0.0;
    mark_ = std::chrono::steady_clock::now();
    if (enabled_)
        vkCmdResetQueryPool(cmd, pool_, 0, kMaxScopes * 2);
}

double GpuTimer::flush(VkCommandBuffer cmd) {
    VK_CHECK(vkEndCommandBuffer(cmd));
    VkCommandBufferSubmitInfo cmdInfo{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cmdInfo.commandBuffer = cmd;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &cmdInfo;
    VK_CHECK(vkQueueSubmit2(ctx_->queue, 1, &submit, profileFence_));
    VK_CHECK(vkWaitForFences(ctx_->device, 1, &profileFence_, VK_TRUE, UINT64_MAX));
    VK_CHECK(vkResetFences(ctx_->device, 1, &profileFence_));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - mark_).count();
    mark_ = now;
    return ms;
}

void GpuTimer::begin(VkCommandBuffer cmd, const std::string& name) {
    if (names_.size() >= kMaxScopes)
        return;
    if (profiling())
        outsideMs_ += flush(cmd);
    open_ = uint32_t(names_.size());
    names_.push_back(name);
    wallMs_.push_back(0.0);
    if (enabled_)
        vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, open_ * 2);
}

void GpuTimer::end(VkCommandBuffer cmd) {
    if (open_ >= names_.size())
        return;
    if (profiling())
        wallMs_[open_] += flush(cmd);
    if (enabled_)
        vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, open_ * 2 + 1);
    open_ = uint32_t(names_.size()); // closed: a second end() is ignored
}

std::vector<GpuTimer::Scope> GpuTimer::read(const Context& ctx) {
    std::vector<Scope> scopes;
    if (names_.empty())
        return scopes;
    if (profiling()) {
        for (size_t i = 0; i < names_.size(); ++i)
            scopes.push_back({names_[i], wallMs_[i]});
        scopes.push_back({kOutsideScopes, outsideMs_});
        return scopes;
    }
    std::vector<uint64_t> ticks(names_.size() * 2, 0);
    if (enabled_)
        VK_CHECK(vkGetQueryPoolResults(ctx.device, pool_, 0, uint32_t(ticks.size()), ticks.size() * sizeof(uint64_t),
                                       ticks.data(), sizeof(uint64_t),
                                       VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    for (size_t i = 0; i < names_.size(); ++i) {
        double ms = double(ticks[2 * i + 1] - ticks[2 * i]) * ctx.timestampPeriodNs * 1e-6;
        scopes.push_back({names_[i], ticks[2 * i + 1] >= ticks[2 * i] ? ms : 0.0});
    }
    return scopes;
}

} // namespace fl::gpu
