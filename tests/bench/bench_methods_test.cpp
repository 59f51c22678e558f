// A configuration compared with itself has no error: two separate runs of the same method (own renderer,
// own targets) give the same image bit for bit, and it is not empty. Both kinds of method.
#include "bench/bench_methods.h"
#include "bench/image_error.h"
#include "optics/lens_io.h"
#include "support/gpu_test.h"
#include "support/run_cli.h"

namespace fl::test {
namespace {

class BenchMethods : public GpuTest {};

TEST_F(BenchMethods, AConfigurationAgainstItselfHasNoError) {
    const optics::Lens lens = optics::readLens(repoPath("lenses/dgauss-50mm.lens")); // 45 ghosts: short on lavapipe
    bench::MethodListOptions mo;
    mo.quick = true;
    const std::vector<bench::BenchMethod> methods = bench::benchMethods(mo, optics::enumerateGhosts(lens).size());
    bench::BenchScene scene;
    scene.lightDirection = flare::lightFromSunAngles(10.0, 0.0);
    scene.sunScale = 25.0;
    scene.compareWidth = 64;
    scene.topGhosts = {0, 5};
    bench::TimingSettings timing;
    timing.width = 128, timing.height = 72;
    timing.warmup = 0, timing.frames = 1;
    for (const std::string name : {"adaptive-c1e-03", "preset-default", "paraxial-w3-c1e-03"}) {
        const auto m = std::find_if(methods.begin(), methods.end(), [&](const auto& x) { return x.name == name; });
        ASSERT_NE(m, methods.end()) << name;
        const bench::MethodRun a = bench::runMethod(ctx, lens, *m, scene, timing);
        const bench::MethodRun b = bench::runMethod(ctx, lens, *m, scene, timing);
        EXPECT_GT(bench::imageSum(a.image), 0.0) << name;
        const bench::ImageError e = bench::imageError(b.image, a.image);
        EXPECT_EQ(e.l1, 0.0) << name;
        EXPECT_EQ(e.rmse, 0.0) << name;
        EXPECT_EQ(a.nonFinite, 0u) << name << ": " << a.nonFiniteWhere;
        ASSERT_EQ(a.topImages.size(), b.topImages.size());
        for (size_t t = 0; t < a.topImages.size(); ++t) EXPECT_EQ(bench::imageError(b.topImages[t], a.topImages[t]).l1, 0.0);
    }
}

} // namespace
} // namespace fl::test
