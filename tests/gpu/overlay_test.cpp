// The overlay: text at a known position lights exactly the pixels of its glyph quads (computed from the
// font's own quads with the pixel-centre rule, independently of the GPU), and no overlay leaves the frame
// identical to a frame drawn without one.
#include "overlay/overlay.h"
#include "render/session.h"

#include <gtest/gtest.h>

namespace fl::test {
namespace {

std::vector<uint8_t> drawDemo(uint32_t w, uint32_t h, const overlay::OverlayBuilder* ov, uint32_t& messages) {
    render::Session session;
    render::SessionOptions options;
    options.width = w;
    options.height = h;
    options.validate = true;
    session.init(options);
    render::FrameSettings settings;
    settings.sun.illuminanceLux = 0.0; // a black frame: no sun, no sky
    settings.sun.zenithRadianceNits = settings.sun.horizonRadianceNits = glm::vec3(0.0f);
    session.renderer().setOverlay(ov);
    gpu::PresentTarget target;
    session.frameLoop().runFrame(
        [&](VkCommandBuffer cmd, const gpu::PresentTarget& t, gpu::GpuTimer& timer) {
            session.renderer().record(cmd, t, timer, settings);
        },
        &target);
    session.frameLoop().waitIdle();
    std::vector<uint8_t> pixels = session.presenter().readbackRgba8(target);
    messages = session.shutdown();
    return pixels;
}

TEST(Overlay, TextLightsExactlyItsGlyphPixels) {
    const uint32_t w = 160, h = 48;
    overlay::OverlayBuilder ov;
    const std::string text = "Flare 42";
    const float x = 7, y = 9, scale = 2;
    ov.text(x, y, text, glm::vec4(1.0f), scale);
    uint32_t messages = 0;
    std::vector<uint8_t> pixels = drawDemo(w, h, &ov, messages);
    ASSERT_EQ(messages, 0u);
    std::vector<glm::vec4> quads = overlay::OverlayBuilder::textQuads(x, y, text, scale);
    ASSERT_GT(quads.size(), 20u);
    size_t lit = 0;
    for (uint32_t py = 0; py < h; ++py)
        for (uint32_t px = 0; px < w; ++px) {
            bool inside = false;
            for (const glm::vec4& q : quads)
                inside |= px + 0.5f > q.x && px + 0.5f < q.z && py + 0.5f > q.y && py + 0.5f < q.w;
            uint8_t v = pixels[(size_t(py) * w + px) * 4 + 1];
            ASSERT_EQ(v, inside ? 255 : 0) << "pixel " << px << "," << py;
            lit += inside;
        }
    EXPECT_GT(lit, 100u);
}

TEST(Overlay, NoOverlayLeavesTheFrameIdentical) {
    overlay::OverlayBuilder empty;
    uint32_t m1 = 0, m2 = 0;
    std::vector<uint8_t> a = drawDemo(96, 64, nullptr, m1);
    std::vector<uint8_t> b = drawDemo(96, 64, &empty, m2);
    EXPECT_EQ(a, b);
    EXPECT_EQ(m1 + m2, 0u);
}

} // namespace
} // namespace fl::test
