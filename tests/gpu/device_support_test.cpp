// The start-up check of what the program needs beyond Vulkan 1.3: lavapipe has all of it, and a device that
// lacks a need is refused with the need's name and its user.
#include "gpu/device_support.h"
#include "support/gpu_test.h"

#include <gtest/gtest.h>

namespace fl::test {
namespace {

TEST_F(GpuTest, LavapipeHasEveryNeed) {
    const std::vector<gpu::DeviceNeed> needs = gpu::deviceNeeds(ctx.physicalDevice);
    EXPECT_GE(needs.size(), 9u);
    EXPECT_EQ(gpu::missingNeeds(needs), "");
}

TEST(DeviceSupport, AMissingNeedIsNamedWithItsUser) {
    std::vector<gpu::DeviceNeed> needs = {{"fillModeNonSolid", "the flare's grid view (wireframe)", false},
                                          {"synchronization2", "every barrier", true},
                                          {"R32_SFLOAT SAMPLED_IMAGE_FILTER_LINEAR", "the aperture", false}};
    EXPECT_EQ(
        gpu::missingNeeds(needs),
        "fillModeNonSolid (the flare's grid view (wireframe)); R32_SFLOAT SAMPLED_IMAGE_FILTER_LINEAR (the aperture)");
}

} // namespace
} // namespace fl::test
