#pragma once
// Outputs are written to a temporary name beside the target and renamed into place, so an interrupted run
// never leaves a truncated file under the final name.

#include <filesystem>
#include <functional>

namespace fl {

// Calls write(tempPath), then renames tempPath to `path`. On an exception the temporary file is removed and
// the exception propagates. The folder of `path` is created when missing.
void writeAtomically(const std::filesystem::path& path, const std::function<void(const std::string&)>& write);

} // namespace fl
