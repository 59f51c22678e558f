#pragma once
// Base fixture of every GPU test: a Vulkan context on the default device with the validation layer on.
// Any validation message of warning or error severity during the test fails it.

#include "gpu/context.h"

#include <gtest/gtest.h>

namespace fl::test {

class GpuTest : public ::testing::Test {
protected:
    void SetUp() override;
    void TearDown() override;
    gpu::Context ctx;
};

} // namespace fl::test
