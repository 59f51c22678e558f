#pragma once
// Helpers for GPU tests of the scene renderer: write a small glTF in the test, render it headless with
// validation on, read back the pre-exposed HDR frame; and the pixel ray of a camera computed independently.

#include "render/scene_setup.h"

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace fl::test {

struct Rendered {
    std::vector<float> hdr;          // RGBA, top row first, pre-exposed
    render::FrameSettings settings;  // as used
    uint32_t width = 0, height = 0;
    uint32_t validationMessages = 0;
    float at(uint32_t x, uint32_t y, int c) const { return hdr[(size_t(y) * width + x) * 4 + c]; }
};

// Renders `scenePath`; `adjust` may change the settings after the scene set them up.
Rendered renderScene(const std::string& scenePath, uint32_t width, uint32_t height,
                     const std::function<void(render::FrameSettings&)>& adjust, const std::string& environment = "",
                     float environmentNits = 1.0f);

// A glTF with a square plane (y = 0, +y up, half size h), one material, and the given lights and camera
// nodes appended. Returns the path of the written file.
struct TestScene {
    nlohmann::json materials = nlohmann::json::array();
    nlohmann::json lights = nlohmann::json::array();
    nlohmann::json extraNodes = nlohmann::json::array();
    float planeHalfSize = 50.0f;
    bool sphereInsteadOfPlane = false; // a unit sphere at the origin
};
std::string writeTestScene(const std::string& dir, const TestScene& scene);

// The ray through pixel centre (x + 0.5, y + 0.5) of a pinhole camera: from its own definition.
glm::dvec3 pixelRay(const render::Camera& c, uint32_t width, uint32_t height, double x, double y);

// Rotation quaternion (x, y, z, w) of a node whose -Z looks along `forward` (with +Y as close to `up`).
nlohmann::json lookRotation(glm::dvec3 forward, glm::dvec3 up);

} // namespace fl::test
