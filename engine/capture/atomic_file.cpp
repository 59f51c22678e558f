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
        // A folder that cannot be written (full disk, no permission) is the user's to fix: a UserError
        // naming the file, never a filesystem_error, and never a half-written file under the final name.
        fs::rename(temp, path, ec);
        if (ec) throwUserError(path.string(), 0, "cannot write (" + ec.message() + ")");
    } catch (...) {
        fs::remove(temp, ec);
        throw;
    }
}

} // namespace fl
