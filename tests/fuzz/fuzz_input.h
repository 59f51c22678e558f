#pragma once
// Shared by the fuzz targets: the input as a file (the readers take paths, as the program does),
// and the rule of every target: a UserError is the expected answer to a bad file; anything else
// escapes and is a finding (an uncaught exception aborts, a sanitizer report or a crash ends the
// run).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace fl::fuzz {

// A file holding the input, named `name` in a folder of this process (under /dev/shm when it
// exists, so that a million runs do not write to disk). The same path every run.
inline std::string inputFile(const uint8_t* data, size_t size, const std::string& name) {
    static const std::filesystem::path dir = [] {
        std::filesystem::path base = std::filesystem::exists("/dev/shm")
                                         ? "/dev/shm"
                                         : std::filesystem::temp_directory_path();
        std::filesystem::path d = base / ("flarelab-fuzz-" + std::to_string(getpid()));
        std::filesystem::create_directories(d);
        return d;
    }();
    const std::filesystem::path path = dir / name;
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f)
        std::abort();
    if (size && std::fwrite(data, 1, size, f) != size)
        std::abort();
    std::fclose(f);
    return path.string();
}

} // namespace fl::fuzz
