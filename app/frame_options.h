#pragma once
// Options shared by `capture`, `view` (and later `render`): one definition so they never drift apart.

#include "render/renderer.h"

#include <CLI/CLI.hpp>
#include <string>

namespace fl::app {

struct FrameOptions {
    uint32_t width = 1280;
    uint32_t height = 720;
    std::string out;
    std::string device;
    bool validate = false;
    double ev100 = 15.0;         // sunny 16: f/16, 1/125 s, ISO 100
    std::string tonemap = "pbr-neutral";
};

void addFrameOptions(CLI::App* cmd, FrameOptions& options);
render::Tonemapper parseTonemapper(const std::string& name);

} // namespace fl::app
