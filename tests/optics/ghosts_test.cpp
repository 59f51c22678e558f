#include "core/error.h"
#include "optics/ghosts.h"
#include "test_lenses.h"

#include <gtest/gtest.h>

#include <set>

namespace fl::optics {
namespace {

TEST(Ghosts, CountIsNChooseTwoOverReflectingSurfaces) {
    const struct {
        const char* file;
        size_t ghosts;
    } lenses[] = {{"nikon-28-75mm.lens", 351}, {"angenieux.lens", 91}, {"dgauss-50mm.lens", 45}};
    for (const auto& l : lenses) {
        const Lens lens = test::libraryLens(l.file);
        const std::vector<Ghost> ghosts = enumerateGhosts(lens);
        const size_t n = static_cast<size_t>(lens.refractingSurfaceCount());
        EXPECT_EQ(ghosts.size(), n * (n - 1) / 2) << l.file;
        EXPECT_EQ(ghosts.size(), l.ghosts) << l.file;
        std::set<std::pair<int, int>> unique;
        for (const Ghost& g : ghosts) {
            EXPECT_LT(g.b, g.a);
            EXPECT_FALSE(lens.surfaces[static_cast<size_t>(g.a)].isStop());
            EXPECT_FALSE(lens.surfaces[static_cast<size_t>(g.b)].isStop());
            unique.insert({g.a, g.b});
        }
        EXPECT_EQ(unique.size(), ghosts.size());
        // The front surface is a valid second bounce.
        EXPECT_EQ(ghosts.front().b, 0);
    }
}

TEST(Ghosts, PathsAndStopCrossings) {
    const Lens lens = test::libraryLens("nikon-28-75mm.lens"); // stop at index 14
    const Ghost g{20, 3};
    EXPECT_TRUE(crossesStopThrice(lens, g));
    EXPECT_FALSE(crossesStopThrice(lens, Ghost{10, 3}));
    const std::vector<PathStep> p = ghostPath(lens, g);
    int stops = 0, reflections = 0;
    for (const PathStep& s : p) stops += s.surface == 14, reflections += s.reflect;
    EXPECT_EQ(stops, 3);
    EXPECT_EQ(reflections, 2);
    EXPECT_EQ(p.size(), lens.surfaces.size() + 2 * (20 - 3));
    EXPECT_EQ(parseGhost(lens, "21,4"), g);
    EXPECT_EQ(parseGhost(lens, "4,21"), g);
    EXPECT_THROW(parseGhost(lens, "15,3"), UserError); // the stop
    EXPECT_THROW(parseGhost(lens, "30,3"), UserError);
    EXPECT_THROW(parseGhost(lens, "x"), UserError);
}

} // namespace
} // namespace fl::optics
