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
        check(repoLens(lensPath), lensPath, sunXDeg, labels);
    }
    void check(const optics::Lens& lens, const std::string& lensPath, double sunXDeg,
               const std::vector<std::string>& labels) {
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
// The Planar with four surfaces made extended aspheres: odd powers on surfaces 1 and 3, even powers of rho
// on 4 and 8, departures of some 10-50 um at the rim (20 terms on surface 1), normalised to the clear aperture
// or to a smaller radius (the upload renormalises).
optics::Lens planarWithExtendedAspheres() {
    optics::Lens lens = repoLens("lenses/zeiss-planar-50mm-f1.4.lens");
    auto make = [&](int surface, optics::SurfaceKind kind, double normScale, std::vector<double> terms) {
        optics::Surface& s = lens.surfaces[size_t(surface - 1)];
        s.kind = kind;
        s.normRadiusMm = s.semiApertureMm * normScale;
        s.extendedTermsMm = std::move(terms);
    };
    std::vector<double> twenty(20, 0.0);
    twenty[2] = 0.03, twenty[3] = -0.02, twenty[4] = 0.008, twenty[6] = -0.002, twenty[19] = 1e-4;
    make(1, optics::SurfaceKind::OddAsphere, 1.0, twenty);
    make(3, optics::SurfaceKind::OddAsphere, 0.5, {0.0, 0.0, -2e-3, 1.5e-3, -3e-4});
    make(4, optics::SurfaceKind::ExtendedAsphere, 1.0, {0.0, 0.04, -0.02, 0.005});
    make(8, optics::SurfaceKind::ExtendedAsphere, 0.25, {0.0, 2e-4, -5e-6, 1e-7});
    optics::validateLens(lens, "planar with extended aspheres");
    return lens;
}

TEST_F(FlareTracerMatch, ExtendedAspheres) {
    check(planarWithExtendedAspheres(), "planar+extended", 15.0, {"8,3", "4,2", "3,1"});
}
TEST_F(FlareTracerMatch, DoubleGauss) { check("lenses/dgauss-50mm.lens", 5.0, {"9,5", "5,4"}); }

} // namespace
} // namespace fl::test
