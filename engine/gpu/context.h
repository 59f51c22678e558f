#pragma once
// The Vulkan instance, the chosen physical device, the logical device and its one queue, and the validation
// messenger. One owner (whoever calls createContext), destroyed last, after every object made from it.

#include "gpu/descriptor_arena.h"

#include <vulkan/vulkan.h>

#include <atomic>
#include <memory>
#include <string>
#include <vector>

namespace fl::gpu {

// The validation layer's optional checks, chosen by FLARELAB_VALIDATE_CHECKS (a comma-separated list of
// "sync" and "gpuav") wherever validation is on: the contract of the GPUs lavapipe cannot stand for.
struct ValidationChecks {
    bool synchronization = false; // VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT
    bool gpuAssisted = false;     // VK_VALIDATION_FEATURE_ENABLE_GPU_ASSISTED_EXT (bounds of every buffer access)
};

// Throws a user error naming the variable for an unknown check.
ValidationChecks validationChecksFromEnvironment();

struct ContextOptions {
    bool validate = false;          // Khronos validation layer + debug messenger
    std::string deviceSelector;     // "" = prefer discrete; else an index or a case-insensitive name part
    std::vector<std::string> instanceExtensions; // e.g. the window system's surface extensions
    bool presentation = false;      // needs VK_KHR_swapchain
};

struct PhysicalDeviceInfo {
    uint32_t index = 0;
    std::string name;
    std::string driverName;
    std::string driverInfo;
    std::string typeName;
    uint32_t apiVersion = 0;
    uint32_t maxPushDescriptors = 0; // VkPhysicalDevicePushDescriptorPropertiesKHR
    bool suitable = false; // Vulkan 1.3 with everything deviceNeeds lists (gpu/device_support.h)
    std::string missing;   // else what it lacks, by name
};

// Counts validation messages of warning or error severity (and prints them). Shared by the messenger.
struct ValidationCounter {
    std::atomic<uint32_t> warnings{0};
    std::atomic<uint32_t> errors{0};
    std::atomic<bool> quiet{false}; // tests that provoke errors on purpose silence the printout
    uint32_t total() const { return warnings + errors; }
};

struct Context {
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkPhysicalDevice physicalDevice = VK_NULL_HANDLE;
    VkPhysicalDeviceProperties properties{};
    VkPhysicalDeviceMemoryProperties memoryProperties{};
    VkDevice device = VK_NULL_HANDLE;
    uint32_t queueFamily = 0;
    VkQueue queue = VK_NULL_HANDLE;
    VkCommandPool transientPool = VK_NULL_HANDLE; // for one-shot uploads and readbacks
    bool validationEnabled = false;
    ValidationChecks validationChecks; // the optional checks on, where validation is
    std::string driverName;
    std::unique_ptr<ValidationCounter> validation = std::make_unique<ValidationCounter>();
    float timestampPeriodNs = 1.0f;
    bool timestampsSupported = false;
    bool depthClampSupported = false;
    PFN_vkCmdPushDescriptorSetKHR cmdPushDescriptorSet = nullptr; // device-level: one per device
    uint32_t maxPushDescriptors = 0; // VkPhysicalDevicePushDescriptorPropertiesKHR: every pipeline's set 0 is pushed
    // Under GPU-assisted validation set 0 is bound from here instead of pushed (gpu/descriptor_arena.h).
    std::unique_ptr<DescriptorArena> descriptorArena;
};

// True when --validate was not given but FLARELAB_VALIDATE=1 is set.
bool validationRequestedByEnvironment();

// Throws std::runtime_error with a clear message (no device, missing layer, unknown selector).
void createContext(Context& ctx, const ContextOptions& options);
void destroyContext(Context& ctx);

// Lists the physical devices without creating a logical device.
std::vector<PhysicalDeviceInfo> listPhysicalDevices();

} // namespace fl::gpu
