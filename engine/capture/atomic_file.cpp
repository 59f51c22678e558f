#include "capture/atomic_file.h"

#include "core/error.h"

#include <unistd.h>

namespace fl {

void writeAtomically(const std::filesystem::path& path, const std::function<void(const std::string&)>& write) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (path.has_parent_path())
        fs::create_directories(path.parent_path(), ec);
    // Keep the extension last: some writers (OpenEXR, stb) do not care, but tools that inspect do.
    fs::path temp = path.parent_path() /
                    ("." + path.stem().string() + ".tmp" + std::to_string(getpid()) + path.extension().string());
    try {
        write(temp.string());
        fs::rename(temp, path);
    } catch (...) {
        fs::remove(temp, ec);
        throw;
    }
}

} // namespace fl
