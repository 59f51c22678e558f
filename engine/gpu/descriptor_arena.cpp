#include "gpu/descriptor_arena.h"

#include "gpu/vk_check.h"

#include <iterator>

namespace fl::gpu {

VkDescriptorPool DescriptorArena::newPool(VkDevice device) {
    constexpr uint32_t kSets = 1024, kEach = 16 * kSets; // the flare's passes bind up to 17 descriptors a set
    const VkDescriptorPoolSize sizes[] = {
        {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, kEach},         {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kEach},
        {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kEach}, {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kEach},
        {VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, kEach},          {VK_DESCRIPTOR_TYPE_SAMPLER, kEach}};
    VkDescriptorPoolCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    info.maxSets = kSets;
    info.poolSizeCount = uint32_t(std::size(sizes));
    info.pPoolSizes = sizes;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    VK_CHECK(vkCreateDescriptorPool(device, &info, nullptr, &pool));
    pools_.push_back(pool);
    return pool;
}

VkDescriptorSet DescriptorArena::write(VkDevice device, VkDescriptorSetLayout layout,
                                       const std::vector<VkWriteDescriptorSet>& writes) {
    std::lock_guard<std::mutex> lock(mutex_);
    VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    alloc.descriptorSetCount = 1;
    alloc.pSetLayouts = &layout;
    VkDescriptorSet set = VK_NULL_HANDLE;
    alloc.descriptorPool = pools_.empty() ? newPool(device) : pools_.back();
    VkResult result = vkAllocateDescriptorSets(device, &alloc, &set);
    if (result == VK_ERROR_OUT_OF_POOL_MEMORY || result == VK_ERROR_FRAGMENTED_POOL) {
        alloc.descriptorPool = newPool(device);
        result = vkAllocateDescriptorSets(device, &alloc, &set);
    }
    VK_CHECK(result);
    std::vector<VkWriteDescriptorSet> w = writes;
    for (VkWriteDescriptorSet& x : w)
        x.dstSet = set;
    vkUpdateDescriptorSets(device, uint32_t(w.size()), w.data(), 0, nullptr);
    return set;
}

void DescriptorArena::destroy(VkDevice device) {
    for (VkDescriptorPool pool : pools_)
        vkDestroyDescriptorPool(device, pool, nullptr);
    pools_.clear();
}

} // namespace fl::gpu
