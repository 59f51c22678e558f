#include "scene/exposure.h"

#include <gtest/gtest.h>

using namespace fl::scene;

// Hand-computed: sunny 16 is f/16, 1/125 s, ISO 100: log2(256 * 125) = 14.9658.
TEST(Exposure, SunnySixteenIsEv15) {
    PhysicalCamera camera;  // defaults are sunny 16
    EXPECT_NEAR(ev100FromCamera(camera), 14.96578, 1e-4);
    // 1 / (1.2 * 32000) = 2.6042e-5
    EXPECT_NEAR(exposureFromCamera(camera), 2.604167e-5, 1e-9);
}

TEST(Exposure, IsoAndShutter) {
    // f/2.8, 1/60 s, ISO 400: log2(7.84 * 60 * 0.25) = log2(117.6) = 6.8777
    PhysicalCamera camera{2.8f, 1.0f / 60.0f, 400.0f};
    EXPECT_NEAR(ev100FromCamera(camera), 6.87774, 1e-4);
    EXPECT_NEAR(exposureFromEv100(0.0f), 1.0 / 1.2, 1e-7);
    EXPECT_NEAR(exposureFromEv100(10.0f), 1.0 / 1228.8, 1e-9);
}
