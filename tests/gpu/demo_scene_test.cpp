// The demo scene rendered headless: pixels of the HDR target against values computed here from the scene's
// definition (ray-sphere hit, Lambert with the sun's illuminance, the sky-ambient term, the sky gradient).
#include "render/demo_scene.h"
#include "scene/exposure.h"
#include "render/session.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fl::test {
namespace {

struct Rendered {
    std::vector<float> hdr;
    render::FrameSettings settings;
    render::DemoSceneInfo info;
    uint32_t validationMessages = 0;
};

Rendered renderDemo(uint32_t width, uint32_t height) {
    Rendered r;
    render::Session session;
    render::SessionOptions options;
    options.width = width;
    options.height = height;
    options.validate = true;
    session.init(options);
    r.info = render::buildDemoScene(session.context(), session.renderer(), r.settings);
    r.settings.exposure = scene::exposureFromEv100(15.0f);
    session.frameLoop().runFrame([&](VkCommandBuffer cmd, const gpu::PresentTarget& t, gpu::GpuTimer& timer) {
        session.renderer().record(cmd, t, timer, r.settings);
    });
    session.frameLoop().waitIdle();
    r.hdr = session.renderer().readbackHdr();
    r.validationMessages = session.shutdown();
    EXPECT_EQ(r.validationMessages, 0u) << "validation messages while rendering the demo scene";
    return r;
}

// Direction of the ray through pixel centre (x, y), from the camera's own definition.
glm::dvec3 rayDirection(const render::Camera& c, uint32_t w, uint32_t h, double x, double y) {
    glm::dvec3 forward = glm::normalize(glm::dvec3(c.targetWorld - c.positionWorld));
    glm::dvec3 right = glm::normalize(glm::cross(forward, glm::dvec3(c.upWorld)));
    glm::dvec3 up = glm::cross(right, forward);
    double t = std::tan(c.verticalFovDeg * M_PI / 360.0);
    double aspect = double(w) / h;
    double px = (2.0 * x / w - 1.0) * t * aspect;
    double py = (1.0 - 2.0 * y / h) * t;
    return glm::normalize(forward + px * right + py * up);
}

TEST(DemoScene, SpherePixelsFollowLambertUnderTheSun) {
    const uint32_t w = 320, h = 180;
    Rendered r = renderDemo(w, h);
    ASSERT_EQ(r.validationMessages, 0u);
    const render::Camera& cam = r.settings.camera;
    const glm::dvec3 centre(0.0, r.info.sphereRadiusMeters, 0.0);
    const glm::dvec3 sun = glm::normalize(glm::dvec3(r.settings.sun.directionToSunWorld));
    const double e = r.settings.exposure;
    int checked = 0;
    for (uint32_t y = 20; y < h; y += 7)
        for (uint32_t x = 100; x < 220; x += 7) {
            glm::dvec3 o(cam.positionWorld), d = rayDirection(cam, w, h, x + 0.5, y + 0.5);
            glm::dvec3 oc = o - centre;
            double b = glm::dot(oc, d), cc = glm::dot(oc, oc) - r.info.sphereRadiusMeters * r.info.sphereRadiusMeters;
            double disc = b * b - cc;
            if (disc < 0.02) // skip misses and silhouettes
                continue;
            glm::dvec3 p = o + (-b - std::sqrt(disc)) * d;
            glm::dvec3 n = glm::normalize(p - centre);
            for (int ch = 0; ch < 3; ++ch) {
                double albedo = r.info.sphereAlbedo[ch];
                double direct = albedo / M_PI * r.settings.sun.illuminanceLux * r.settings.sun.colorLinear[ch] *
                                std::max(glm::dot(n, sun), 0.0);
                double ambient = albedo * r.settings.sun.zenithRadianceNits[ch] * (0.5 + 0.5 * n.y);
                double expected = (direct + ambient) * e;
                double got = r.hdr[(size_t(y) * w + x) * 4 + ch];
                // Tolerance: FP16 storage (0.1%) and the tessellated sphere's interpolated normals.
                EXPECT_NEAR(got, expected, 0.02 * expected + 2e-3) << "pixel " << x << "," << y << " ch " << ch;
            }
            ++checked;
        }
    EXPECT_GT(checked, 50);
}

TEST(DemoScene, SkyAtTopRowMatchesGradient) {
    const uint32_t w = 320, h = 180;
    Rendered r = renderDemo(w, h);
    const render::Camera& cam = r.settings.camera;
    for (uint32_t x : {5u, 60u, 300u}) {
        glm::dvec3 d = rayDirection(cam, w, h, x + 0.5, 0.5);
        ASSERT_GT(d.y, 0.0);
        double t = std::pow(d.y, 0.5);
        for (int ch = 0; ch < 3; ++ch) {
            double expected = ((1 - t) * r.settings.sun.horizonRadianceNits[ch] +
                               t * r.settings.sun.zenithRadianceNits[ch]) * r.settings.exposure;
            EXPECT_NEAR(r.hdr[size_t(x) * 4 + ch], expected, 0.005 * expected) << "x " << x << " ch " << ch;
        }
    }
}

} // namespace
} // namespace fl::test
