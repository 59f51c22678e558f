#pragma once
// The GPU-assisted tests' environment: a variable set for one scope and restored after it (the test process may
// run under another validation mode), and the debug-info shaders beside the release ones (shaders/CMakeLists.txt).
#include <cstdlib>
#include <filesystem>
#include <string>

namespace fl::test {

class EnvScope {
public:
    EnvScope(const char* name, const std::string& value) : name_(name) {
        if (const char* v = std::getenv(name)) had_ = true, before_ = v;
        setenv(name, value.c_str(), 1);
    }
    ~EnvScope() { had_ ? (void)setenv(name_, before_.c_str(), 1) : (void)unsetenv(name_); }
    EnvScope(const EnvScope&) = delete;
    EnvScope& operator=(const EnvScope&) = delete;

private:
    const char* name_;
    bool had_ = false;
    std::string before_;
};

// build/shaders-debug, beside the build's bin/ (FLARELAB_EXE).
inline std::string debugShaderDir() {
    return (std::filesystem::path(FLARELAB_EXE).parent_path().parent_path() / "shaders-debug").string();
}

} // namespace fl::test
