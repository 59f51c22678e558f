#include "commands.h"

#include "gpu/context.h"

#include <cstdio>

namespace fl::app {

void registerDevicesCommand(CLI::App& app) {
    CLI::App* cmd = app.add_subcommand("devices", "List the Vulkan devices and their drivers");
    cmd->callback([] {
        std::vector<gpu::PhysicalDeviceInfo> devices = gpu::listPhysicalDevices();
        for (const gpu::PhysicalDeviceInfo& d : devices)
            std::printf("%u: %s [%s] driver %s (%s), Vulkan %u.%u.%u%s%s%s\n", d.index, d.name.c_str(),
                        d.typeName.c_str(), d.driverName.c_str(), d.driverInfo.c_str(),
                        VK_API_VERSION_MAJOR(d.apiVersion), VK_API_VERSION_MINOR(d.apiVersion),
                        VK_API_VERSION_PATCH(d.apiVersion), d.suitable ? "" : " (unsuitable: lacks ",
                        d.missing.c_str(), d.suitable ? "" : ")");
        if (devices.empty())
            std::printf("no Vulkan devices\n");
    });
}

} // namespace fl::app
