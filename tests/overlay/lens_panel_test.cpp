// The lens cross-section panel (engine/overlay/lens_panel.h) against a thick singlet whose focus follows
// from the lensmaker's formula (Hecht, Optics, 6.2), computed here: the drawing is to scale (the same pixels
// per mm along and across the axis), a thin on-axis bundle crosses the axis at the paraxial focus, a tilted
// bundle keeps its angle, and the rays outside the stop are marked where they leave it.
#include "overlay/lens_panel.h"
#include "test_lenses.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fl::overlay {
namespace {

using optics::test::sphere;

// Stop 2 mm in front of a singlet r1 = 50, r2 = -200, 5 mm of n = 1.5168; the sensor at its paraxial focus.
constexpr double kR1 = 50.0, kR2 = -200.0, kD = 5.0, kN = 1.5168, kStopGap = 2.0, kStopRadius = 8.0;

optics::Lens singlet() {
    optics::Lens lens;
    lens.surfaces = {optics::test::stop(kStopGap, kStopRadius), sphere(kR1, kD, optics::Medium{kN, 0.0}, 12.0),
                     sphere(kR2, 90.0, optics::Medium::air(), 12.0)};
    return lens;
}

// Last vertex to the paraxial focus: f + H' (rear principal plane from the last vertex).
double backFocalLengthMm() {
    const double power = (kN - 1.0) * (1.0 / kR1 - 1.0 / kR2 + (kN - 1.0) * kD / (kN * kR1 * kR2));
    return 1.0 / power - (kN - 1.0) * kD / (kN * kR1 * power);
}

const PanelRect kRect{100.0f, 50.0f, 600.0f, 300.0f};

TEST(LensPanel, OutlineIsToScaleAndInsideThePanel) {
    LensPanelSettings s;
    const LensPanel p = layoutLensPanel(singlet(), s, kRect);
    ASSERT_EQ(p.surfaces.size(), 4u); // two profiles, two element edges
    const std::vector<glm::vec2>& front = p.surfaces[0];
    // Profile points run from -semi-aperture to +semi-aperture: the middle one is the vertex.
    const glm::vec2 frontVertex = front[front.size() / 2];
    const glm::vec2 rearVertex = p.surfaces[3][p.surfaces[3].size() / 2];
    const double heightPx = std::abs(front.front().y - front.back().y); // 2 x 12 mm
    const double trackPx = rearVertex.x - frontVertex.x;                // kD mm
    EXPECT_NEAR(trackPx / kD, heightPx / 24.0, 1e-3);
    // The stop 2 mm in front of the first vertex, the sensor at the paraxial focus (the lens gives no sensor
    // distance), at the same scale.
    EXPECT_NEAR((frontVertex.x - p.stop[0][0].x) / kStopGap, heightPx / 24.0, 1e-3);
    EXPECT_NEAR((p.sensor[0].x - rearVertex.x) / backFocalLengthMm(), heightPx / 24.0, 1e-3);
    for (const auto& line : p.surfaces)
        for (const glm::vec2& q : line) {
            EXPECT_GE(q.x, kRect.x);
            EXPECT_LE(q.x, kRect.x + kRect.w);
            EXPECT_GE(q.y, kRect.y);
            EXPECT_LE(q.y, kRect.y + kRect.h);
        }
    // The axis is the panel's horizontal midline.
    EXPECT_FLOAT_EQ(p.axis[0].y, kRect.y + 0.5f * kRect.h);
}

TEST(LensPanel, OnAxisBundleCrossesTheAxisAtTheParaxialFocus) {
    LensPanelSettings s;
    s.rays = 4;                 // no ray on the axis itself
    s.pupilFraction = 0.02;     // paraxial: +-0.16 mm
    const LensPanel p = layoutLensPanel(singlet(), s, kRect);
    ASSERT_EQ(p.rays.size(), 4u);
    const glm::vec2 rearVertex = p.surfaces[3][p.surfaces[3].size() / 2];
    const double pxPerMm = std::abs(p.surfaces[0].front().y - p.surfaces[0].back().y) / 24.0;
    const double expectedX = rearVertex.x + backFocalLengthMm() * pxPerMm;
    const float axisY = kRect.y + 0.5f * kRect.h;
    for (const LensPanelRay& ray : p.rays) {
        ASSERT_TRUE(ray.traced);
        EXPECT_EQ(ray.leavesAt, -1);
        ASSERT_EQ(ray.pointsPx.size(), 5u); // start, stop, two surfaces, sensor
        // The segment from the last surface to the sensor, extended to the axis.
        const glm::vec2 a = ray.pointsPx[3], b = ray.pointsPx[4];
        const double t = (axisY - a.y) / (b.y - a.y);
        const double crossX = a.x + t * (b.x - a.x);
        EXPECT_NEAR(crossX, expectedX, 0.05 * pxPerMm) << "focus off by " << (crossX - expectedX) / pxPerMm << " mm";
    }
}

TEST(LensPanel, TiltedBundleKeepsItsAngleAndItsChiefRayCrossesTheStopCentre) {
    LensPanelSettings s;
    const double angle = 5.0 * std::numbers::pi / 180.0;
    s.lightDirectionLens = {0.0, std::sin(angle), std::cos(angle)};
    s.rays = 5;
    const LensPanel p = layoutLensPanel(singlet(), s, kRect);
    const LensPanelRay& chief = p.rays[2];
    ASSERT_GE(chief.pointsPx.size(), 2u);
    EXPECT_NEAR(chief.pointsPx[1].y, kRect.y + 0.5f * kRect.h, 1e-3); // the stop is the entrance pupil
    for (const LensPanelRay& ray : p.rays) {
        const glm::vec2 d = ray.pointsPx[1] - ray.pointsPx[0];
        EXPECT_NEAR(-d.y / d.x, std::tan(angle), 1e-4); // rising toward the sensor: up in the panel
    }
}

TEST(LensPanel, RaysOutsideTheStopAreMarkedWhereTheyLeave) {
    LensPanelSettings s;
    s.rays = 13;
    s.pupilFraction = 1.5; // heights -12, -10, ..., 12 mm against a stop of radius 8
    const LensPanel p = layoutLensPanel(singlet(), s, kRect);
    ASSERT_EQ(p.rays.size(), 13u);
    int outside = 0;
    for (int i = 0; i < 13; ++i) {
        const double h = -12.0 + 2.0 * i;
        const LensPanelRay& ray = p.rays[size_t(i)];
        if (std::abs(h) > kStopRadius) {
            ++outside;
            EXPECT_EQ(ray.leavesAt, 1) << "height " << h; // point 1 is the stop
        } else {
            EXPECT_EQ(ray.leavesAt, -1) << "height " << h;
        }
    }
    EXPECT_EQ(outside, 4);
}

TEST(LensPanel, DrawingStaysInsideThePanel) {
    // A ghost's rays wander far off the lens, a title can be long: what is drawn stays in the panel.
    LensPanelSettings s;
    s.ghost = optics::Ghost{2, 1};
    s.lightDirectionLens = glm::normalize(glm::dvec3(0.0, 0.3, 1.0));
    const LensPanel p = layoutLensPanel(singlet(), s, kRect);
    OverlayBuilder ov;
    drawLensPanel(ov, p, "a title far longer than the panel is wide, which must be cut to fit inside it, "
                         "at either text scale", glm::vec4(1.0f));
    ASSERT_FALSE(ov.empty());
    for (const Vertex& v : ov.vertices()) {
        EXPECT_GE(v.positionPx.x, kRect.x - 3.0f);
        EXPECT_LE(v.positionPx.x, kRect.x + kRect.w + 3.0f);
        EXPECT_GE(v.positionPx.y, kRect.y - 3.0f);
        EXPECT_LE(v.positionPx.y, kRect.y + kRect.h + 3.0f);
    }
}

} // namespace
} // namespace fl::overlay
