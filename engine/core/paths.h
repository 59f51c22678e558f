#pragma once
#include <filesystem>

namespace fl {

// Folder of the running executable (build/bin).
std::filesystem::path executableDir();
// Folder of the compiled SPIR-V shaders: $FLARELAB_SHADER_DIR, else <exe>/../shaders.
std::filesystem::path shaderDir();
// The repository's data folders (lenses/, scenes/) found from the executable: $FLARELAB_DATA_DIR, else the
// build's source tree recorded at configure time, else <exe>/../..
std::filesystem::path dataDir();

} // namespace fl
