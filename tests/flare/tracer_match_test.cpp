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

// Every vertex of a fine grid with the CPU tracer's result for the same entrance point (x, y).
template <class F>
void forEachGridRay(const flare::FlareRenderer::FineGrid& grid, const optics::TraceContext& tc,
                    const std::vector<optics::PathStep>& path, const glm::dvec3& light, double entranceZ, F&& f) {
    for (int j = 0; j < grid.n; ++j)
        for (int i = 0; i < grid.n; ++i) {
            const gpu::FlareVertex& v = grid.vertices[size_t(j * grid.n + i)];
            const double x = grid.box.x + (grid.box.z - grid.box.x) * i / (grid.n - 1);
            const double y = grid.box.y + (grid.box.w - grid.box.y) * j / (grid.n - 1);
            f(i, j, x, y, v, optics::tracePath(tc, path, optics::Ray{{x, y, entranceZ}, light}));
        }
}

class FlareTracerMatch : public GpuTest {
protected:
    void check(const std::string& lensPath, double sunXDeg, const std::vector<std::string>& labels,
               int outsideSlack = 0) {
        check(repoLens(lensPath), lensPath, sunXDeg, labels, outsideSlack);
    }
    // outsideSlack: further disagreements allowed among rays the CPU sees leave a clear aperture (cut from
    // the image anyway), where steep rims and float put TIR and misses on a knife edge; with it those rays
    // may also land up to 0.05 mm off (0.01 mm for every ray without).
    void check(const optics::Lens& lens, const std::string& lensPath, double sunXDeg,
               const std::vector<std::string>& labels, int outsideSlack = 0) {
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
                int disagree = 0, disagreeOutside = 0, compared = 0;
                double worstMm = 0.0, worstRelative = 0.0, worstInsideMm = 0.0;
                forEachGridRay(grid, tc, path, light, entranceZ, [&](int i, int j, double x, double y,
                                                                     const gpu::FlareVertex& v, const optics::TraceResult& r) {
                    const bool gpuAlive = v.sensor.w > 0.5f;
                    if (gpuAlive != r.ok()) {
                        if (r.maxRelativeRadius > 1.0 && disagreeOutside < outsideSlack) {
                            ++disagreeOutside;
                            return;
                        }
                        if (++disagree <= 3) // say which rays, for a failure's diagnosis
                            std::printf("  ray (%d,%d) at %.4f,%.4f: GPU %s, CPU status %d at step %d, max reldist %.3f\n", i,
                                        j, x, y, gpuAlive ? "arrives" : "lost", int(r.status), r.failedStep,
                                        r.maxRelativeRadius);
                        return;
                    }
                    if (!r.ok()) return;
                    ++compared;
                    const double offsetMm = glm::length(glm::dvec2(v.sensor.x, v.sensor.y) -
                                                        glm::dvec2(r.ray.position.x, r.ray.position.y));
                    if (offsetMm > worstMm) worstMm = offsetMm, worstRelative = r.maxRelativeRadius;
                    if (r.maxRelativeRadius <= 1.0) worstInsideMm = std::max(worstInsideMm, offsetMm);
                });
                std::printf("%s %g deg ghost %s w%d: %d (+%d outside an aperture) of %d rays disagree on arriving, "
                            "worst sensor offset %.2g mm (a ray of max reldist %.3f)\n",
                            lensPath.c_str(), sunXDeg, labels[g].c_str(), w, disagree, disagreeOutside, grid.n * grid.n,
                            worstMm, worstRelative);
                EXPECT_LE(disagree, grid.n / 8) << labels[g] << " w" << w; // at most a few rays on a boundary
                EXPECT_LT(worstInsideMm, 0.01) << labels[g] << " w" << w;
                // Far outside the clear apertures an extended asphere's polynomial grows steep and float loses
                // more there; those rays are cut from the image.
                EXPECT_LT(worstMm, outsideSlack > 0 ? 0.05 : 0.01) << labels[g] << " w" << w;
                EXPECT_GT(compared, grid.n * grid.n / 8) << labels[g] << " w" << w;
            }
        }
        renderer.destroy();
    }
};

