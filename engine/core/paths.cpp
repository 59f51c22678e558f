#include "core/paths.h"

#include <cstdlib>
#include <unistd.h>

namespace fl {

std::filesystem::path executableDir() {
    char buffer[4096];
    ssize_t n = readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
    if (n <= 0)
        return std::filesystem::current_path();
    buffer[n] = 0;
    return std::filesystem::path(buffer).parent_path();
}

std::filesystem::path shaderDir() {
    if (const char* env = std::getenv("FLARELAB_SHADER_DIR"); env && *env)
        return env;
    return executableDir().parent_path() / "shaders";
}

std::filesystem::path dataDir() {
    if (const char* env = std::getenv("FLARELAB_DATA_DIR"); env && *env)
        return env;
#ifdef FLARELAB_SOURCE_DIR
    if (std::filesystem::exists(std::filesystem::path(FLARELAB_SOURCE_DIR) / "lenses"))
        return FLARELAB_SOURCE_DIR;
#endif
    return executableDir().parent_path().parent_path();
}

} // namespace fl
