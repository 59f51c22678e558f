#pragma once
// The built-in first scene (until a glTF scene is given): a grey sphere on a Lambert ground under a low sun
// and a sky gradient. Real enough to check pixels against L = albedo / pi * E * cos(theta).

#include "render/renderer.h"

namespace fl::render {

struct DemoSceneInfo {
    float sphereRadiusMeters = 1.0f;
    glm::vec3 sphereAlbedo{0.8f, 0.8f, 0.8f};
    glm::vec3 groundAlbedo{0.35f, 0.3f, 0.25f};
};

DemoSceneInfo buildDemoScene(const gpu::Context& ctx, Renderer& renderer, FrameSettings& settings);

} // namespace fl::render
