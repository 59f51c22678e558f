#pragma once
// Image files: OpenEXR (linear HDR, multi-layer, half or float, string attributes) and PNG (8-bit sRGB).
// Every writer goes through writeAtomically.

#include <map>
#include <string>
#include <vector>

namespace fl {

struct ExrLayer {
    std::string name;    // "" = the default layer (channels R, G, B, A); else channels name.R, name.G, ...
    const float* rgba;   // width * height * 4 floats, top row first
};

enum class ExrPixelType { Half, Float };

// Throws UserError when the file cannot be written (naming the path).
void writeExr(const std::string& path, int width, int height, const std::vector<ExrLayer>& layers,
              const std::map<std::string, std::string>& attributes, ExrPixelType type = ExrPixelType::Half);

struct ExrImage {
    int width = 0;
    int height = 0;
    std::vector<std::string> layers;                 // "" for the default layer
    std::map<std::string, std::vector<float>> rgba;  // per layer, RGBA float (missing channels: 0, A: 1)
    std::map<std::string, std::string> attributes;   // string attributes
};

// Throws UserError "path: ..." for a missing or unreadable file.
ExrImage readExr(const std::string& path);

// rgba8: width * height * 4 bytes, top row first, sRGB-encoded.
void writePng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba8);
struct PngImage {
    int width = 0;
    int height = 0;
    std::vector<uint8_t> rgba8;
};
PngImage readPng(const std::string& path);

} // namespace fl
