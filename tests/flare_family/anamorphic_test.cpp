// Anamorphic streaks: spherical lenses have them off by default.
#include "flare_family/anamorphic.h"
#include "optics/lens_io.h"

#include <gtest/gtest.h>

namespace fl::test {
namespace {

TEST(Anamorphic, OffByDefaultForSphericalLenses) {
    const optics::Lens lens = optics::readLens(std::string(FLARELAB_REPO_DIR) + "/lenses/nikon-28-75mm.lens");
    EXPECT_FALSE(flare_family::defaultAnamorphic(lens));
    optics::Lens named = lens;
    named.name = "Test Anamorphic 50mm";
    EXPECT_TRUE(flare_family::defaultAnamorphic(named));
}

} // namespace
} // namespace fl::test