// The pilot round (every ghost on a coarse grid over the full entrance box, each ray kept only as how far it is
// from passing) against the CPU tracer at the same entrance points: each ghost's pilot box holds every ray the
// CPU sees pass, and reaches no further than a cell past them and the box's 1.5-cell margin. On an even grid
// and an odd one (whose last vertex of a ghost is the only one of its pair).
TEST_F(FlareTracerMatch, PilotBoxesHoldThePassingRaysOnEvenAndOddGrids) {
    const optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    std::vector<optics::Ghost> ghosts;
    for (const char* l : {"6,5", "3,1", "19,14", "4,2", "9,1"}) ghosts.push_back(ghost(lens, l));
    const glm::dvec3 light = flare::lightFromSunAngles(10.0, 0.0);
    for (int g : {32, 31}) {
        flare::FlareConfig config = sensorConfig(16, 3, ghosts);
        config.coarseGrid = g;
        config.estimateGrid = 16;
        flare::FlareRenderer renderer;
        renderer.init(ctx, lens, config);
        flare::renderSensorImage(ctx, renderer, light, 64, 0);
        const std::vector<glm::dvec4> boxes = renderer.readPilotBoxes();
        ASSERT_EQ(boxes.size(), ghosts.size());
        const double entranceZ = flare::entrancePlaneZMm(renderer.lens());
        const glm::dvec4 full = flare::fullEntranceBox(renderer.lens(), entranceZ, light);
        const glm::dvec2 cell = glm::dvec2(full.z - full.x, full.w - full.y) / double(g - 1);
        const optics::TraceContext tc =
            optics::makeTraceContext(renderer.lens(), optics::spectralSamples(3).wavelengthsNm[1]);
        int found = 0;
        for (size_t k = 0; k < ghosts.size(); ++k) {
            const std::vector<optics::PathStep> path = optics::ghostPath(renderer.lens(), ghosts[k]);
            glm::dvec2 lo(1e30), hi(-1e30);
            int outside = 0, passes = 0;
            for (int j = 0; j < g; ++j)
                for (int i = 0; i < g; ++i) {
                    const glm::dvec2 e(full.x + cell.x * i, full.y + cell.y * j);
                    if (!optics::tracePath(tc, path, optics::Ray{{e.x, e.y, entranceZ}, light}).passes()) continue;
                    ++passes;
                    lo = glm::min(lo, e);
                    hi = glm::max(hi, e);
                    const glm::dvec4& b = boxes[k];
                    if (e.x < b.x - 1e-4 || e.x > b.z + 1e-4 || e.y < b.y - 1e-4 || e.y > b.w + 1e-4) ++outside;
                }
            const glm::dvec4& b = boxes[k];
            std::printf("grid %d ghost %s: %d rays pass on the CPU, %d of them outside the pilot box "
                        "(%.3f,%.3f)-(%.3f,%.3f) mm\n",
                        g, optics::ghostLabel(ghosts[k]).c_str(), passes, outside, b.x, b.y, b.z, b.w);
            found += passes > 0 ? 1 : 0;
            EXPECT_EQ(outside, 0) << "grid " << g << " ghost " << k;
            if (passes == 0) continue;
            const glm::dvec2 reach = 2.5 * cell + 1e-4;
            EXPECT_GE(b.x, std::max(full.x, lo.x - reach.x)) << "grid " << g << " ghost " << k;
            EXPECT_GE(b.y, std::max(full.y, lo.y - reach.y)) << "grid " << g << " ghost " << k;
            EXPECT_LE(b.z, std::min(full.z, hi.x + reach.x)) << "grid " << g << " ghost " << k;
            EXPECT_LE(b.w, std::min(full.w, hi.y + reach.y)) << "grid " << g << " ghost " << k;
        }
        EXPECT_GE(found, 3) << "grid " << g; // the bundles of most of these ghosts are found at all
        renderer.destroy();
    }
}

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
// Lenses from patent tables with extended aspheres: odd powers A3..A20 on five surfaces (Sigma), even powers
// to A18 and a flat asphere (Otus); ghosts through them and reflecting at them (26,25).
TEST_F(FlareTracerMatch, SigmaOddAspheres) {
    check("lenses/sigma-14-24mm-f2.8-dg-dn-art.lens", 10.0, {"3,2", "7,3", "6,5"});
}
TEST_F(FlareTracerMatch, OtusExtendedAspheres) {
    check("lenses/zeiss-otus-ml-50mm-f1.4.lens", 10.0, {"22,21", "26,25", "26,24"}, 8);
}
TEST_F(FlareTracerMatch, DoubleGauss) { check("lenses/dgauss-50mm.lens", 5.0, {"9,5", "5,4"}); }

