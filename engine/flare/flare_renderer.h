#pragma once
// The GPU ghosts (Hullin et al. 2011) as one pass over an HDR colour target:
//   coarse  - every ghost at its middle wavelength on a small grid over the full entrance box (flare_trace.comp, mode 0),
//             a pilot box per ghost from it (flare_plan.comp, mode 0), the small grid again over that box
//             at every wavelength (flare_trace.comp, mode 2), so that bundles narrower than a coarse cell are found
//   plan    - per ghost: energy, peak, deformation, entrance box (flare_plan.comp, mode 1); then culling, grid sizes,
//             vertex allocation, indirect dispatch and draw arguments (flare_alloc.comp, one invocation)
//   trace   - the compacted (ghost, wavelength) grids (flare_trace.comp, mode 1, vkCmdDispatchIndirect)
//   area    - irradiance scale per vertex from exact quad areas (flare_area.comp, its own dispatch)
//   raster  - the beauty: every triangle splatted exactly into the pixels it overlaps (flare_splat.comp,
//             fixed-point sums, indirect like the area pass), then added to the target (flare_resolve.frag);
//             the debug views, and the beauty with FlareConfig::splat off: each ghost's grids as triangles
//             (flare_ghost.vert/.frag, one vkCmdDrawIndirect per ghost; a culled ghost's has no instances)
// Units: the target receives the sensor irradiance ratio g (sensor irradiance / sun irradiance, as
// optics/reference.h) times FlareFrameInput::sunScale per channel (docs/FLARE.md).

