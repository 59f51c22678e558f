// IES profiles sampled on the GPU: a Lambert plane under an IES light seen from the light's position gives
// back the candela of the file (times its multiplier) at the file's angles: cd = L pi r^2 / (albedo cos).
#include "gpu/scene_render.h"
#include "support/run_cli.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace fl::test {
namespace {

const double kVertical[] = {0, 10, 20, 30, 40, 50, 60, 70, 80, 90};
const double kCandela[] = {500, 480, 450, 400, 300, 200, 120, 60, 20, 0};
// Full 0-360 profile, asymmetric so that a mirrored or rotated horizontal angle shows.
const double kHorizontalFactor[] = {1.0, 0.5, 0.25, 0.75, 1.0}; // at 0, 90, 180, 270, 360 degrees
const double kMultiplier = 2.0;

std::string iesText() {
    std::string t = "IESNA:LM-63-2002\n[TEST] flarelab GPU sampling\nTILT=NONE\n";
    t += "1 -1 " + std::to_string(kMultiplier) + " 10 5 1 2 0 0 0\n1 1 0\n";
    for (double v : kVertical)
        t += std::to_string(v) + " ";
    t += "\n0 90 180 270 360\n";
    for (double f : kHorizontalFactor) {
        for (double c : kCandela)
            t += std::to_string(c * f) + " ";
        t += "\n";
    }
    return t;
}

// The file's value at (v, h): linear between the file's vertical angles and between its horizontal planes.
double fileCandela(double vDeg, double hDeg) {
    int k = std::min(3, int(hDeg / 90.0));
    double u = (hDeg - 90.0 * k) / 90.0;
    double factor = (1 - u) * kHorizontalFactor[k] + u * kHorizontalFactor[k + 1];
    for (int i = 0; i + 1 < 10; ++i)
        if (vDeg >= kVertical[i] && vDeg <= kVertical[i + 1]) {
            double t = (vDeg - kVertical[i]) / (kVertical[i + 1] - kVertical[i]);
            return ((1 - t) * kCandela[i] + t * kCandela[i + 1]) * factor * kMultiplier;
        }
    return 0.0;
}

TEST(IesOnGpu, CandelaAtTheFilesAnglesEqualsTheFileTimesMultiplier) {
    const double albedo = 0.8, height = 2.0;
    std::string dir = makeTempDir("ies");
    std::ofstream(dir + "/profile.ies") << iesText();
    TestScene s;
    s.materials.push_back({{"pbrMetallicRoughness", {{"baseColorFactor", {albedo, albedo, albedo, 1.0}},
                                                     {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}}},
                           {"extensions", {{"KHR_materials_ior", {{"ior", 1.0}}}}}});
    s.lights.push_back({{"type", "point"}, {"intensity", 1.0}, {"extras", {{"flarelab_ies", "profile.ies"}}}});
    // Light -Z points down; its +X is world +X (horizontal 0), its +Y is world -Z (horizontal 90).
    nlohmann::json down = lookRotation({0, -1, 0}, {0, 0, -1});
    s.extraNodes.push_back({{"translation", {0.0, height, 0.0}}, {"rotation", down},
                            {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    s.extraNodes.push_back({{"translation", {0.0, height, 0.0}}, {"rotation", down}, {"camera", 0}});
    std::string path = writeTestScene(dir, s);
    nlohmann::json g = nlohmann::json::parse(std::ifstream(path));
    g["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 110.0 * M_PI / 180.0}, {"znear", 0.01}}}}};
    std::ofstream(path) << g.dump(1);

    Rendered img = renderScene(path, 201, 201, nullptr);
    ASSERT_EQ(img.validationMessages, 0u);
    int checked[4] = {0, 0, 0, 0};
    for (uint32_t y = 0; y < img.height; ++y)
        for (uint32_t x = 0; x < img.width; ++x) {
            glm::dvec3 d = pixelRay(img.settings.camera, img.width, img.height, x + 0.5, y + 0.5);
            double t = -height / d.y;
            glm::dvec3 p = glm::dvec3(0, height, 0) + t * d;
            double vDeg = std::acos(height / t) * 180.0 / M_PI;
            double hDeg = std::atan2(-p.z, p.x) * 180.0 / M_PI;
            if (hDeg < 0)
                hDeg += 360.0;
            int plane = -1;
            for (int k = 0; k < 4; ++k)
                if (std::abs(hDeg - 90.0 * k) < 0.75 || (k == 0 && hDeg > 359.25))
                    plane = k;
            bool nearFileAngle = false;
            for (double v : kVertical)
                nearFileAngle |= std::abs(vDeg - v) < 0.8 && v <= 50.0;
            if (plane < 0 || !nearFileAngle || vDeg < 0.5)
                continue;
            double candela = img.at(x, y, 1) * M_PI * t * t / (albedo * std::cos(vDeg * M_PI / 180.0));
            double expected = fileCandela(vDeg, hDeg);
            EXPECT_NEAR(candela, expected, 0.01 * expected + 0.5) << "v " << vDeg << " h " << hDeg;
            ++checked[plane];
        }
    EXPECT_GE(checked[0], 4);
    EXPECT_GT(checked[1], 4);
    EXPECT_GT(checked[2], 4);
    EXPECT_GT(checked[3], 4);
}

} // namespace
} // namespace fl::test
