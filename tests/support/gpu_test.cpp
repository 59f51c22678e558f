#include "support/gpu_test.h"

namespace fl::test {

void GpuTest::SetUp() {
    gpu::ContextOptions options;
    options.validate = true;
    gpu::createContext(ctx, options);
}

void GpuTest::TearDown() {
    gpu::destroyContext(ctx);
    EXPECT_EQ(ctx.validation->total(), 0u) << "validation messages during the test (printed above)";
}

} // namespace fl::test
