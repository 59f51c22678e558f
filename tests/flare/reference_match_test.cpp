// At CI size: GPU ghosts (sensor images) against the brute-force reference of the optics
// core for the Nikon 28-75mm at 5 degrees: total energy within 5% at grid 64, relative L1 within 10% above
// the reference's own noise, and both errors larger at grid 16. The full matrix: `flarelab flare compare`.
#include "flare/flare_quality.h"
#include "flare_test_util.h"
#include "optics/coating.h"
#include "support/gpu_test.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace fl::test {
namespace {

class FlareReference : public GpuTest {};

// The reference of some ghosts alone, a layer per ghost, a sun sunXDeg off the axis (a point, or a disc), its
// wavelengths weighted into RGB as the GPU's are.
optics::ReferenceImage ghostReference(const optics::Lens& lens, const std::vector<optics::Ghost>& ghosts,
                                      double sunXDeg, long raysPerPath, int width, int wavelengths, uint64_t seed,
                                      double sunDiameterDeg = 0.0) {
    optics::ReferenceSettings r;
    r.sunXDeg = sunXDeg;
    r.sunDiameterDeg = sunDiameterDeg;
    r.raysPerPath = raysPerPath;
    r.width = width;
    r.wavelengths = wavelengths;
    r.weighting = flare::chooseSpectralWeighting(lens, wavelengths); // the GPU's, at the same wavelengths
    r.ghosts = ghosts;
    r.layerPerPath = true;
    r.includeDirect = false;
    r.seed = seed;
    return optics::renderGhostReference(lens, r);
}

TEST_F(FlareReference, NikonGhostsMatchTheReference) {
    const optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    // Two of the brightest ghosts and one that crosses the stop three times (b < stop < a).
    const std::vector<optics::Ghost> ghosts = {ghost(lens, "6,5"), ghost(lens, "3,1"), ghost(lens, "19,14")};
    ASSERT_TRUE(optics::crossesStopThrice(lens, ghosts[2]));
    const int wavelengths = 4, width = 48;
    const optics::ReferenceImage ref = ghostReference(lens, ghosts, 5.0, 300000, width, wavelengths, 1);
    const optics::ReferenceImage ref2 = ghostReference(lens, ghosts, 5.0, 300000, width, wavelengths, 2);
    const glm::dvec3 light = flare::lightFromSunAngles(5.0, 0.0);
    const double pixelArea = ref.pixelWidthMm * ref.pixelHeightMm;

    std::vector<double> energy16, l116;
    double sum16 = 0.0, sum64 = 0.0;
    for (int grid : {16, 64}) {
        flare::FlareRenderer renderer;
        renderer.init(ctx, lens, sensorConfig(grid, wavelengths, ghosts));
        for (size_t i = 0; i < ghosts.size(); ++i) {
            const flare::SensorImage gpu = flare::renderSensorImage(ctx, renderer, light, ref.width, ref.height, int(i));
            std::vector<float> mean = ref.pathRgba[i];
            for (size_t p = 0; p < mean.size(); ++p) mean[p] = 0.5f * (mean[p] + ref2.pathRgba[i][p]);
            const double refPower = flare::imagePowerMm2(mean, pixelArea);
            const double energyError = std::abs(flare::imagePowerMm2(gpu.rgba, pixelArea) / refPower - 1.0);
            const double l1 = flare::relativeL1(gpu.rgba, mean);
            const double noise = 0.5 * flare::relativeL1(ref.pathRgba[i], ref2.pathRgba[i]);
            const std::string label = optics::ghostLabel(ghosts[i]);
            std::printf("ghost %s grid %d: energy error %.2f%%, L1 %.2f%% (reference noise %.2f%%)\n", label.c_str(),
                        grid, 100.0 * energyError, 100.0 * l1, 100.0 * noise);
            if (grid == 16) {
                energy16.push_back(energyError);
                l116.push_back(l1);
                continue;
            }
            EXPECT_LT(energyError, 0.05) << label;
            EXPECT_LT(l1, 0.10 + 2.0 * noise) << label; // noise: the reference's own, at CI ray counts
            sum64 += l1;
            sum16 += l116[i];
        }
        renderer.destroy();
    }
    // Small ghosts keep a pixel-edge error at this image size; summed over the ghosts the error shrinks.
    EXPECT_LT(sum64, 0.95 * sum16) << "the L1 error must shrink from grid 16 to 64";
}

// One ghost's reference as two halves of seeds 1 and 2: their mean image, its power (mm^2), half their L1 (the
// reference's own noise) and the standard error of the mean's power.
struct TwoHalves {
    std::vector<float> mean;
    double pixelArea = 0.0, powerMm2 = 0.0, noiseL1 = 0.0, relativeError = 0.0;
    int width = 0, height = 0;
};
TwoHalves twoHalves(const optics::Lens& lens, const optics::Ghost& g, double sunXDeg, long raysPerHalf, int width,
                    int wavelengths) {
    const optics::ReferenceImage a = ghostReference(lens, {g}, sunXDeg, raysPerHalf, width, wavelengths, 1);
    const optics::ReferenceImage b = ghostReference(lens, {g}, sunXDeg, raysPerHalf, width, wavelengths, 2);
    TwoHalves h;
    h.mean = a.pathRgba[0];
    for (size_t p = 0; p < h.mean.size(); ++p) h.mean[p] = 0.5f * (h.mean[p] + b.pathRgba[0][p]);
    h.pixelArea = a.pixelWidthMm * a.pixelHeightMm;
    h.powerMm2 = flare::imagePowerMm2(h.mean, h.pixelArea);
    h.noiseL1 = 0.5 * flare::relativeL1(a.pathRgba[0], b.pathRgba[0]);
    h.relativeError = 0.5 * std::hypot(a.paths[0].relativeError(), b.paths[0].relativeError());
    h.width = a.width, h.height = a.height;
    return h;
}

// Grids by need at the cuts (FlareConfig::cutLossBudget). On the fisheye's front group the ghost 4,2 at 30 and
// 40 degrees has clear-aperture edges that curve within a cell of the default preset's 16 x 16 grid and rays
// that meet total internal reflection inside its bundle: its linear cuts and dropped triangles lost a quarter
// of its energy. Raised by need, it keeps the reference's energy (the image at the bar the other comparisons
// keep); without the need it loses more than a tenth, so the case still shows what is guarded against.
TEST_F(FlareReference, FisheyeFrontGroupGhostKeepsItsEnergyOnTheDefaultGrids) {
    const optics::Lens lens = repoLens("lenses/nikon-af-fisheye-10.5mm-f2.8g.lens");
    const std::vector<optics::Ghost> ghosts = {ghost(lens, "4,2")};
    const int wavelengths = 3, width = 64;
    for (double sunDeg : {30.0, 40.0}) {
        const TwoHalves ref = twoHalves(lens, ghosts[0], sunDeg, 100000, width, wavelengths);
        const std::vector<float>& mean = ref.mean;
        const double pixelArea = ref.pixelArea, refPower = ref.powerMm2, noise = ref.noiseL1, stderr_ = ref.relativeError;
        ASSERT_GT(refPower, 0.0);
        const glm::dvec3 light = flare::lightFromSunAngles(sunDeg, 0.0);
        double energyError[2], l1[2];
        int grid[2], gridBefore[2];
        for (int need = 0; need < 2; ++need) {
            flare::FlareConfig config =
                flare::withFlareQuality(sensorConfig(0, wavelengths, ghosts), flare::FlareQuality::Default);
            config.replanDeg = 0.0;
            if (need == 0) config.cutLossBudget = 0.0;
            flare::FlareRenderer renderer;
            renderer.init(ctx, lens, config);
            const flare::SensorImage gpu = flare::renderSensorImage(ctx, renderer, light, ref.width, ref.height, 0);
            EXPECT_TRUE(allFinite(gpu.rgba));
            energyError[need] = flare::imagePowerMm2(gpu.rgba, pixelArea) / refPower - 1.0;
            l1[need] = flare::relativeL1(gpu.rgba, mean);
            const flare::GhostPlanInfo plan = renderer.readStats().ghosts.at(0);
            grid[need] = plan.grid;
            gridBefore[need] = plan.gridBeforeCuts;
            renderer.destroy();
        }
        std::printf("fisheye 4,2 at %g deg: grid %d: energy %+.2f%%, L1 %.2f%%; raised at the cuts %d -> %d: energy "
                    "%+.2f%%, L1 %.2f%% (reference stderr %.2f%%, noise L1 %.2f%%)\n",
                    sunDeg, grid[0], 100.0 * energyError[0], 100.0 * l1[0], gridBefore[1], grid[1],
                    100.0 * energyError[1], 100.0 * l1[1], 100.0 * stderr_, 100.0 * noise);
        EXPECT_EQ(grid[0], gridBefore[0]) << "no budget: nothing raised";
        EXPECT_GT(grid[1], gridBefore[1]) << sunDeg << " deg: the need at the cuts raises the grid";
        EXPECT_LT(std::abs(energyError[1]), std::max(0.03, 3.0 * stderr_)) << sunDeg << " deg";
        EXPECT_LT(l1[1], 0.10 + 2.0 * noise) << sunDeg << " deg";
        EXPECT_LT(energyError[0], -0.10) << sunDeg << " deg: the case no longer shows the loss the need guards against";
    }
}

// One path for every wavelength only where the wavelengths pass over the same area (FlareConfig::sharedPathArea):
// the fisheye's 6,5 at 40 degrees lands its wavelengths within a pixel, but their passing areas on the
// estimating grid differ by more than 3%: on one path its red gained 12.5% and its blue lost 10.8% (the middle
// wavelength's area for all), and with the coatings the program gives the lens (auto) the red carries most, so
// the sum gained 8.6% (uncoated the two cancel in the sum). Kept off one path every channel matches the
// reference; with the rule off it goes on one path and gains more than 5%.
TEST_F(FlareReference, VignettedWavelengthsStayOffOnePath) {
    optics::Lens lens = repoLens("lenses/nikon-af-fisheye-10.5mm-f2.8g.lens");
    optics::applyCoatingPolicy(lens, optics::CoatingPolicy::Auto); // as the program draws it
    const std::vector<optics::Ghost> ghosts = {ghost(lens, "6,5")};
    const double sunDeg = 40.0;
    const TwoHalves ref = twoHalves(lens, ghosts[0], sunDeg, 100000, 64, 3);
    const double pixelArea = ref.pixelArea, refPower = ref.powerMm2;
    ASSERT_GT(refPower, 0.0);
    double energyError[2];
    glm::dvec3 channelError[2];
    bool onePath[2];
    for (int rule = 0; rule < 2; ++rule) {
        flare::FlareConfig config = flare::withFlareQuality(sensorConfig(0, 3, ghosts), flare::FlareQuality::Default);
        config.replanDeg = 0.0;
        if (rule == 0) config.sharedPathArea = 1e3;
        flare::FlareRenderer renderer;
        renderer.init(ctx, lens, config);
        const flare::SensorImage gpu =
            flare::renderSensorImage(ctx, renderer, flare::lightFromSunAngles(sunDeg, 0.0), ref.width, ref.height, 0);
        EXPECT_TRUE(allFinite(gpu.rgba));
        energyError[rule] = flare::imagePowerMm2(gpu.rgba, pixelArea) / refPower - 1.0;
        glm::dvec3 g(0.0), r(0.0);
        for (size_t p = 0; p + 3 < gpu.rgba.size(); p += 4) {
            g += glm::dvec3(gpu.rgba[p], gpu.rgba[p + 1], gpu.rgba[p + 2]);
            r += glm::dvec3(ref.mean[p], ref.mean[p + 1], ref.mean[p + 2]);
        }
        channelError[rule] = g / r - 1.0;
        onePath[rule] = renderer.readStats().ghosts.at(0).sharedPath;
        renderer.destroy();
    }
    for (int rule = 0; rule < 2; ++rule)
        std::printf("fisheye 6,5 at 40 deg, %s the area rule: %s, energy %+.2f%% (R %+.2f%%, G %+.2f%%, B %+.2f%%)\n",
                    rule ? "with" : "without", onePath[rule] ? "one path" : "every wavelength", 100.0 * energyError[rule],
                    100.0 * channelError[rule].x, 100.0 * channelError[rule].y, 100.0 * channelError[rule].z);
    EXPECT_TRUE(onePath[0]) << "the other thresholds would put it on one path";
    EXPECT_GT(energyError[0], 0.05) << "the case no longer shows the gain the rule guards against";
    EXPECT_FALSE(onePath[1]);
    EXPECT_LT(std::abs(energyError[1]), 0.03);
    // One path gives every wavelength the middle one's area: red gains, blue loses (uncoated they cancel in the sum).
    const glm::dvec3 off = glm::abs(channelError[0]), on = glm::abs(channelError[1]);
    EXPECT_GT(std::max(off.x, off.z), 0.08);
    EXPECT_LT(std::max(on.x, std::max(on.y, on.z)), 0.03);
}

// In a whole frame a grid is raised at the cuts only while the ghost's predicted misplaced share is above the
// budget and the light it stands for above cutFrameBudget of the drawn flare's; every drawn ghost left on its
// grid is within one of the two (or at the cap). The fisheye at 30 degrees raises some, 4,2 among them, and
// leaves most on the preset's grid.
TEST_F(FlareReference, OnlyGhostsThatShowAreRaisedAtTheCuts) {
    const optics::Lens lens = repoLens("lenses/nikon-af-fisheye-10.5mm-f2.8g.lens");
    flare::FlareConfig config = flare::withFlareQuality(sensorConfig(0, 3), flare::FlareQuality::Default);
    config.cullThreshold = 1e-3;
    flare::FlareRenderer renderer;
    renderer.init(ctx, lens, config);
    const flare::SensorImage image = flare::renderSensorImage(ctx, renderer, flare::lightFromSunAngles(30.0, 0.0), 64, 0);
    EXPECT_TRUE(allFinite(image.rgba));
    const flare::FlareStats stats = renderer.readStats();
    renderer.destroy();
    double drawnEnergy = 0.0;
    for (const flare::GhostPlanInfo& g : stats.ghosts)
        if (g.drawn) drawnEnergy += g.energyMm2;
    ASSERT_GT(drawnEnergy, 0.0);
    const int cap = std::min(128, config.maxAdaptiveGrid * config.cutGridFactor);
    int raised = 0;
    bool raised42 = false;
    for (const flare::GhostPlanInfo& g : stats.ghosts) {
        if (!g.drawn || g.lowered) continue;
        const std::string label = optics::ghostLabel(g.ghost);
        const double share = g.energyMm2 / drawnEnergy;
        ASSERT_GT(g.gridBeforeCuts, 1) << label;
        if (g.grid > g.gridBeforeCuts) {
            ++raised;
            raised42 = raised42 || label == "4,2";
            EXPECT_EQ(g.grid % g.gridBeforeCuts, 0) << label << ": doubled from its own grid";
            EXPECT_LE(g.grid, cap) << label;
            // The share on the grid before the last doubling, (2n - 1)^2 / (n - 1)^2 times the final one's.
            const double n = 0.5 * g.grid, before = g.cutLoss * std::pow((g.grid - 1.0) / (n - 1.0), 2.0);
            EXPECT_GT(before, config.cutLossBudget * 0.999) << label;
            EXPECT_GT(before * share, config.cutFrameBudget * 0.999) << label;
        }
        if (g.grid < cap) {
            EXPECT_TRUE(g.cutLoss <= config.cutLossBudget * 1.001 || g.cutLoss * share <= config.cutFrameBudget * 1.001)
                << label << ": predicted " << g.cutLoss << " of its energy, " << share << " of the flare";
        }
    }
    std::printf("%d of %u drawn ghosts raised at the cuts\n", raised, stats.drawn);
    EXPECT_EQ(uint32_t(raised), stats.raisedAtCuts);
    EXPECT_TRUE(raised42);
    EXPECT_LT(raised, int(stats.drawn) / 4) << "most ghosts keep the preset's grid";
}

// The lenses with extended aspheres (odd A3..A20; even to A18 and a flat asphere): each of two bright ghosts
// at grid 64 within 5% of the reference's energy.
TEST_F(FlareReference, ExtendedAsphereLensesMatchTheReference) {
    const struct {
        const char* lens;
        std::vector<std::string> ghosts;
    } cases[] = {{"lenses/sigma-14-24mm-f2.8-dg-dn-art.lens", {"3,2", "7,3"}},
                 {"lenses/zeiss-otus-ml-50mm-f1.4.lens", {"22,21", "26,25"}}};
    for (const auto& c : cases) {
        const optics::Lens lens = repoLens(c.lens);
        std::vector<optics::Ghost> ghosts;
        for (const std::string& g : c.ghosts) ghosts.push_back(ghost(lens, g));
        const int wavelengths = 3, width = 48;
        const optics::ReferenceImage ref = ghostReference(lens, ghosts, 10.0, 200000, width, wavelengths, 1);
        const double pixelArea = ref.pixelWidthMm * ref.pixelHeightMm;
        flare::FlareRenderer renderer;
        renderer.init(ctx, lens, sensorConfig(64, wavelengths, ghosts));
        for (size_t i = 0; i < ghosts.size(); ++i) {
            const flare::SensorImage gpu = flare::renderSensorImage(ctx, renderer, flare::lightFromSunAngles(10.0, 0.0),
                                                                    ref.width, ref.height, int(i));
            const double refPower = flare::imagePowerMm2(ref.pathRgba[i], pixelArea);
            const double energyError = std::abs(flare::imagePowerMm2(gpu.rgba, pixelArea) / refPower - 1.0);
            std::printf("%s ghost %s grid 64: energy error %.2f%%, L1 %.2f%%\n", c.lens, c.ghosts[i].c_str(),
                        100.0 * energyError, 100.0 * flare::relativeL1(gpu.rgba, ref.pathRgba[i]));
            EXPECT_GT(refPower, 0.0) << c.lens << " " << c.ghosts[i];
            EXPECT_LT(energyError, 0.05) << c.lens << " " << c.ghosts[i];
        }
        renderer.destroy();
    }
}

// The sun's disc (0.53 degrees) in the GPU ghosts against the reference with the same disc, for the ten
// brightest ghosts of every lens in lenses/ at 5 degrees: energy within 5%; L1 within the reference's own noise
// (1.5 times it, plus 2 points for the GPU's grid) or, where the GPU misses by more with a point sun too, no
// more than 2 points above the point sun's; over each lens's ghosts the disc no farther from the reference than
// the point sun (half a point a ghost), and over all lenses nearer by half a point a ghost: the disc is drawn,
// and to the right size (the near-axis paraxial shift alone made ghost 5,2 of the Nikon worse than a point).
TEST_F(FlareReference, SunDiscMatchesTheReferenceForEveryLens) {
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(std::string(FLARELAB_REPO_DIR) + "/lenses"))
        if (e.path().extension() == ".lens") files.push_back("lenses/" + e.path().filename().string());
    std::sort(files.begin(), files.end());
    ASSERT_GE(files.size(), 10u);
    const double sunDeg = 5.0, discDeg = 0.53;
    const int wavelengths = 4, width = 128;
    double allDisc = 0.0, allPoint = 0.0;
    int count = 0, withinNoise = 0;
    for (const std::string& file : files) {
        const optics::Lens lens = repoLens(file);
        flare::CompareSettings select;
        select.sunXDeg = sunDeg;
        select.sunDiameterDeg = discDeg;
        select.selectionRays = 3000;
        select.wavelengths = wavelengths;
        const std::vector<optics::Ghost> ghosts = flare::brightestGhosts(lens, select, 10);
        ASSERT_FALSE(ghosts.empty()) << file;
        const optics::ReferenceImage ref = ghostReference(lens, ghosts, sunDeg, 60000, width, wavelengths, 1, discDeg);
        const optics::ReferenceImage ref2 = ghostReference(lens, ghosts, sunDeg, 60000, width, wavelengths, 2, discDeg);
        const glm::dvec3 light = flare::lightFromSunAngles(sunDeg, 0.0);
        const double pixelArea = ref.pixelWidthMm * ref.pixelHeightMm;
        flare::FlareRenderer renderer;
        renderer.init(ctx, lens, sensorConfig(64, wavelengths, ghosts));
        double sumDisc = 0.0, sumPoint = 0.0;
        for (size_t i = 0; i < ghosts.size(); ++i) {
            const flare::SensorImage disc =
                flare::renderSensorImage(ctx, renderer, light, ref.width, ref.height, int(i), glm::dvec3(1.0), discDeg);
            const flare::SensorImage point = flare::renderSensorImage(ctx, renderer, light, ref.width, ref.height, int(i));
            std::vector<float> mean = ref.pathRgba[i];
            for (size_t p = 0; p < mean.size(); ++p) mean[p] = 0.5f * (mean[p] + ref2.pathRgba[i][p]);
            const double refPower = flare::imagePowerMm2(mean, pixelArea);
            const double energyError = std::abs(flare::imagePowerMm2(disc.rgba, pixelArea) / refPower - 1.0);
            const double l1Disc = flare::relativeL1(disc.rgba, mean), l1Point = flare::relativeL1(point.rgba, mean);
            const double noise = 0.5 * flare::relativeL1(ref.pathRgba[i], ref2.pathRgba[i]);
            const std::string label = file + " " + optics::ghostLabel(ghosts[i]);
            std::printf("%s: energy error %.2f%%, L1 disc %.2f%%, point %.2f%% (reference noise %.2f%%)\n",
                        label.c_str(), 100.0 * energyError, 100.0 * l1Disc, 100.0 * l1Point, 100.0 * noise);
            EXPECT_TRUE(allFinite(disc.rgba)) << label;
            EXPECT_LT(energyError, 0.05) << label;
            // Within the reference's noise, or where the GPU's own image misses by more (small ghosts keep a
            // pixel-edge error at 128 pixels, with a point sun as with the disc), no worse than the point sun.
            EXPECT_LT(l1Disc, std::max(1.5 * noise + 0.02, l1Point + 0.02)) << label;
            if (l1Disc < 1.5 * noise + 0.02) ++withinNoise;
            ++count;
            sumDisc += l1Disc;
            sumPoint += l1Point;
        }
        renderer.destroy();
        EXPECT_LE(sumDisc, sumPoint + 0.005 * double(ghosts.size())) << file;
        allDisc += sumDisc;
        allPoint += sumPoint;
    }
    std::printf("L1 summed over every lens's ghosts: disc %.3f, point %.3f; %d of %d ghosts within 1.5 x the "
                "reference's noise + 2 points\n", allDisc, allPoint, withinNoise, count);
    EXPECT_LT(allDisc, allPoint - 0.005 * count);
}

