// The family's own views (`--view starburst|screen|anamorphic`): each part alone over black. The reference is
// independent of the view code: the same part drawn over the scene, minus the scene drawn without it, where the
// scene is black (elsewhere the half-float frame would round the faint part away). The anamorphic view is
// checked in anamorphic_test.cpp (its streak alone holds the configured fraction of the highlights).
#include "family_harness.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fl::test {
namespace {

constexpr uint32_t kW = 160, kH = 96;

// The sun a little right of and above the image centre (the camera looks along -Z), bright.
void withSun(render::FrameSettings& s) {
    lookAlongMinusZ(s);
    s.sun.illuminanceLux = 1e5;
    s.sun.directionToSunWorld = glm::normalize(glm::vec3(0.15f, 0.1f, -1.0f));
}

flare_family::FlareFamilySettings only(flare_family::FamilyPart part) {
    flare_family::FlareFamilySettings fs = screenOnly();
    fs.screenGhosts = part == flare_family::FamilyPart::Screen;
    fs.starburst = part == flare_family::FamilyPart::Starburst;
    fs.anamorphic = part == flare_family::FamilyPart::Anamorphic;
    fs.anamorphicSettings.threshold = 20.0;
    return fs;
}

flare_family::FlareFamilySettings alone(flare_family::FamilyPart part) {
    flare_family::FlareFamilySettings fs = only(part);
    fs.solo = part;
    return fs;
}

struct ViewCheck {
    double viewEnergy = 0.0;      // sum of the view's RGB
    double referenceEnergy = 0.0; // sum of (scene with the part - scene without it)
    double difference = 0.0;      // sum |view - reference|
    double litViewEnergy = 0.0;   // the view's sum where the scene is not black (not compared)
    uint32_t validationMessages = 0;
};

ViewCheck checkView(const std::string& scene, const std::function<void(render::FrameSettings&)>& adjust,
                    flare_family::FamilyPart part) {
    const FamilyRender view = renderFamily(scene, kW, kH, adjust, alone(part));
    const FamilyRender with = renderFamily(scene, kW, kH, adjust, only(part));
    const FamilyRender base = renderFamily(scene, kW, kH, adjust, nothing());
    ViewCheck c;
    for (size_t i = 0; i < view.hdr.size(); ++i) {
        if (i % 4 == 3) continue;
        const size_t p = i - i % 4;
        if (base.hdr[p] != 0.0f || base.hdr[p + 1] != 0.0f || base.hdr[p + 2] != 0.0f) {
            c.litViewEnergy += view.hdr[i];
            continue;
        }
        const double reference = double(with.hdr[i]) - base.hdr[i];
        c.viewEnergy += view.hdr[i];
        c.referenceEnergy += reference;
        c.difference += std::abs(view.hdr[i] - reference);
    }
    c.validationMessages = view.validationMessages + with.validationMessages + base.validationMessages;
    return c;
}

TEST(FamilyViews, StarburstViewHoldsTheSunsStarburstAlone) {
    const std::string scene = sceneWithLights("views_sun", {});
    const ViewCheck c = checkView(scene, withSun, flare_family::FamilyPart::Starburst);
    EXPECT_GT(c.viewEnergy, 0.0);
    EXPECT_LT(c.difference, 0.01 * c.referenceEnergy);
    EXPECT_EQ(c.validationMessages, 0u);
}

TEST(FamilyViews, ScreenViewIsBlackWithoutOtherLightsAndHoldsTheLampsGhosts) {
    // The sun alone: the screen-space ghosts skip it (its ghosts are the ray-traced ones), so the view is black.
    const std::string sunOnly = sceneWithLights("views_sun2", {});
    const FamilyRender black = renderFamily(sunOnly, kW, kH, withSun, alone(flare_family::FamilyPart::Screen));
    double sum = 0.0;
    for (size_t i = 0; i < black.hdr.size(); ++i)
        if (i % 4 != 3) sum += std::abs(black.hdr[i]);
    EXPECT_EQ(sum, 0.0);
    // A lamp in view, below the horizon and right: its ghosts fall in the black sky, upper left.
    const std::string lamp = sceneWithLights("views_lamp", {{1.5, 0.5, -8.0}});
    const ViewCheck c = checkView(lamp, lookAlongMinusZ, flare_family::FamilyPart::Screen);
    EXPECT_GT(c.viewEnergy, 0.0);
    EXPECT_LT(c.difference, 0.01 * c.referenceEnergy);
    EXPECT_EQ(c.validationMessages + black.validationMessages, 0u);
}

} // namespace
} // namespace fl::test