#include "flare/aperture.h"
#include "flare/flare_lens.h"
#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "gpu/timestamps.h"

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace fl::flare {

enum class FlareView { Beauty, Flare, Reldist, Area, Aperture, Ghost, Grid };
// "beauty", "flare", "reldist", "area", "aperture", "grid", "ghost:A,B" (ghostLabel filled); UserError else.
FlareView parseFlareView(const std::string& text, std::string& ghostLabel);
const char* flareViewName(FlareView view);

struct FlareConfig {
    int wavelengths = 0;          // 0: chooseWavelengthCount
    int fixedGrid = 0;            // > 0: every ghost on this grid (adaptive off)
    int maxAdaptiveGrid = 128;    // adaptive grids from {8, 16, 32, 64, 128} up to this
    int minAdaptiveGrid = 8;      // and down to this (a ghost smaller in pixels may still get less)
    // Grids by need at the cuts (adaptive grids only): a ghost whose estimating round predicts that its fine grid
    // would misplace more than cutLossBudget of its energy at the cuts (the clear apertures and the stop
    // interpolated linearly across curved edges, triangles dropped where a corner's ray missed a surface or met
    // total internal reflection) gets a finer grid, up to cutGridFactor times maxAdaptiveGrid (at most 128),
    // while that misplaced light is more than cutFrameBudget of the drawn flare's energy (a faint ghost's does
    // not show). The vertex pool keeps room for cutGridReserve ghosts so raised (flare_alloc.comp lowers a
    // raised grid back first). cutLossBudget <= 0: off.
    double cutLossBudget = 0.02;
    double cutFrameBudget = 0.0025;
    int cutGridFactor = 8;
    int cutGridReserve = 4;
    int coarseGrid = 32;
    // The estimating round's grid over each ghost's pilot box (energy, box, peak, deformation, the sun disc's
    // centroids): 0 the coarse grid; at most the coarse grid.
    int estimateGrid = 0;
    double cullThreshold = 1e-3;  // display units (1 = display white); <= 0: no culling
    bool boxFromCoarse = true;    // fine grid over the coarse pass's surviving box (else the full box)
    std::vector<optics::Ghost> ghosts; // empty: all ghosts of the lens
    ApertureSettings aperture;
    double fNumber = 0.0;         // 0: the lens's own stop
    double maxAreaScale = 1e5;    // fold clamp of the irradiance scale
    double reldistSoftness = 0.002; // smooth edge of the clear apertures (relative radius)
    uint32_t maxVertices = 1u << 22;
    VkFormat targetFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
    int apertureTextureSize = 512;
    bool splat = true;            // beauty through the splat pass (false: the triangle raster; same image)
    // The splat samples pixel centres for ghosts whose grid cells are at least centreCellPx pixels of their level
    // across and whose bundles do not fold (FlareFrame.centreCellPx); false: every triangle clipped exactly.
    // Below a pixel a triangle may hold no pixel centre or one whose pixel it overfills, so the smaller ghosts
    // are clipped exactly unless the preset trades that for time (the draft: 0, every unfolded ghost sampled).
    bool centreSampling = true;
    double centreCellPx = 1.0;
    // Reuse across frames. The plan (boxes, grids, culling) is kept while the sun stays within replanDeg of
    // the direction it was made for and nothing else it depends on changed (target size, solo ghost, a sun
    // brighter than 2x the planned one: culling is in display units); 0 re-plans every frame. A frame whose
    // sun, size and ghosts are those of the last traced frame re-traces nothing: the splat sums are kept and
    // only resolved again with the new sun scale (exposure), while that scale stays within 2x of the traced
    // one upward (a much brighter sun could show ghosts culled for the dimmer one).
    double replanDeg = 0.0;
    // A new plan within pilotReuseDeg of the sun of the last pilot round (and with the same settings) starts
    // from that round's boxes instead of tracing the pilot again: each box holds the passing rays with 1.5
    // cells of the pilot's grid around them, and over a few degrees a ghost's bundle moves by less on the
    // entrance plane. 0: a pilot round for every plan. A ghost that had no ray near passing then is found by
    // the next full pilot.
    double pilotReuseDeg = 0.0;
    // Resolution by need: each ghost splatted at the coarsest of FL_FLARE_SPLAT_LEVELS levels (pixels of 1,
    // 2, 4, 8 target pixels) at which it still spans this many pixels; 0: every ghost at the target's own.
    double splatLevelSpanPx = 0.0;
    // Wavelengths by need: a ghost whose dispersion is small is traced on one path, the middle wavelength's,
    // carrying every wavelength's throughput along it (the coatings' colour across the ghost is kept; only the
    // wavelengths' different landings are not). Small means, on the estimating round's grids (every wavelength
    // against the middle one): no ray's landing moves by more than sharedPathPx pixels of the ghost's splat
    // level, and the grid quads' corners move by at most sharedPathCells of the quads' own size on the sensor
    // (throughput-weighted mean; a thin crescent or a caustic changes shape with a move far below a pixel).
    // A bundle that folds (a caustic) stays off one path unless sharedPathFolds: where and how sharply it focuses
    // changes with the wavelength, and the wavelengths' caustics side by side soften its peak as one would not.
    // sharedPathPx 0: every wavelength traced.
    double sharedPathPx = 0.0;
    double sharedPathCells = 0.0;
    bool sharedPathFolds = false;
    // And only where each wavelength's rays pass over the middle one's area to within sharedPathArea of it on the
    // estimating grid (a difference of two vertices is taken for the grid's rounding): where the apertures cut
    // the wavelengths apart, one path gives every wavelength the middle one's area and edges (the fisheye's
    // ghost 6,5 at 40 degrees, its landings within 0.6 pixels: red +12.5%, blue -10.8%, the sum +8.6% with the
    // auto coatings).
    double sharedPathArea = 0.03;
    // A kept plan's fine boxes follow the sun: each ghost's box turned with the light's azimuth and moved with
    // its distance from the axis at the rate its passing rays' centroid on the entrance plane moved between
    // the last two plans (flare_plan.comp estimate; docs/FLARE.md, "Reuse across frames").
    bool shiftPlanBoxes = true;
    bool reuseImage = true;
};

// Vertices of the coarse buffer: every ghost's grid of `coarseGrid` squared at each wavelength, then each
// ghost's grid of the sun disc's turned light (FL_FLARE_TURNED_SIDE, flare_common.h turnedBase).
uint64_t coarseVertexCount(uint64_t ghosts, uint64_t wavelengths, uint64_t coarseGrid);

struct FlareFrameInput {
    glm::dvec3 lightDirection{0.0, 0.0, 1.0}; // lens space, toward the sensor; z <= ~0: nothing to draw
    glm::dvec3 sunScale{1.0};                  // target value of a unit irradiance ratio, per channel
    double frameWidthMm = 36.0, frameHeightMm = 24.0; // sensor area the target covers (centred)
    FlareView view = FlareView::Beauty;
    int soloGhost = -1;                        // index into ghosts(): only that ghost
    bool clearTarget = false;                  // draw over black (the flare and debug views)
    // The sun's angular diameter: each ghost is drawn as its point image convolved with the disc as that
    // ghost images it (splat only: the debug views and the triangle raster draw a point sun). 0: a point.
    double sunDiameterDeg = 0.0;
};

struct GhostPlanInfo {
    optics::Ghost ghost;
    int grid = 0;
    bool drawn = false, lowered = false;
    uint32_t folds = 0;
    uint32_t splatLevel = 0; // pixels 2^level target pixels wide (FL_FLARE_SPLAT_LEVELS)
    bool sharedPath = false; // the middle wavelength's grid carries every wavelength (FlareConfig::sharedPathPx)
    double dispersionPx = 0.0; // the largest move of a ray's landing between wavelengths (pixels of its level)
    double cellDispersion = 0.0; // the mean move of the grid quads' corners between wavelengths, in quad sizes
    int gridBeforeCuts = 0;  // the grid before the need at the cuts (FlareConfig::cutLossBudget; grid when equal)
    double cutLoss = 0.0;    // the share of its energy the grid is predicted to misplace at the cuts
    double energyMm2 = 0.0, peakRatio = 0.0, variation = 0.0, peakDisplay = 0.0;
};
struct FlareStats {
    uint32_t items = 0, vertices = 0, drawn = 0, culled = 0, lowered = 0, folds = 0;
    uint32_t sharedPaths = 0; // drawn ghosts on one path for every wavelength (of `ghosts`)
    uint32_t raisedAtCuts = 0; // drawn ghosts whose grid the need at the cuts raised (FlareConfig::cutLossBudget)
    // Since init: frames recorded, plans made (coarse passes), fine traces, frames that only resolved the
    // kept splat sums again (nothing traced).
    uint64_t frames = 0, plansMade = 0, traces = 0, resolvesOnly = 0;
    uint64_t pilots = 0; // plans that traced the pilot round (the others reused the last one's boxes)
    bool sunActive = false;  // the last frame had a sun in front of the lens (else nothing was traced)
    double cutLevel = 0.0, culledPeakSum = 0.0;
    std::vector<GhostPlanInfo> ghosts;
};

class FlareRenderer {
public:
    // Throws UserError for bad settings (wavelengths, aperture, f-number); std::runtime_error for shaders.
    void init(const gpu::Context& ctx, const optics::Lens& lens, const FlareConfig& config);
    void destroy();
    bool initialised() const { return ctx_ != nullptr; }
    // The tracer reads the reflectance table as half floats from a uniform buffer (it fits there), else as floats
    // from a storage buffer.
    bool readsReflectanceHalf() const { return useReflectanceHalf_; }
    // Records the pass; `target` in COLOR_ATTACHMENT_OPTIMAL, left so.
    void record(VkCommandBuffer cmd, VkImageView target, VkExtent2D extent, const FlareFrameInput& input,
                gpu::GpuTimer& timer);
    // After the recorded frame completed (the queue idle).
    FlareStats readStats() const;
    // Without waiting: the statistics of the frame recorded two frames before the last one (each frame copies
    // its counters and plans into one of two host-visible buffers, read when that buffer's frame has surely
    // completed: the frame loop waited for its fence before recording the next frame of its slot).
    // Empty (no ghosts) before the third frame.
    const FlareStats& lateStats() const { return late_; }
    // The frame counters alone (frames, plansMade, traces, resolvesOnly, sunActive), without the device.
    FlareStats reuseStats() const;
    // The fine grid of one (ghost, wavelength) of the last frame: its traced vertices (n * n, row j = y) over
    // the entrance box (x0, y0, x1, y1); empty when the ghost was culled. For checks against the CPU tracer.
    struct FineGrid {
        int n = 0;
        glm::dvec4 box{0.0};
        std::vector<gpu::FlareVertex> vertices;
        // The ghost's one grid, traced at the middle wavelength, for every wavelength: each vertex's throughput
        // (stopB.z) is then the asked wavelength's along that path.
        bool sharedPath = false;
    };
    FineGrid readFineGrid(int ghost, int wavelength) const;
    // Each ghost's box from the last pilot round (the entrance plane, mm; empty where no ray arrived).
    std::vector<glm::dvec4> readPilotBoxes() const;
    // Every output buffer of the last frame as floats (vertices, areas, plans, counters), for NaN checks.
    std::vector<float> readOutputs() const;

    const optics::Lens& lens() const { return lens_; } // at the configured f-number
    const LensUpload& upload() const { return upload_; }
    const FlareConfig& config() const { return config_; }
    int wavelengthCount() const { return int(upload_.wavelengthsNm.size()); }

private:
    void checkDeviceLimits(const gpu::Context& ctx, size_t ghosts, size_t wavelengths);
    void createBuffers();
    void createPipelines();
    // indirect: the workgroups from counters_ at indirectOffset (FlareCounters' dispatch, the default: every
    // fine vertex), else `groups`.
    void dispatchCompute(VkCommandBuffer cmd, const gpu::Pipeline& p, uint32_t mode, uint32_t groups,
                         const gpu::Buffer& vertexBuffer, bool indirect,
                         VkDeviceSize indirectOffset = offsetof(gpu::FlareCounters, dispatch));
    // The spectral throughputs' buffer: K floats per fine vertex where ghosts may go on one path
    // (FlareConfig::sharedPathPx, more than one wavelength), else one small buffer bound but never read.
    uint64_t spectralBytes() const {
        const uint64_t k = upload_.wavelengthsNm.size();
        return config_.sharedPathPx > 0.0 && k > 1 ? uint64_t(capacity_) * k * sizeof(float) : 64;
    }
    // The vertex blocks' items (flare_common.h flareItemOfVertex): one uint per FL_FLARE_BLOCK_VERTICES fine vertices.
    uint64_t blockItemsBytes() const { return (uint64_t(capacity_) / FL_FLARE_BLOCK_VERTICES + 1) * sizeof(uint32_t); }
    std::vector<uint8_t> readBuffer(const gpu::Buffer& buffer) const;
    std::vector<gpu::FlareGhostPlan> readPlans() const; // every ghost's plan, as the last frame left it
    VkDeviceSize ensureSplatCapacity(VkExtent2D extent); // bytes of the sums for this extent (0: none, raster)
    void recordResolve(VkCommandBuffer cmd, VkImageView target, VkExtent2D extent, bool clear, gpu::GpuTimer& timer);
    // The level colour images for `extent`, made (and put in VK_IMAGE_LAYOUT_GENERAL in `cmd`) where new.
    void ensureLevelColour(VkCommandBuffer cmd, VkExtent2D extent);
    void recordPasses(VkCommandBuffer cmd, VkImageView target, VkExtent2D extent, const FlareFrameInput& input,
                      gpu::GpuTimer& timer);
    FlareStats statsFrom(const uint8_t* counters, const uint8_t* plans) const;
    void recordStatsCopy(VkCommandBuffer cmd);

    // What the last plan and the last traced image were made for (reuse across frames).
    struct FrameKey {
        bool valid = false, active = false;
        glm::dvec3 light{0.0}, sunScale{0.0};
        VkExtent2D extent{0, 0};
        int solo = -1;
        uint32_t view = 0;
        double frameWidthMm = 0.0, frameHeightMm = 0.0, sunDiameterDeg = 0.0;
    };
    FrameKey planKey_, traceKey_, imageKey_, pilotKey_;
    uint64_t frames_ = 0, plansMade_ = 0, traces_ = 0, resolvesOnly_ = 0, pilots_ = 0;
    bool lastActive_ = false;
    gpu::Buffer statsCopies_[2];         // host-visible copies of counters_ and plans_ (lateStats)
    uint64_t statsCopied_[2] = {0, 0};   // frames_ when each was recorded (0: never)
    FlareStats late_;

    const gpu::Context* ctx_ = nullptr;
    optics::Lens lens_;
    FlareConfig config_;
    LensUpload upload_;
    uint32_t capacity_ = 0;
    gpu::Buffer header_, frame_, surfaces_, iors_, reflectance_, reflectanceHalf_, ghosts_, items_, counters_, coarse_, vertices_,
        plans_, areas_, draws_, spectral_, blockItems_;
    gpu::Buffer splat_;                  // the splat pass's sums for the target size of the last frames
    bool useReflectanceHalf_ = false;    // the tracer reads reflectanceHalf_ (flare_common.h kReflectanceHalf)
    // Device limits (init): what one storage buffer may bind, and the device-local memory the other flare
    // buffers leave; sums past either are not made (the triangle raster draws the beauty, said once).
    VkDeviceSize storageLimit_ = 0, memoryLeft_ = 0;
    bool splatTooLargeSaid_ = false;
    std::vector<gpu::Buffer> retired_;   // smaller splat buffers an earlier recorded frame may still use
    // The coarse splat levels' colour (flare_level_colour.comp), levels 1..FL_FLARE_SPLAT_LEVELS - 1, for
    // targets up to levelExtent_; smaller images an earlier recorded frame may still use wait in retiredImages_.
    std::array<gpu::Image, FL_FLARE_SPLAT_LEVELS - 1> levelColour_;
    VkExtent2D levelExtent_{};
    std::vector<gpu::Image> retiredImages_;
    gpu::Image aperture_;
    VkSampler sampler_ = VK_NULL_HANDLE;
    gpu::Pipeline trace_, traceSpectral_, pilot_, plan_, alloc_, area_, splatPass_, splatDisc_, rasterAdd_, rasterGrid_, levelColourPass_,
        resolve_;
};

} // namespace fl::flare
