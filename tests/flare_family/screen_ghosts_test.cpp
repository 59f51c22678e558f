// Screen-space ghosts: hidden lights (behind geometry, outside the frame, behind the camera) give none; a
// light at the image centre or in the camera plane gives no NaN.
#include "family_harness.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace fl::test {
namespace {

bool allFinite(const std::vector<float>& v) {
    for (float x : v)
        if (!std::isfinite(x)) return false;
    return true;
}

// Sprites of one source.
size_t spritesOf(const FamilyRender& r, size_t source) {
    size_t n = 0;
    for (const auto& s : r.sprites) n += size_t(s.color.w) == source;
    return n;
}

// Index of the source nearest a projected NDC position.
size_t sourceAt(const FamilyRender& r, glm::dvec2 ndc) {
    size_t best = 0;
    while (best + 1 < r.frame.sources.size() && !r.frame.sources[best].inFront) ++best;
    for (size_t i = 0; i < r.frame.sources.size(); ++i)
        if (r.frame.sources[i].inFront && glm::length(r.frame.sources[i].ndc - ndc) < glm::length(r.frame.sources[best].ndc - ndc)) best = i;
    return best;
}

TEST(ScreenGhosts, OccludedLightGivesNoneVisibleLightGivesSome) {
    // Visible: above the plane, right of the centre. Occluded: below the plane, the plane hides it.
    const std::string path = sceneWithLights("occluded", {{2.0, 1.5, -10.0}, {-2.0, -1.0, -10.0}});
    const FamilyRender r = renderFamily(path, 160, 90, lookAlongMinusZ, screenOnly());
    ASSERT_EQ(r.frame.sources.size(), 2u);
    const size_t visible = r.frame.sources[0].ndc.x > 0.0 ? 0 : 1, hidden = 1 - visible;
    EXPECT_TRUE(r.frame.sources[hidden].onScreen);
    EXPECT_EQ(r.visibility[visible], flare_family::LightVisibility::kProbeSamples);
    EXPECT_EQ(r.visibility[hidden], 0u);
    EXPECT_GT(spritesOf(r, visible), 0u);
    // The hidden light's sprites are uploaded but collapse in the vertex shader: check the image too.
    const std::string hiddenOnly = sceneWithLights("occluded2", {{-2.0, -1.0, -10.0}});
    FamilyRender onlyHidden = renderFamily(hiddenOnly, 160, 90, lookAlongMinusZ, screenOnly());
    FamilyRender none = renderFamily(hiddenOnly, 160, 90, lookAlongMinusZ, nothing());
    double diff = 0.0;
    for (size_t i = 0; i < none.hdr.size(); ++i) diff += std::abs(onlyHidden.hdr[i] - none.hdr[i]);
    EXPECT_EQ(diff, 0.0);
    double added = 0.0;
    const std::string visibleOnly = sceneWithLights("occluded4", {{2.0, 1.5, -10.0}});
    FamilyRender shown = renderFamily(visibleOnly, 160, 90, lookAlongMinusZ, screenOnly());
    FamilyRender shownBase = renderFamily(visibleOnly, 160, 90, lookAlongMinusZ, nothing());
    for (size_t i = 0; i < shown.hdr.size(); ++i) added += std::abs(shown.hdr[i] - shownBase.hdr[i]);
    EXPECT_GT(added, 0.0);
    EXPECT_EQ(r.validationMessages + onlyHidden.validationMessages + none.validationMessages, 0u);
}

TEST(ScreenGhosts, LightOutsideTheFrameGivesNoneUnlessConfigured) {
    const std::string path = sceneWithLights("outside", {{30.0, 1.5, -10.0}});
    const FamilyRender off = renderFamily(path, 160, 90, lookAlongMinusZ, screenOnly(), false);
    ASSERT_EQ(off.frame.sources.size(), 1u);
    EXPECT_FALSE(off.frame.sources[0].onScreen);
    EXPECT_TRUE(off.sprites.empty());
    const FamilyRender base = renderFamily(path, 160, 90, lookAlongMinusZ, nothing());
    double offDiff = 0.0;
    for (size_t i = 0; i < off.hdr.size(); ++i) offDiff += std::abs(off.hdr[i] - base.hdr[i]);
    EXPECT_EQ(offDiff, 0.0);
    const FamilyRender on = renderFamily(path, 160, 90, lookAlongMinusZ, screenOnly(), true);
    EXPECT_FALSE(on.sprites.empty());
    double sum = 0.0;
    for (size_t i = 0; i < on.hdr.size(); i += 4) sum += on.hdr[i];
    const FamilyRender none = renderFamily(path, 160, 90, lookAlongMinusZ, nothing());
    double baseSum = 0.0;
    for (size_t i = 0; i < none.hdr.size(); i += 4) baseSum += none.hdr[i];
    EXPECT_GT(sum, baseSum); // its ghosts land inside the frame (mirrored through the centre)
    EXPECT_EQ(off.validationMessages + on.validationMessages, 0u);
}

TEST(ScreenGhosts, NoNanAtTheImageCentreBehindTheCameraOrInItsPlane) {
    const std::string path = sceneWithLights("centre", {{0.0, 1.0, -10.0}, {0.0, 1.0, 10.0}, {3.0, 1.0, 0.0}});
    const FamilyRender r = renderFamily(path, 160, 90, lookAlongMinusZ, screenOnly(), true);
    ASSERT_EQ(r.frame.sources.size(), 3u);
    const size_t centre = sourceAt(r, {0.0, 0.0});
    EXPECT_TRUE(r.frame.sources[centre].onScreen);
    EXPECT_GT(spritesOf(r, centre), 0u);
    for (size_t i = 0; i < 3; ++i)
        if (i != centre) {
            EXPECT_FALSE(r.frame.sources[i].inFront);
            EXPECT_EQ(spritesOf(r, i), 0u);
        }
    // Every sprite of a source on the axis lies on the axis too: its centre is the source's NDC position times
    // a ratio (ghosts) or a fixed fraction (halo), so at most a few times that tiny offset from the centre.
    const glm::dvec2 axisNdc = r.frame.sources[centre].ndc;
    ASSERT_LT(glm::length(axisNdc), 1e-3);
    size_t onAxis = 0;
    for (const auto& s : r.sprites) {
        EXPECT_TRUE(std::isfinite(s.centerHalfSize.x) && std::isfinite(s.centerHalfSize.y) &&
                    std::isfinite(s.centerHalfSize.z) && std::isfinite(s.color.x));
        if (size_t(s.color.w) != centre) continue;
        ++onAxis;
        const int kind = int(s.params.x);
        EXPECT_TRUE(kind == 0 || kind == 2 || kind == 3) << "screen ghosts only: aperture, halo or disc, not " << kind;
        EXPECT_LT(std::abs(s.centerHalfSize.x), 1e-2f + 10.0f * float(glm::length(axisNdc))) << "kind " << kind;
        EXPECT_LT(std::abs(s.centerHalfSize.y), 1e-2f + 10.0f * float(glm::length(axisNdc))) << "kind " << kind;
    }
    EXPECT_GT(onAxis, 0u);
    EXPECT_TRUE(allFinite(r.hdr));
    EXPECT_EQ(r.validationMessages, 0u);
}

} // namespace
} // namespace fl::test