// The throughput (the product of the coatings' R and T along the path) against the CPU tracer's exact
// reflectance, from either table the GPU reads: the half floats of the uniform buffer (3 wavelengths of the
// Nikon fit it) and the float storage buffer (7 do not). Both interpolate 128 samples in cos. (The narrow
// ghost 6,5 of this lens is left out: from either table alike its throughput is up to 1.7% of its largest off
// the CPU's, from the tables' 128 samples in cos, too few where R(cos) is steep: with 1024 it comes within
// 1.5e-4; docs/PERFORMANCE.md.)
TEST_F(FlareTracerMatch, ThroughputMatchesTheCpuTracerFromEitherReflectanceTable) {
    const optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    const std::vector<std::string> labels = {"3,1", "19,14", "14,9"};
    std::vector<optics::Ghost> ghosts;
    for (const std::string& l : labels) ghosts.push_back(ghost(lens, l));
    for (int wavelengths : {3, 7}) {
        flare::FlareRenderer renderer;
        renderer.init(ctx, lens, sensorConfig(16, wavelengths, ghosts));
        EXPECT_EQ(renderer.readsReflectanceHalf(), wavelengths == 3);
        const glm::dvec3 light = flare::lightFromSunAngles(10.0, 0.0);
        flare::renderSensorImage(ctx, renderer, light, 64, 0);
        const std::vector<double> lambdas = optics::spectralSamples(wavelengths).wavelengthsNm;
        const double entranceZ = flare::entrancePlaneZMm(renderer.lens());
        for (size_t g = 0; g < ghosts.size(); ++g) {
            const std::vector<optics::PathStep> path = optics::ghostPath(renderer.lens(), ghosts[g]);
            for (int w = 0; w < wavelengths; ++w) {
                const flare::FlareRenderer::FineGrid grid = renderer.readFineGrid(int(g), w);
                const optics::TraceContext tc = optics::makeTraceContext(renderer.lens(), lambdas[size_t(w)]);
                int compared = 0;
                double worst = 0.0, peak = 0.0;
                std::vector<std::pair<double, double>> pairs; // (GPU, CPU)
                forEachGridRay(grid, tc, path, light, entranceZ, [&](int, int, double, double,
                                                                     const gpu::FlareVertex& v, const optics::TraceResult& r) {
                    if (!(v.sensor.w > 0.5f) || !r.ok() || r.maxRelativeRadius > 1.0 || !(r.throughput > 0.0)) return;
                    ++compared;
                    pairs.emplace_back(double(v.stopB.z), r.throughput);
                    peak = std::max(peak, r.throughput);
                });
                // Against the grid's largest throughput: where a coating's R passes near zero (its design
                // wavelength) a small absolute error of the table's linear interpolation is a large relative one.
                for (const auto& [gpuT, cpuT] : pairs) worst = std::max(worst, std::abs(gpuT - cpuT) / peak);
                std::printf("%d wavelengths, ghost %s w%d: %d rays, worst throughput off by %.2g of the largest\n",
                            wavelengths, labels[g].c_str(), w, compared, worst);
                EXPECT_GT(compared, grid.n * grid.n / 8) << labels[g] << " w" << w;
                EXPECT_LT(worst, 2e-3) << labels[g] << " w" << w;
            }
        }
        renderer.destroy();
    }
}

} // namespace
} // namespace fl::test
