// One visibility for every flare part of the sun: a sun setting behind the straight far edge of a ground plane,
// rendered by `flarelab render` as a user would. The reference is geometry, not the code: the visible part of
// a disc of radius r whose centre lies d r above a straight edge is the circular segment
//     A(d) = (acos(-d) + d sqrt(1 - d^2)) / pi          (the area of the disc above the line, over pi r^2),
// and each part's energy (the ray-traced ghosts, the starburst) over its energy with nothing in the way must
// equal it, at every step of the slide and at every frame size.
#include "capture/image_io.h"
#include "gpu/scene_render.h"
#include "support/run_cli.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

namespace fl::test {
namespace {

// Camera 1 m above the ground plane (half size 50 m), 40 m from its centre: the far edge lies 90 m ahead, at
// tan(elevation) = -1 / 90 in the camera's image plane. The second camera stands past that edge, looking away
// from the plane: nothing in front of it (the unoccluded reference at the same sun angles).
constexpr double kEdgeTan = -1.0 / 90.0;
constexpr double kSunDiameterDeg = 0.53; // the renderer's default

std::string slideScene() {
    TestScene s;
    s.materials.push_back({{"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.5, 0.5, 1.0}}, {"metallicFactor", 0.0}}},
                           {"doubleSided", true}});
    s.lights.push_back({{"type", "directional"}, {"intensity", 100000.0}, {"color", {1.0, 1.0, 1.0}}});
    s.extraNodes.push_back({{"rotation", lookRotation({0.0, -0.5, -1.0}, {0.0, 1.0, 0.0})},
                            {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    s.extraNodes.push_back({{"camera", 0}, {"translation", {0.0, 1.0, 40.0}}});
    s.extraNodes.push_back({{"camera", 0}, {"translation", {0.0, 1.0, -60.0}}});
    const std::string dir = makeTempDir("sun_slide");
    const std::string path = writeTestScene(dir, s);
    nlohmann::json g = nlohmann::json::parse(std::ifstream(path));
    g["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.7}, {"znear", 0.05}}}}};
    std::ofstream(path) << g.dump(1);
    return path;
}

// Visible fraction of a disc whose centre lies d radii above a straight edge.
double segmentAbove(double d) {
    if (d <= -1.0) return 0.0;
    if (d >= 1.0) return 1.0;
    return (std::acos(-d) + d * std::sqrt(1.0 - d * d)) / std::numbers::pi;
}

struct Part {
    double energy = 0.0;   // sum of RGB over the frame
    double fraction = -1.0; // the visible fraction the program printed
};

Part renderPart(const std::string& scene, int camera, double sunYDeg, const std::string& view, uint32_t w, uint32_t h) {
    const std::string out = makeTempDir("sun_slide_frame") + "/f.exr";
    char sun[64];
    std::snprintf(sun, sizeof sun, "0,%.6f", sunYDeg);
    std::vector<std::string> args = {"render", scene, "--camera", std::to_string(camera), "--lens",
                                     repoPath("lenses/nikon-28-75mm.lens"), "--sun-deg", sun, "--view", view,
                                     "--flare-quality", "draft", "--width", std::to_string(w), "--height",
                                     std::to_string(h), "--out", out};
    if (view == "flare") args.insert(args.end(), {"--flare", "ghosts"});
    const CliResult r = runFlarelab(args, {"FLARELAB_VALIDATE=1"});
    EXPECT_EQ(r.exitCode, 0) << r.output;
    Part p;
    const size_t at = r.output.find("flare: sun disc ");
    EXPECT_NE(at, std::string::npos) << r.output;
    if (at != std::string::npos) p.fraction = std::stod(r.output.substr(at + 16));
    if (r.exitCode != 0) return p;
    const ExrImage exr = readExr(out);
    const std::vector<float>& px = exr.rgba.at("");
    for (size_t i = 0; i < px.size(); ++i)
        if (i % 4 != 3) p.energy += px[i];
    return p;
}

// Sun at d disc radii above the edge (in the image plane: the radius there is tan of half the diameter).
double sunYDegAt(double d) {
    const double r = std::tan(0.5 * kSunDiameterDeg * std::numbers::pi / 180.0);
    return std::atan(kEdgeTan + d * r) * 180.0 / std::numbers::pi;
}

void checkStep(const std::string& scene, double d, uint32_t w, uint32_t h) {
    const double expected = segmentAbove(d);
    for (const char* view : {"flare", "starburst"}) {
        SCOPED_TRACE(std::string(view) + " d " + std::to_string(d) + " " + std::to_string(w) + "x" + std::to_string(h));
        const Part hidden = renderPart(scene, 0, sunYDegAt(d), view, w, h);
        const Part open = renderPart(scene, 1, sunYDegAt(d), view, w, h);
        EXPECT_NEAR(open.fraction, 1.0, 1e-9);
        // The ray cast over the disc against the segment area: 1024 rays hold it within 0.006.
        EXPECT_NEAR(hidden.fraction, expected, 0.01);
        std::printf("%s d %+.2f %ux%u: visible %.4f (segment %.4f), energy %.5g of %.5g (ratio %.4f)\n", view, d, w, h,
                    hidden.fraction, expected, hidden.energy, open.energy, hidden.energy / open.energy);
        ASSERT_GT(open.energy, 0.0);
        // The part dims by the same fraction (2%; a hidden sun draws nothing at all).
        if (hidden.fraction == 0.0)
            EXPECT_EQ(hidden.energy, 0.0);
        else
            EXPECT_NEAR(hidden.energy / open.energy, hidden.fraction, 0.02 * hidden.fraction);
    }
}

TEST(SunVisibility, GhostsAndStarburstDimByTheVisibleFractionAsTheSunSetsBehindAnEdge) {
    const std::string scene = slideScene();
    for (double d : {-1.5, -0.6, -0.2, 0.2, 0.6, 1.5}) checkStep(scene, d, 128, 72);
}

TEST(SunVisibility, TheFractionIsTheSameAtEveryFrameSize) {
    const std::string scene = slideScene();
    const uint32_t sizes[][2] = {{256, 256}, {512, 512}, {640, 360}, {1280, 720}};
    for (const auto& s : sizes) checkStep(scene, 0.0, s[0], s[1]);
}

} // namespace
} // namespace fl::test
