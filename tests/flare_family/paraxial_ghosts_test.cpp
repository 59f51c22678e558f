// Paraxial ghosts (the screen-space sprites' model) against the exact ray tracer (traced_ghost.h), for every
// lens in lenses/, at its full aperture and at f/11: on axis the sprite's rms extent, and 0.5 degrees off it
// its centre (on axis both centres are 0 by symmetry), within 5% of the traced ghost's.
//
// Which ghosts, and why (docs/FLARE_FAMILY.md "Cheap path against the physical one"):
//  - bounded by the iris (the sprite is the iris's image). A ghost whose beam a lens rim bounds is drawn as a
//    disc, but such beams fill a lens element and are far from paraxial;
//  - unclipped: the traced bundle loses at most 1% of the rays through the iris to another clear aperture
//    (the paraxial model knows only the limiting aperture, so a partly vignetted ghost cannot agree);
//  - one branch: at most 1% of the traced energy enters beyond 1.5 radii of the paraxial entrance pupil (a
//    strongly curved path, e.g. the fisheye's 4,2, can also bring rays through the iris from far outside it:
//    a second part of the ghost that a paraxial model cannot know);
//  - paraxial: the marginal ray's largest angle of incidence on the path, from the paraxial trace itself,
//    at most 0.2 rad. Beyond it the reflection pairs' spherical aberration (which grows as its square) moves
//    the size by more than 5% for many ghosts: the method's limit, charted in the docs, not tested here;
//  - a traced rms radius of at least 1 mm: a nearly focused ghost's size is its aberration.
// The selection uses the paraxial model and where the traced rays enter and are lost, never the quantities
// compared.
#include "flare/flare_lens.h"
#include "flare_family/paraxial_compare.h"
#include "flare_family/paraxial_ghosts.h"
#include "optics/lens_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace fl::test {
namespace {

// Known misses inside the selection, each checked to still miss (so that a fix shows up here): lens file,
// ghost, f-number, angle. The Leica's 14,6 at f/11: on axis its size agrees (-0.3 %), but 0.5 degrees off the
// axis the traced centre is 0.81 mm from the image centre against the sprite's 1.19 mm (32 %): not explained
// yet (docs/FLARE_FAMILY.md).
struct KnownMiss {
    const char* lensFile;
    const char* ghost;
    double fNumber, sunDeg;
};
constexpr KnownMiss kKnownMisses[] = {{"leica-apo-summicron-m-35mm-f2-asph", "14,6", 11.0, 0.5}};

bool knownMiss(const std::string& lensFile, const std::string& ghost, double fNumber, double sunDeg) {
    for (const KnownMiss& k : kKnownMisses)
        if (lensFile == k.lensFile && ghost == k.ghost && fNumber == k.fNumber && sunDeg == k.sunDeg) return true;
    return false;
}

TEST(ParaxialGhosts, NearAxisCentreAndSizeAgreeWithTheTracedGhostsForEveryLens) {
    int lenses = 0, compared = 0, knownSeen = 0;
    for (const auto& entry : std::filesystem::directory_iterator(std::string(FLARELAB_REPO_DIR) + "/lenses")) {
        if (entry.path().extension() != ".lens") continue;
        const optics::Lens lens = optics::readLens(entry.path());
        ++lenses;
        int lensCompared = 0;
        for (double fNumber : {0.0, 11.0}) {
            flare_family::ParaxialCompareSettings s;
            s.top = 10;
            s.fNumber = fNumber;
            s.grid = 64;
            s.pilotGrid = 48;
            for (const auto& c : flare_family::compareParaxialWithTraced(lens, {0.0, 0.5}, s)) {
                if (c.clipped || c.otherBranch || !c.irisLimited || c.traced.extentMm < 1.0 ||
                    c.marginalIncidenceRad > 0.2)
                    continue;
                ++lensCompared;
                const std::string what = lens.name + " ghost " + optics::ghostLabel(c.ghost) + " f/" +
                                         std::to_string(fNumber) + " at " + std::to_string(c.sunAngleDeg) + " deg";
                const double scale = std::max(c.traced.extentMm, glm::length(c.traced.centroidMm));
                const bool agrees = c.sunAngleDeg == 0.0 ? std::abs(c.extentError) < 0.05
                                                         : c.centroidErrorMm < 0.05 * scale;
                if (knownMiss(entry.path().stem().string(), optics::ghostLabel(c.ghost), fNumber, c.sunAngleDeg)) {
                    ++knownSeen;
                    EXPECT_FALSE(agrees) << what << " agrees now: remove it from kKnownMisses";
                    continue;
                }
                if (c.sunAngleDeg == 0.0) {
                    EXPECT_LT(std::abs(c.extentError), 0.05)
                        << what << ": traced rms " << c.traced.extentMm << " mm, sprite " << c.paraxial.extentMm;
                    continue;
                }
                // The centre's error against its distance from the image centre (or the ghost's size, for a
                // ghost that stays near the centre).
                EXPECT_LT(c.centroidErrorMm, 0.05 * scale)
                    << what << ": traced centre " << c.traced.centroidMm.x << "," << c.traced.centroidMm.y
                    << " mm, sprite " << c.paraxial.centroidMm.x << "," << c.paraxial.centroidMm.y;
            }
        }
        std::printf("%s: %d comparisons\n", lens.name.c_str(), lensCompared);
        compared += lensCompared;
    }
    EXPECT_GE(lenses, 13);
    EXPECT_EQ(knownSeen, int(std::size(kKnownMisses)));
    // Not vacuous: 76 of the 13 lenses x 2 apertures x 10 ghosts x 2 angles qualify (2026-12-14).
    EXPECT_GT(compared, 60);
}

// The limiting aperture: closing the iris only makes it more limiting (a ghost the iris bounds when open stays
// so when closed); opening it lets lens rims bound some front-element ghosts, whose sprite is then smaller than
// the iris's image would be. Iris-bounded both times, the sprite scales with the iris exactly.
TEST(ParaxialGhosts, TheIrisOrALensRimBoundsTheBeam) {
    const optics::Lens lens = optics::readLens(std::string(FLARELAB_REPO_DIR) + "/lenses/nikon-28-75mm.lens");
    const auto closed = flare_family::paraxialGhosts(flare::lensAtFNumber(lens, 32.0), 1);
    const auto open = flare_family::paraxialGhosts(flare::lensAtFNumber(lens, 2.0), 1);
    int rimWhenOpenOnly = 0;
    for (size_t i = 0; i < closed.ghosts.size(); ++i) {
        const auto& c = closed.ghosts[i];
        const auto& o = open.ghosts[i];
        if (!c.valid || !o.valid) continue;
        if (o.stopLimited[0]) {
            EXPECT_TRUE(c.stopLimited[0]) << optics::ghostLabel(c.ghost);
            EXPECT_NEAR(o.scale[0] / c.scale[0], 1.0, 1e-9) << optics::ghostLabel(c.ghost);
        } else if (c.stopLimited[0]) {
            ++rimWhenOpenOnly;
            // c.scale is the iris's image per iris radius (A_g / A_s): at the open iris that image would be
            // larger than the rim's.
            EXPECT_LT(std::abs(o.scale[0]), std::abs(c.scale[0])) << optics::ghostLabel(c.ghost);
        }
    }
    EXPECT_GT(rimWhenOpenOnly, 0);
}

} // namespace
} // namespace fl::test
