// Diffraction of the whole frame: energy is conserved (everything the frame held is in the frame or in the
// padded grid past it), the kernel holds the PSF's unit integral, and one bright pixel spreads as the
// starburst sprite of a light of the same irradiance at that pixel draws it (a different code path: the
// sprite's fragment shader).
#include "family_harness.h"
#include "flare_family/diffraction.h"
#include "support/gpu_test.h"
#include "support/run_cli.h"
#include "diffraction_shared.h"

#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>

namespace fl::test {
namespace {

class Diffraction : public GpuTest {};

// `rgba` (w x h, RGBA) through the pass as the renderer's HDR target (RGBA16F); returns the result.
std::vector<float> convolve(const gpu::Context& ctx, flare_family::DiffractionPass& pass,
                            const flare_family::StarburstPass& sb, const flare_family::FlareFamilyFrame& frame,
                            const std::vector<float>& rgba, VkExtent2D extent) {
    gpu::Image image = gpu::createImage2D(ctx, extent, VK_FORMAT_R16G16B16A16_SFLOAT,
                                          VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                                              VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
    gpu::Buffer staging = gpu::createBuffer(ctx, rgba.size() * 2, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                            gpu::MemoryKind::HostVisible);
    auto* halves = static_cast<uint16_t*>(staging.mapped);
    for (size_t i = 0; i < rgba.size(); ++i) halves[i] = glm::packHalf1x16(rgba[i]);
    const render::HdrPassInfo info{image.image, image.view, VK_NULL_HANDLE, extent, VK_NULL_HANDLE, nullptr};
    gpu::submitNow(ctx, [&](VkCommandBuffer cmd) {
        gpu::transitionImage(cmd, image.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
        VkBufferImageCopy copy{};
        copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        copy.imageExtent = {extent.width, extent.height, 1};
        vkCmdCopyBufferToImage(cmd, staging.buffer, image.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
        gpu::transitionImage(cmd, image.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                             VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    });
    // The kernel is built outside the frame's command buffer, as the first frame of the viewer does.
    gpu::submitNow(ctx, [&](VkCommandBuffer cmd) {
        pass.recordConvolution(cmd, info, frame, sb);
        gpu::transitionImage(cmd, image.image, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                             VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    });
    const std::vector<uint8_t> bytes =
        gpu::readbackImage(ctx, image.image, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, extent, 8);
    std::vector<float> out(rgba.size());
    for (size_t i = 0; i < out.size(); ++i) {
        uint16_t h;
        std::memcpy(&h, bytes.data() + 2 * i, 2);
        out[i] = glm::unpackHalf1x16(h);
    }
    gpu::destroyBuffer(ctx, staging);
    gpu::destroyImage(ctx, image);
    return out;
}

flare_family::StarburstSettings small() {
    flare_family::StarburstSettings s;
    s.aperture.blades = 6;
    s.fftSize = 256;
    s.textureSize = 512;
    s.wavelengths = 4;
    return s;
}

// A dim random background and a few highlights (away from the border: the core stays in the frame) through
// the pass: returns the pass's level count (1 or 2).
int checkEnergy(const gpu::Context& ctx, VkExtent2D extent) {
    flare_family::StarburstPass sb;
    sb.init(ctx, small(), 10.0);
    flare_family::DiffractionPass pass;
    pass.init(ctx);
    flare_family::FlareFamilyFrame frame;
    frame.tanHalfFovX = 0.4;
    frame.tanHalfFovY = 0.4 * extent.height / extent.width;
    std::vector<float> rgba(size_t(extent.width) * extent.height * 4, 0.0f);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 0.05f);
    for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = i % 4 == 3 ? 1.0f : 0.0f;
    for (uint32_t y = 3; y + 3 < extent.height; ++y)
        for (uint32_t x = 3; x + 3 < extent.width; ++x)
            for (int c = 0; c < 3; ++c) rgba[(size_t(y) * extent.width + x) * 4 + size_t(c)] = u(rng);
    const double fx = extent.width / 160.0, fy = extent.height / 90.0;
    for (auto [x, y, v] : {std::tuple{40.0, 30.0, 3000.0f}, {120.0, 60.0, 800.0f}, {80.0, 45.0, 20000.0f}})
        for (int c = 0; c < 3; ++c)
            rgba[(size_t(y * fy) * extent.width + size_t(x * fx)) * 4 + size_t(c)] = v * (1.0f + 0.2f * c);
    const std::vector<float> out = convolve(ctx, pass, sb, frame, rgba, extent);
    // The PSF integrates to 1 per channel (Parseval, starburst_test.cpp); the grids span +-1 frame each way.
    for (int c = 0; c < 3; ++c) {
        EXPECT_GT(pass.kernelIntegral()[c], 0.97) << "channel " << c;
        EXPECT_LT(pass.kernelIntegral()[c], 1.05) << "channel " << c;
    }
    const VkExtent2D grid = pass.grid();
    if (pass.twoLevels()) {
        EXPECT_GE(grid.width, extent.width + pass.nearReachPx());
        EXPECT_GE(grid.height, extent.height + pass.nearReachPx());
        EXPECT_GE(pass.farGrid().width, 2 * pass.farFrame().width);
        EXPECT_GE(pass.farGrid().height, 2 * pass.farFrame().height);
        EXPECT_EQ(pass.farFrame().width, (extent.width + FL_DIFFRACTION_FAR_SCALE - 1) / FL_DIFFRACTION_FAR_SCALE);
    } else {
        EXPECT_GE(grid.width, 2 * extent.width);
        EXPECT_GE(grid.height, 2 * extent.height);
    }
    for (int c = 0; c < 3; ++c) {
        double in = 0.0, frameOut = 0.0;
        for (size_t i = 0; i < size_t(extent.width) * extent.height; ++i) {
            in += rgba[i * 4 + size_t(c)];
            frameOut += out[i * 4 + size_t(c)];
            EXPECT_TRUE(std::isfinite(out[i * 4 + size_t(c)]));
        }
        const double past = pass.lightPastFrame(c);
        EXPECT_GT(past, 0.0) << "some light leaves the frame";
        EXPECT_NEAR((frameOut + past) / in, 1.0, 3e-3) << "channel " << c;
    }
    const int levels = pass.twoLevels() ? 2 : 1;
    pass.destroy();
    sb.destroy();
    return levels;
}

// One level where the near reach would take in half the frame (160 x 90), two where the far tails go to the
// coarse level (640 x 360).
TEST_F(Diffraction, EnergyIsConservedAndTheKernelHoldsThePsf) {
    EXPECT_EQ(checkEnergy(ctx, {160, 90}), 1);
    EXPECT_EQ(checkEnergy(ctx, {640, 360}), 2);
}

struct SpriteMatch {
    bool twoLevels = false;
    double reachPx = 0.0, halfPx = 0.0, nearReachPx = 0.0;
    glm::dvec3 nearL1{0.0}, farL1{0.0}; // between the texture's reach and R, and between R and the sprite's edge
};

// A point light straight ahead of an n x n frame (n odd) images on the centre of pixel (n / 2, n / 2): one
// bright pixel of the same irradiance through the pass against the sprite.
// `thresholdScale` scales the sprite's threshold (a larger sprite: the far tails are compared farther out).
SpriteMatch matchSprite(const gpu::Context& ctx, uint32_t n, double intensityCd, double thresholdScale = 1.0) {
    SpriteMatch m;
    const uint32_t mid = n / 2;
    const std::string scene = sceneWithLights("diffraction_sprite", {{0.0, 1.0, -5.0}}, intensityCd);
    flare_family::FlareFamilySettings fs = nothing();
    fs.starburst = true;
    fs.solo = flare_family::FamilyPart::Starburst;
    fs.starburstSettings.threshold *= thresholdScale;
    const FamilyRender sprite = renderFamily(scene, n, n, lookAlongMinusZ, fs);
    EXPECT_EQ(sprite.validationMessages, 0u);
    EXPECT_EQ(sprite.starbursts, 1u);
    if (sprite.frame.sources.empty()) return m;
    const flare_family::FlareSource& src = sprite.frame.sources.at(0);
    const double px = (src.ndc.x + 1.0) * 0.5 * n - 0.5, py = (src.ndc.y + 1.0) * 0.5 * n - 0.5;
    EXPECT_NEAR(px, double(mid), 1e-3);
    EXPECT_NEAR(py, double(mid), 1e-3);

    flare_family::StarburstPass sb;
    sb.init(ctx, fs.starburstSettings, 20.0); // the harness's pupil
    flare_family::DiffractionPass pass;
    pass.init(ctx);
    const flare_family::FlareFamilyFrame& frame = sprite.frame;
    const double pxTanX = 2.0 * frame.tanHalfFovX / n, pxTanY = 2.0 * frame.tanHalfFovY / n;
    // The pixel of irradiance E holds the value E / (its solid angle).
    std::vector<float> rgba(size_t(n) * n * 4, 0.0f);
    for (int c = 0; c < 3; ++c)
        rgba[(size_t(mid) * n + mid) * 4 + size_t(c)] = float(src.irradianceRgb[c] / (pxTanX * pxTanY));
    const std::vector<float> out = convolve(ctx, pass, sb, frame, rgba, {n, n});
    // Compared past the texture's reach plus a pixel: inside it the sprite point-samples a core far narrower
    // than a pixel, which the kernel integrates over the pixel instead.
    // And inside the sprite's square: the sprite ends where its brightest spike falls below the threshold
    // (1e-3 of display white), the kernel does not.
    m.twoLevels = pass.twoLevels();
    m.nearReachPx = pass.nearReachPx();
    m.reachPx = std::tan(sb.halfAngleRad()) / pxTanX + 1.0;
    m.halfPx = std::tan(sb.spriteHalfAngleRad(src.irradianceRgb)) / pxTanX - 1.0;
    for (int c = 0; c < 3; ++c) {
        glm::dvec2 diff(0.0), ref(0.0); // near, far
        for (uint32_t y = 0; y < n; ++y)
            for (uint32_t x = 0; x < n; ++x) {
                const double r = std::hypot(double(x) - mid, double(y) - mid);
                if (r <= m.reachPx) continue;
                if (std::max(std::abs(double(x) - mid), std::abs(double(y) - mid)) > m.halfPx) continue;
                const size_t i = (size_t(y) * n + x) * 4 + size_t(c);
                const int part = m.twoLevels && r > m.nearReachPx ? 1 : 0;
                diff[part] += std::abs(double(out[i]) - sprite.hdr[i]);
                ref[part] += sprite.hdr[i];
            }
        EXPECT_GT(ref[0], 0.0);
        m.nearL1[c] = ref[0] > 0.0 ? diff[0] / ref[0] : 1.0;
        m.farL1[c] = ref[1] > 0.0 ? diff[1] / ref[1] : 0.0;
        std::printf("%u px, channel %d: L1 %.4f from %.1f to %.1f px, %.4f from %.1f to %.1f px (%s), kernel integral "
                    "%.4f\n", n, c, m.nearL1[c], m.reachPx, m.twoLevels ? m.nearReachPx : m.halfPx, m.farL1[c],
                    m.nearReachPx, m.halfPx, m.twoLevels ? "coarse level" : "one level", pass.kernelIntegral()[c]);
    }
    pass.destroy();
    sb.destroy();
    return m;
}

// 255 x 255: one level (the near reach would take in half the frame).
TEST_F(Diffraction, OneBrightPixelGivesTheStarburstSpritesPattern) {
    const SpriteMatch m = matchSprite(ctx, 255, 12.5);
    EXPECT_FALSE(m.twoLevels);
    ASSERT_GT(m.halfPx, 3.0 * m.reachPx);
    for (int c = 0; c < 3; ++c) EXPECT_LT(m.nearL1[c], 0.05) << "channel " << c;
}

// 1023 x 1023, the light 16 times dimmer (its pixel stays within the HDR target's half floats: 4 times finer
// pixels each way hold 16 times the value) and the sprite's threshold 2,000 times lower, so that the sprite
// reaches far past R: the far tails come from the coarse level, and match the sprite there too.
TEST_F(Diffraction, TheCoarseLevelsTailsMatchTheSprite) {
    const SpriteMatch m = matchSprite(ctx, 1023, 12.5 / 16.0, 1.0 / 2000.0);
    EXPECT_TRUE(m.twoLevels);
    ASSERT_GT(m.halfPx, 2.0 * m.nearReachPx);
    for (int c = 0; c < 3; ++c) {
        EXPECT_LT(m.nearL1[c], 0.05) << "channel " << c;
        EXPECT_LT(m.farL1[c], 0.03) << "channel " << c; // 1.7 %; the blocks half a block off: 3.6 %
    }
}

// Bad values name the option and exit 1, with nothing written: an unknown part, and a frame whose padded grids
// do not fit the device's maxStorageBufferRange (lavapipe: 128 MiB; 8192 x 4320 complex floats are 270 MiB).
TEST(DiffractionCli, BadValuesNameTheOption) {
    const std::string out = makeTempDir("diffraction_cli") + "/x.png";
    const std::string night = repoPath("scenes/outdoor_night.gltf"), lens = repoPath("lenses/nikon-28-75mm.lens");
    const CliResult unknown = runFlarelab({"render", night, "--lens", lens, "--flare", "starburst,diffractio", "--out", out});
    EXPECT_EQ(unknown.exitCode, 1) << unknown.output;
    EXPECT_NE(unknown.output.find("--flare: unknown part 'diffractio'"), std::string::npos) << unknown.output;
    const CliResult big = runFlarelab({"render", night, "--lens", lens, "--flare", "diffraction", "--width", "4096",
                                       "--height", "2160", "--out", out});
    EXPECT_EQ(big.exitCode, 1) << big.output;
    EXPECT_NE(big.output.find("--flare diffraction"), std::string::npos) << big.output;
    EXPECT_NE(big.output.find("maxStorageBufferRange"), std::string::npos) << big.output;
    EXPECT_FALSE(std::filesystem::exists(out));
}

} // namespace
} // namespace fl::test
