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
}

void GpuTimer::reset(VkCommandBuffer cmd) {
    names_.clear();
    if (enabled_)
        vkCmdResetQueryPool(cmd, pool_, 0, kMaxScopes * 2);
}

void GpuTimer::begin(VkCommandBuffer cmd, const std::string& name) {
    if (names_.size() >= kMaxScopes)
        return;
    open_ = uint32_t(names_.size());
    names_.push_back(name);
    if (enabled_)
        vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, open_ * 2);
}

void GpuTimer::end(VkCommandBuffer cmd) {
    if (enabled_ && open_ < names_.size())
        vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, open_ * 2 + 1);
}

std::vector<GpuTimer::Scope> GpuTimer::read(const Context& ctx) {
    std::vector<Scope> scopes;
    if (names_.empty())
        return scopes;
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
