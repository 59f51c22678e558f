// The reference comparison of `capture` and `view`: a reference EXR written from the same
// scene gives an all-black difference image, a reference changed in one block lights exactly that block,
// and the wipe shows the frame left of the split and the reference (here black) right of it.
#include "capture/image_io.h"
#include "support/run_cli.h"

#include <gtest/gtest.h>

namespace fl::test {
namespace {

constexpr int kW = 320, kH = 180;
constexpr int kLegendTop = kH - 75; // the difference mode's colour bar and labels lie below this row

std::string captureFrame(const std::string& tag, const std::vector<std::string>& extra) {
    const std::string out = makeTempDir(tag);
    std::vector<std::string> args = {"capture", "--out", out, "--width", std::to_string(kW), "--height",
                                     std::to_string(kH)};
    args.insert(args.end(), extra.begin(), extra.end());
    CliResult r = runFlarelab(args, {"FLARELAB_VALIDATE=1"});
    EXPECT_EQ(r.exitCode, 0) << r.output;
    return out;
}

const uint8_t* pixel(const PngImage& png, int x, int y) { return &png.rgba8[(size_t(y) * size_t(png.width) + size_t(x)) * 4]; }
bool black(const uint8_t* p) { return p[0] == 0 && p[1] == 0 && p[2] == 0; }

TEST(ReferenceCompare, DifferenceAgainstTheSameSceneIsBlackAndAChangedBlockLightsUp) {
    const std::string plain = captureFrame("compare-plain", {});
    const std::string reference = plain + "/frame_0000.exr";
    const PngImage same = readPng(captureFrame("compare-same", {"--reference", reference, "--compare", "difference"}) +
                                  "/frame_0000.png");
    ASSERT_EQ(same.width, kW);
    for (int y = 0; y < kLegendTop; ++y)
        for (int x = 0; x < kW; ++x)
            ASSERT_TRUE(black(pixel(same, x, y))) << "pixel " << x << "," << y;

    // The reference brightened by half in the block [40, 80) x [20, 60): a relative error of 1/3 there.
    ExrImage exr = readExr(reference);
    std::vector<float>& rgba = exr.rgba[""];
    for (int y = 20; y < 60; ++y)
        for (int x = 40; x < 80; ++x)
            for (int c = 0; c < 3; ++c)
                rgba[(size_t(y) * kW + size_t(x)) * 4 + size_t(c)] *= 1.5f;
    const std::string changed = makeTempDir("compare-changed-ref") + "/changed.exr";
    writeExr(changed, kW, kH, {{"", rgba.data()}}, {}, ExrPixelType::Float);
    const PngImage diff = readPng(captureFrame("compare-changed", {"--reference", changed, "--compare", "difference"}) +
                                  "/frame_0000.png");
    int litInside = 0;
    for (int y = 0; y < kLegendTop; ++y)
        for (int x = 0; x < kW; ++x) {
            const bool inside = x >= 40 && x < 80 && y >= 20 && y < 60;
            if (!inside)
                ASSERT_TRUE(black(pixel(diff, x, y))) << "pixel " << x << "," << y;
            else
                litInside += !black(pixel(diff, x, y));
        }
    EXPECT_EQ(litInside, 40 * 40); // the demo scene has no black pixel there (sky and ground)
}

TEST(ReferenceCompare, WipeShowsTheFrameLeftAndTheReferenceRight) {
    const std::string plain = captureFrame("wipe-plain", {});
    const PngImage frame = readPng(plain + "/frame_0000.png");
    std::vector<float> zeros(size_t(kW) * kH * 4, 0.0f);
    const std::string blackRef = makeTempDir("wipe-ref") + "/black.exr";
    writeExr(blackRef, kW, kH, {{"", zeros.data()}}, {});
    const PngImage wipe = readPng(captureFrame("wipe", {"--reference", blackRef, "--compare", "wipe", "--wipe", "0.5"}) +
                                  "/frame_0000.png");
    // Below the labels; away from the split line at x = 160.
    for (int y = 60; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            if (x >= 158 && x <= 162)
                continue;
            const uint8_t* p = pixel(wipe, x, y);
            if (x < 158) {
                const uint8_t* q = pixel(frame, x, y);
                ASSERT_TRUE(p[0] == q[0] && p[1] == q[1] && p[2] == q[2]) << "pixel " << x << "," << y;
            } else {
                ASSERT_TRUE(black(p)) << "pixel " << x << "," << y;
            }
        }
}

TEST(ReferenceCompare, MissingLayerIsReportedWithTheFile) {
    const std::string plain = captureFrame("layer-plain", {});
    const std::string out = makeTempDir("layer");
    CliResult r = runFlarelab({"capture", "--out", out, "--width", "64", "--height", "36", "--reference",
                               plain + "/frame_0000.exr", "--reference-layer", "nope"});
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("frame_0000.exr"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("no layer 'nope'"), std::string::npos) << r.output;
}

} // namespace
} // namespace fl::test
