// The GPU tracer (flare_common.h, float) against the optics core's exact tracer (double), vertex by vertex:
// for the brightest ghosts of several lenses and sun angles, every fine-grid ray is traced on the CPU from
// the same entrance point; both must agree on whether the ray arrives, and where it lands on the sensor.
#include "flare_test_util.h"
#include "support/gpu_test.h"

#include "flare/flare_lens.h"
#include "optics/spectrum.h"
#include "optics/trace.h"

#include <cmath>
#include <cstdio>

namespace fl::test {
namespace {

class FlareTracerMatch : public GpuTest {
protected:
    void check(const std::string& lensPath, double sunXDeg, const std::vector<std::string>& labels) {
        const optics::Lens lens = repoLens(lensPath);
        std::vector<optics::Ghost> ghosts;
        for (const std::string& l : labels) ghosts.push_back(ghost(lens, l));
        flare::FlareRenderer renderer;
        renderer.init(ctx, lens, sensorConfig(32, 3, ghosts));
        const glm::dvec3 light = flare::lightFromSunAngles(sunXDeg, 0.0);
        flare::renderSensorImage(ctx, renderer, light, 64, 0);
        const std::vector<double> lambdas = optics::spectralSamples(3).wavelengthsNm;
        const double entranceZ = flare::entrancePlaneZMm(renderer.lens());
        for (size_t g = 0; g < ghosts.size(); ++g) {
            const std::vector<optics::PathStep> path = optics::ghostPath(renderer.lens(), ghosts[g]);
            for (int w = 0; w < 3; ++w) {
                const flare::FlareRenderer::FineGrid grid = renderer.readFineGrid(int(g), w);
                ASSERT_EQ(grid.vertices.size(), size_t(grid.n * grid.n)) << labels[g];
                const optics::TraceContext tc = optics::makeTraceContext(renderer.lens(), lambdas[size_t(w)]);
                int disagree = 0, compared = 0;
                double worstMm = 0.0;
                for (int j = 0; j < grid.n; ++j)
                    for (int i = 0; i < grid.n; ++i) {
                        const gpu::FlareVertex& v = grid.vertices[size_t(j * grid.n + i)];
                        const double x = grid.box.x + (grid.box.z - grid.box.x) * i / (grid.n - 1);
                        const double y = grid.box.y + (grid.box.w - grid.box.y) * j / (grid.n - 1);
                        const optics::TraceResult r = optics::tracePath(tc, path, optics::Ray{{x, y, entranceZ}, light});
                        const bool gpuAlive = v.sensor.w > 0.5f;
                        if (gpuAlive != r.ok()) {
                            ++disagree;
                            continue;
                        }
                        if (!r.ok()) continue;
                        ++compared;
                        worstMm = std::max(worstMm, glm::length(glm::dvec2(v.sensor.x, v.sensor.y) -
                                                                glm::dvec2(r.ray.position.x, r.ray.position.y)));
                    }
                std::printf("%s %g deg ghost %s w%d: %d of %d rays disagree on arriving, worst sensor offset %.2g mm\n",
                            lensPath.c_str(), sunXDeg, labels[g].c_str(), w, disagree, grid.n * grid.n, worstMm);
                EXPECT_LE(disagree, grid.n / 8) << labels[g] << " w" << w; // at most a few rays on a boundary
                EXPECT_LT(worstMm, 0.01) << labels[g] << " w" << w;
                EXPECT_GT(compared, grid.n * grid.n / 8) << labels[g] << " w" << w;
            }
        }
        renderer.destroy();
    }
};

TEST_F(FlareTracerMatch, Nikon) { check("lenses/nikon-28-75mm.lens", 10.0, {"6,5", "3,1", "19,14"}); }
TEST_F(FlareTracerMatch, Planar) { check("lenses/zeiss-planar-50mm-f1.4.lens", 15.0, {"8,3", "4,2", "3,1"}); }
TEST_F(FlareTracerMatch, DoubleGauss) { check("lenses/dgauss-50mm.lens", 5.0, {"9,5", "5,4"}); }

} // namespace
} // namespace fl::test
