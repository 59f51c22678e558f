#include "render/demo_scene.h"

#include <glm/gtc/matrix_transform.hpp>

namespace fl::render {

DemoSceneInfo buildDemoScene(const gpu::Context& ctx, Renderer& renderer, FrameSettings& settings) {
    DemoSceneInfo info;
    GpuMesh sphere = uploadMesh(ctx, makeUvSphere(info.sphereRadiusMeters, 48, 96));
    sphere.worldFromObject = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, info.sphereRadiusMeters, 0.0f));
    sphere.baseColorLinear = info.sphereAlbedo;
    GpuMesh ground = uploadMesh(ctx, makeQuadXZ(2000.0f));
    ground.baseColorLinear = info.groundAlbedo;
    renderer.meshes().push_back(sphere);
    renderer.meshes().push_back(ground);

    settings.camera.positionWorld = {0.0f, 1.4f, 5.0f};
    settings.camera.targetWorld = {0.0f, 1.0f, 0.0f};
    settings.camera.verticalFovDeg = 45.0f;
    settings.sun.directionToSunWorld = glm::normalize(glm::vec3(1.0f, 0.6f, 0.35f));
    return info;
}

} // namespace fl::render