// One path for the wavelengths of a ghost of little dispersion (FlareConfig::sharedPathPx, sharedPathCells, the
// default preset's thresholds) against the reference with true dispersion, for the Nikon's ten brightest ghosts at
// 10 degrees and ghost 3,1 (a thin crescent there): every ghost the plan puts on one path within 5% of the
// reference's energy in each colour channel (the spectral throughputs along the path), and its L1 no more than
// 2 points above every wavelength traced. The criterion is needed: forced onto one path, a ghost may lose
// more than 5 points of L1 (the crescent); every such ghost stays off one path under the thresholds.
TEST_F(FlareReference, OnePathGhostsMatchTheReference) {
    const optics::Lens lens = repoLens("lenses/nikon-28-75mm.lens");
    const double sunDeg = 10.0;
    const int wavelengths = 4, width = 128;
    flare::CompareSettings select;
    select.sunXDeg = sunDeg;
    select.selectionRays = 3000;
    select.wavelengths = wavelengths;
    std::vector<optics::Ghost> ghosts = flare::brightestGhosts(lens, select, 10);
    const optics::Ghost crescent = ghost(lens, "3,1");
    if (std::find(ghosts.begin(), ghosts.end(), crescent) == ghosts.end()) ghosts.push_back(crescent);
    const optics::ReferenceImage ref = ghostReference(lens, ghosts, sunDeg, 60000, width, wavelengths, 1);
    const optics::ReferenceImage ref2 = ghostReference(lens, ghosts, sunDeg, 60000, width, wavelengths, 2);
    const glm::dvec3 light = flare::lightFromSunAngles(sunDeg, 0.0);
    const double pixelArea = ref.pixelWidthMm * ref.pixelHeightMm;
    const flare::FlareConfig every = sensorConfig(64, wavelengths, ghosts);
    flare::FlareConfig thresholds = every, forced = every;
    const flare::FlareConfig preset = flare::withFlareQuality(flare::FlareConfig{}, flare::FlareQuality::Default);
    thresholds.sharedPathPx = preset.sharedPathPx;
    thresholds.sharedPathCells = preset.sharedPathCells;
    ASSERT_GT(thresholds.sharedPathPx, 0.0);
    forced.sharedPathPx = 64.0;
    forced.sharedPathCells = 1e3;
    forced.sharedPathFolds = true;
    forced.sharedPathArea = 1e3;
    flare::FlareRenderer renderers[3];
    const flare::FlareConfig* configs[3] = {&every, &thresholds, &forced};
    for (int r = 0; r < 3; ++r) renderers[r].init(ctx, lens, *configs[r]);
    auto channels = [&](const std::vector<float>& rgba) {
        glm::dvec3 sum(0.0);
        for (size_t p = 0; p + 3 < rgba.size(); p += 4) sum += glm::dvec3(rgba[p], rgba[p + 1], rgba[p + 2]) * pixelArea;
        return sum;
    };
    int onePath = 0, forcedWorse = 0;
    for (size_t i = 0; i < ghosts.size(); ++i) {
        std::vector<float> mean = ref.pathRgba[i];
        for (size_t p = 0; p < mean.size(); ++p) mean[p] = 0.5f * (mean[p] + ref2.pathRgba[i][p]);
        const glm::dvec3 refChannels = channels(mean);
        double l1[3];
        glm::dvec3 gpuChannels[3];
        bool shared[3];
        for (int r = 0; r < 3; ++r) {
            const flare::SensorImage image = flare::renderSensorImage(ctx, renderers[r], light, ref.width, ref.height, int(i));
            EXPECT_TRUE(allFinite(image.rgba));
            l1[r] = flare::relativeL1(image.rgba, mean);
            gpuChannels[r] = channels(image.rgba);
            shared[r] = renderers[r].readStats().ghosts.at(i).sharedPath;
        }
        const std::string label = optics::ghostLabel(ghosts[i]);
        const glm::dvec3 channelError = glm::abs(gpuChannels[1] / refChannels - 1.0);
        std::printf("ghost %s: L1 every wavelength %.2f%%, thresholds %.2f%% (%s), forced onto one path %.2f%%; "
                    "channel energy errors %.2f%% %.2f%% %.2f%%\n",
                    label.c_str(), 100.0 * l1[0], 100.0 * l1[1], shared[1] ? "one path" : "every wavelength",
                    100.0 * l1[2], 100.0 * channelError.x, 100.0 * channelError.y, 100.0 * channelError.z);
        EXPECT_FALSE(shared[0]) << label;
        EXPECT_TRUE(shared[2]) << label << ": forced onto one path";
        if (shared[1]) {
            ++onePath;
            EXPECT_LT(std::max(channelError.x, std::max(channelError.y, channelError.z)), 0.05) << label;
            EXPECT_LT(l1[1], l1[0] + 0.02) << label;
        }
        if (l1[2] > l1[0] + 0.05) {
            ++forcedWorse;
            EXPECT_FALSE(shared[1]) << label << ": loses " << 100.0 * (l1[2] - l1[0]) << " points of L1 on one path";
        }
    }
    for (flare::FlareRenderer& r : renderers) r.destroy();
    std::printf("%d of %zu ghosts on one path under the thresholds; %d lose more than 5 points forced onto it\n",
                onePath, ghosts.size(), forcedWorse);
    EXPECT_GE(onePath, 3) << "too few ghosts on one path to check it";
    EXPECT_GE(forcedWorse, 1) << "no ghost shows what the thresholds guard against";
}

} // namespace
} // namespace fl::test
