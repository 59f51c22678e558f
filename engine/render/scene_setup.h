#pragma once
// From a file on disk to a drawable frame: loads the glTF scene (or the built-in demo scene when no path is
// given), uploads it, and derives the frame's camera and sun from it.

#include "render/gpu_scene.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "scene/sun.h"

#include <memory>
#include <string>

namespace fl::render {

struct SceneSetupOptions {
    std::string scenePath;        // "" : the built-in demo scene
    int cameraIndex = -1;         // -1: the scene's first camera, else an index into its cameras
    std::string environmentPath;  // "" : the procedural sky; else an equirectangular .hdr or .exr
    float environmentNits = 1.0f; // nits per unit of the environment map
    bool defaultLightWhenNone = true; // a file without lights gets a default sun (with a warning)
};

struct LoadedScene {
    scene::Scene cpu;
    std::unique_ptr<GpuScene> gpu;
    scene::SunInfo sun;
    bool demo = false;
    std::string name;             // for metadata
    glm::vec3 orbitTarget{0.0f};
    float orbitDistance = 5.0f;
};

// Loads and uploads; fills settings.camera, settings.sun and settings.sunLight. Throws UserError for bad files.
std::unique_ptr<LoadedScene> setUpScene(const gpu::Context& ctx, Renderer& renderer, const SceneSetupOptions& options,
                                        FrameSettings& settings);
void tearDownScene(const gpu::Context& ctx, Renderer& renderer, LoadedScene& scene);

} // namespace fl::render
