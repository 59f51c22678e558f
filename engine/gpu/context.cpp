#include "gpu/context.h"

#include "core/error.h"
#include "gpu/device_support.h"
#include "gpu/vk_check.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace fl::gpu {
namespace {

const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

VKAPI_ATTR VkBool32 VKAPI_CALL debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                             VkDebugUtilsMessageTypeFlagsEXT,
                                             const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* counter = static_cast<ValidationCounter*>(user);
    const bool isError = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    if (isError)
        ++counter->errors;
    else
        ++counter->warnings;
    if (!counter->quiet)
        std::fprintf(stderr, "flarelab: validation %s: %s\n", isError ? "error" : "warning",
                     data->pMessage ? data->pMessage : "(no message)");
    return VK_FALSE;
}

std::string typeName(VkPhysicalDeviceType type) {
    switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
    }
}

int typeRank(VkPhysicalDeviceType type) {
    switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
    default: return 4;
    }
}

bool hasLayer(const char* name) {
    uint32_t count = 0;
    vkEnumerateInstanceLayerProperties(&count, nullptr);
    std::vector<VkLayerProperties> layers(count);
    vkEnumerateInstanceLayerProperties(&count, layers.data());
    return std::any_of(layers.begin(), layers.end(),
                       [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

VkInstance createInstance(const std::vector<std::string>& extensions, bool validate, const ValidationChecks& checks) {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "flarelab";
    app.pEngineName = "flarelab";
    app.apiVersion = VK_API_VERSION_1_3;
    std::vector<const char*> exts;
    for (const std::string& e : extensions)
        exts.push_back(e.c_str());
    std::vector<const char*> layers;
    if (validate) {
        if (!hasLayer(kValidationLayer))
            throw std::runtime_error("validation requested but VK_LAYER_KHRONOS_validation is not installed "
                                     "(Debian package vulkan-validationlayers)");
        layers.push_back(kValidationLayer);
        exts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }
    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    // The layer's optional checks (docs/GPU.md): synchronization validation finds hazards lavapipe forgives
    // (it runs every command in order); GPU-assisted validation instruments the shaders to find reads and
    // writes out of a buffer's bounds.
    std::vector<VkValidationFeatureEnableEXT> enables;
    if (validate && checks.synchronization)
        enables.push_back(VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT);
    if (validate && checks.gpuAssisted) {
        enables.push_back(VK_VALIDATION_FEATURE_ENABLE_GPU_ASSISTED_EXT);
        enables.push_back(VK_VALIDATION_FEATURE_ENABLE_GPU_ASSISTED_RESERVE_BINDING_SLOT_EXT);
    }
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = uint32_t(enables.size());
    features.pEnabledValidationFeatures = enables.data();
    if (!enables.empty()) {
        exts.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
        info.pNext = &features;
    }
    info.pApplicationInfo = &app;
    info.enabledExtensionCount = uint32_t(exts.size());
    info.ppEnabledExtensionNames = exts.data();
    info.enabledLayerCount = uint32_t(layers.size());
    info.ppEnabledLayerNames = layers.data();
    VkInstance instance = VK_NULL_HANDLE;
    VkResult result = vkCreateInstance(&info, nullptr, &instance);
    if (result != VK_SUCCESS)
        throw std::runtime_error(std::string("cannot create a Vulkan instance: ") + vkResultName(result) +
                                 " (is a Vulkan driver installed? Debian: mesa-vulkan-drivers)");
    return instance;
}

std::vector<VkPhysicalDevice> enumerate(VkInstance instance) {
    uint32_t count = 0;
    vkEnumeratePhysicalDevices(instance, &count, nullptr);
    std::vector<VkPhysicalDevice> devices(count);
    vkEnumeratePhysicalDevices(instance, &count, devices.data());
    return devices;
}

PhysicalDeviceInfo describe(VkPhysicalDevice device, uint32_t index) {
    VkPhysicalDevicePushDescriptorPropertiesKHR push{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PUSH_DESCRIPTOR_PROPERTIES_KHR};
    VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
    driver.pNext = &push;
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props.pNext = &driver;
    vkGetPhysicalDeviceProperties2(device, &props);
    PhysicalDeviceInfo info;
    info.index = index;
    info.name = props.properties.deviceName;
    info.driverName = driver.driverName;
    info.driverInfo = driver.driverInfo;
    info.typeName = typeName(props.properties.deviceType);
    info.apiVersion = props.properties.apiVersion;
    info.maxPushDescriptors = push.maxPushDescriptors;
    info.missing = props.properties.apiVersion >= VK_API_VERSION_1_3 ? missingNeeds(deviceNeeds(device)) : "Vulkan 1.3";
    info.suitable = info.missing.empty();
    return info;
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

uint32_t chooseDevice(const std::vector<VkPhysicalDevice>& devices, const std::string& selector) {
    std::vector<PhysicalDeviceInfo> infos;
    for (uint32_t i = 0; i < devices.size(); ++i)
        infos.push_back(describe(devices[i], i));
    if (!selector.empty()) {
        char* end = nullptr;
        long index = std::strtol(selector.c_str(), &end, 10);
        bool isIndex = end && *end == 0;
        for (const PhysicalDeviceInfo& info : infos) {
            bool match = isIndex ? long(info.index) == index
                                 : lower(info.name).find(lower(selector)) != std::string::npos;
            if (match) {
                if (!info.suitable)
                    throwUserError("--device " + selector + ": " + info.name + " lacks " + info.missing +
                                   " (docs/GPU.md lists what each GPU has)");
                return info.index;
            }
        }
        std::string names;
        for (const PhysicalDeviceInfo& info : infos)
            names += "\n  " + std::to_string(info.index) + ": " + info.name;
        throwUserError("--device " + selector + ": no such device; devices are:" + names);
    }
    int best = -1;
    for (const PhysicalDeviceInfo& info : infos) {
        if (!info.suitable)
            continue;
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(devices[info.index], &p);
        if (best < 0) {
            best = int(info.index);
            continue;
        }
        VkPhysicalDeviceProperties q;
        vkGetPhysicalDeviceProperties(devices[best], &q);
        if (typeRank(p.deviceType) < typeRank(q.deviceType))
            best = int(info.index);
    }
    if (best < 0) {
        std::string lacks;
        for (const PhysicalDeviceInfo& info : infos) lacks += "\n  " + info.name + " lacks " + info.missing;
        throw std::runtime_error("no Vulkan device has what Flarelab needs (docs/GPU.md):" + lacks);
    }
    return uint32_t(best);
}

} // namespace

ValidationChecks validationChecksFromEnvironment() {
    ValidationChecks checks;
    const char* env = std::getenv("FLARELAB_VALIDATE_CHECKS");
    if (!env) return checks;
    std::string text = env, item;
    for (size_t start = 0; start <= text.size();) {
        size_t end = text.find(',', start);
        if (end == std::string::npos) end = text.size();
        item = text.substr(start, end - start);
        if (item == "sync") checks.synchronization = true;
        else if (item == "gpuav") checks.gpuAssisted = true;
        else if (!item.empty() && item != "none")
            throwUserError("FLARELAB_VALIDATE_CHECKS='" + text + "': unknown check '" + item +
                           "' (expected a comma-separated list of sync, gpuav, or none)");
        start = end + 1;
    }
    return checks;
}

bool validationRequestedByEnvironment() {
    const char* env = std::getenv("FLARELAB_VALIDATE");
    return env && (std::strcmp(env, "1") == 0 || std::strcmp(env, "true") == 0);
}

void createContext(Context& ctx, const ContextOptions& options) {
    ctx.validationEnabled = options.validate;
    const ValidationChecks checks = options.validate ? validationChecksFromEnvironment() : ValidationChecks{};
    ctx.validationChecks = checks;
    ctx.instance = createInstance(options.instanceExtensions, options.validate, checks);
    if (options.validate) {
        VkDebugUtilsMessengerCreateInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
        info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                           VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                           VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
        info.pfnUserCallback = debugCallback;
        info.pUserData = ctx.validation.get();
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(ctx.instance, "vkCreateDebugUtilsMessengerEXT"));
        VK_CHECK(create(ctx.instance, &info, nullptr, &ctx.messenger));
    }

    std::vector<VkPhysicalDevice> devices = enumerate(ctx.instance);
    if (devices.empty())
        throw std::runtime_error("no Vulkan device found (Debian: install mesa-vulkan-drivers for lavapipe)");
    ctx.physicalDevice = devices[chooseDevice(devices, options.deviceSelector)];
    vkGetPhysicalDeviceProperties(ctx.physicalDevice, &ctx.properties);
    vkGetPhysicalDeviceMemoryProperties(ctx.physicalDevice, &ctx.memoryProperties);
    const PhysicalDeviceInfo chosen = describe(ctx.physicalDevice, 0);
    ctx.driverName = chosen.driverName;
    ctx.maxPushDescriptors = chosen.maxPushDescriptors;

    uint32_t familyCount = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(ctx.physicalDevice, &familyCount, nullptr);
    std::vector<VkQueueFamilyProperties> families(familyCount);
    vkGetPhysicalDeviceQueueFamilyProperties(ctx.physicalDevice, &familyCount, families.data());
    bool found = false;
    for (uint32_t i = 0; i < familyCount; ++i) {
        if ((families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) && (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT)) {
            ctx.queueFamily = i;
            ctx.timestampsSupported = families[i].timestampValidBits > 0;
            found = true;
            break;
        }
    }
    if (!found)
        throw std::runtime_error("the Vulkan device has no graphics+compute queue");
    ctx.timestampPeriodNs = ctx.properties.limits.timestampPeriod;

    float priority = 1.0f;
    VkDeviceQueueCreateInfo queueInfo{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queueInfo.queueFamilyIndex = ctx.queueFamily;
    queueInfo.queueCount = 1;
    queueInfo.pQueuePriorities = &priority;

    VkPhysicalDeviceFeatures supported{};
    vkGetPhysicalDeviceFeatures(ctx.physicalDevice, &supported);
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    f12.pNext = &f13;
    f13.dynamicRendering = VK_TRUE;
    f13.synchronization2 = VK_TRUE;
    f13.maintenance4 = VK_TRUE; // required by Vulkan 1.3; SPIR-V 1.6 compute shaders use LocalSizeId
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    features.pNext = &f12;
    features.features.fillModeNonSolid = VK_TRUE; // chooseDevice took a device with deviceNeeds met
    features.features.samplerAnisotropy = supported.samplerAnisotropy;
    features.features.depthClamp = supported.depthClamp;
    ctx.depthClampSupported = supported.depthClamp;

    std::vector<const char*> deviceExtensions = {VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
    if (options.presentation)
        deviceExtensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);

    VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    info.pNext = &features;
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queueInfo;
    info.enabledExtensionCount = uint32_t(deviceExtensions.size());
    info.ppEnabledExtensionNames = deviceExtensions.data();
    VkResult result = vkCreateDevice(ctx.physicalDevice, &info, nullptr, &ctx.device);
    if (result != VK_SUCCESS)
        throw std::runtime_error(std::string("cannot create the Vulkan device on ") + ctx.properties.deviceName +
                                 ": " + vkResultName(result));
    vkGetDeviceQueue(ctx.device, ctx.queueFamily, 0, &ctx.queue);
    ctx.cmdPushDescriptorSet = reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(
        vkGetDeviceProcAddr(ctx.device, "vkCmdPushDescriptorSetKHR"));

    if (checks.gpuAssisted) ctx.descriptorArena = std::make_unique<DescriptorArena>();

    VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    poolInfo.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT | VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    poolInfo.queueFamilyIndex = ctx.queueFamily;
    VK_CHECK(vkCreateCommandPool(ctx.device, &poolInfo, nullptr, &ctx.transientPool));

    // Test hook: one deliberately invalid call, so tests can prove that a validation message fails a run.
    if (ctx.validationEnabled && std::getenv("FLARELAB_TEST_VALIDATION_ERROR")) {
        VkSamplerCreateInfo bad{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
        bad.mipLodBias = ctx.properties.limits.maxSamplerLodBias * 2.0f + 100.0f; // VUID-...-mipLodBias-01069
        VkSampler sampler = VK_NULL_HANDLE;
        vkCreateSampler(ctx.device, &bad, nullptr, &sampler);
        if (sampler)
            vkDestroySampler(ctx.device, sampler, nullptr);
    }
}

void destroyContext(Context& ctx) {
    if (ctx.device) {
        vkDeviceWaitIdle(ctx.device);
        vkDestroyCommandPool(ctx.device, ctx.transientPool, nullptr);
        if (ctx.descriptorArena) ctx.descriptorArena->destroy(ctx.device);
        ctx.descriptorArena.reset();
        vkDestroyDevice(ctx.device, nullptr);
    }
    if (ctx.messenger) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(ctx.instance, "vkDestroyDebugUtilsMessengerEXT"));
        destroy(ctx.instance, ctx.messenger, nullptr);
    }
    if (ctx.instance)
        vkDestroyInstance(ctx.instance, nullptr);
    ctx.device = VK_NULL_HANDLE;
    ctx.messenger = VK_NULL_HANDLE;
    ctx.instance = VK_NULL_HANDLE;
}

std::vector<PhysicalDeviceInfo> listPhysicalDevices() {
    VkInstance instance = createInstance({}, false, {});
    std::vector<PhysicalDeviceInfo> infos;
    std::vector<VkPhysicalDevice> devices = enumerate(instance);
    for (uint32_t i = 0; i < devices.size(); ++i)
        infos.push_back(describe(devices[i], i));
    vkDestroyInstance(instance, nullptr);
    return infos;
}

} // namespace fl::gpu
