#include "flare/flare_renderer.h"

#include "core/error.h"
#include "core/input_limits.h"
#include "gpu/barriers.h"
#include "gpu/vk_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace fl::flare {

FlareView parseFlareView(const std::string& text, std::string& ghostLabel) {
    ghostLabel.clear();
    if (text == "beauty") return FlareView::Beauty;
    if (text == "flare") return FlareView::Flare;
    if (text == "reldist") return FlareView::Reldist;
    if (text == "area") return FlareView::Area;
    if (text == "aperture") return FlareView::Aperture;
    if (text == "grid") return FlareView::Grid;
    if (text.rfind("ghost:", 0) == 0 && text.size() > 6) {
        ghostLabel = text.substr(6);
        return FlareView::Ghost;
    }
    throwUserError("--view '" + text + "': expected beauty, flare, reldist, area, aperture, grid or ghost:A,B");
}

const char* flareViewName(FlareView v) {
    switch (v) {
    case FlareView::Beauty: return "beauty";
    case FlareView::Flare: return "flare";
    case FlareView::Reldist: return "reldist";
    case FlareView::Area: return "area";
    case FlareView::Aperture: return "aperture";
    case FlareView::Ghost: return "ghost";
    case FlareView::Grid: return "grid";
    }
    return "beauty";
}

namespace {

using Use = gpu::MemoryUse;

constexpr uint32_t kComputeBindings = 17; // 0..12 buffers (12: the splat sums), 13 the aperture SDF, 14 the half table,
                                          // 15 the one-path ghosts' spectral throughputs, 16 the vertex blocks' items
// The descriptor type of each of flare_common.h's bindings, for the layout and the writes alike: header,
// frame, surfaces and indices are uniform buffers (llvmpipe reads a storage buffer lane by lane, a uniform
// buffer with one load or a gather), the rest storage buffers, then the aperture SDF and the reflectance table as
// half floats (a uniform buffer), then the spectral throughputs and the vertex blocks' items (storage).
constexpr VkDescriptorType kComputeBindingTypes[kComputeBindings] = {
    VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
    VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
constexpr uint32_t kApertureBinding = 13, kReflectanceHalfBinding = 14, kSpectralBinding = 15, kBlockItemsBinding = 16;
constexpr VkDeviceSize kReflectanceHalfBytes = FL_FLARE_REFLECTANCE_HALF_VEC4 * 16;
// flare_resolve.frag's and flare_level_colour.comp's bindings: header, frame, the splat sums, counters, the
// colour images of levels 1..3.
constexpr uint32_t kResolveBindings = 7;
constexpr VkDescriptorType kResolveBindingTypes[kResolveBindings] = {
    VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
    VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,  VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
    VK_DESCRIPTOR_TYPE_STORAGE_IMAGE};
static_assert(FL_FLARE_SPLAT_LEVELS == 4u, "flare_level_colour.comp and flare_resolve.frag bind levels 1..3");
constexpr VkFormat kLevelColourFormat = VK_FORMAT_R32G32B32A32_SFLOAT; // rgba32f in both shaders
// flare_ghost.vert/.frag's buffers: header, frame, plans, vertices, areas (then 5 the aperture SDF, 6 the
// spectral throughputs).
constexpr VkDescriptorType kRasterBindingTypes[5] = {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
                                                     VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                                     VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
constexpr uint32_t kRasterSpectralBinding = 6;
constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT;

template <class T> gpu::Buffer uploadBuffer(const gpu::Context& ctx, const std::vector<T>& data, VkBufferUsageFlags usage) {
    std::vector<T> copy = data;
    if (copy.empty()) copy.resize(1);
    return gpu::createDeviceBufferWithData(ctx, copy.data(), copy.size() * sizeof(T), usage);
}

uint32_t groupsFor(uint64_t invocations) { return uint32_t((invocations + FL_FLARE_GROUP - 1) / FL_FLARE_GROUP); }
// The trace pass's invocations over `vertices`: one per two (flare_trace.comp).
uint64_t pairsOf(uint64_t vertices) { return (vertices + 1) / 2; }

// The finest grid the need at the cuts may raise a ghost to (FlareConfig::cutGridFactor); 0 where nothing is
// raised (a fixed grid, or no budget).
int cutGridMax(const FlareConfig& c) {
    if (c.fixedGrid > 0 || !(c.cutLossBudget > 0.0)) return 0;
    return std::max(c.maxAdaptiveGrid, std::min(128, c.maxAdaptiveGrid * c.cutGridFactor));
}

} // namespace

void FlareRenderer::init(const gpu::Context& ctx, const optics::Lens& lens, const FlareConfig& config) {
    validateAperture(config.aperture);
    if (config.fixedGrid != 0 && (config.fixedGrid < 4 || config.fixedGrid > 256))
        throwUserError("--grid must be 4..256 (or 0: adaptive)");
    if (config.coarseGrid < 4 || config.coarseGrid > 64) throwUserError("the coarse grid must be 4..64");
    if (config.estimateGrid != 0 && (config.estimateGrid < 4 || config.estimateGrid > config.coarseGrid))
        throwUserError("the estimating grid must be 4..the coarse grid (" + std::to_string(config.coarseGrid) + ")");
    if (config.minAdaptiveGrid < 2 || config.minAdaptiveGrid > config.maxAdaptiveGrid)
        throwUserError("the smallest adaptive grid must be 2..the largest");
    if (config.maxAdaptiveGrid > 256) throwUserError("the largest adaptive grid must be at most 256"); // flare_alloc.comp
    if (!(config.cutLossBudget < 1.0) || !(config.cutFrameBudget >= 0.0 && config.cutFrameBudget < 1.0))
        throwUserError("the loss budgets at the cuts must be below 1 (the frame's at least 0)");
    if (!(config.sharedPathArea >= 0.0 && config.sharedPathArea < 1e6)) throwUserError("the one-path area share must be >= 0");
    if (config.cutGridFactor < 1 || config.cutGridFactor > 16 || config.cutGridReserve < 0)
        throwUserError("the grid factor at the cuts must be 1..16 and its reserve >= 0");
    if (!(config.cullThreshold < 1e6)) throwUserError("--cull-threshold must be a finite number");
    if (!(config.splatLevelSpanPx >= 0.0 && config.splatLevelSpanPx < 1e6)) throwUserError("the splat level span must be >= 0");
    if (!(config.centreCellPx >= 0.0 && config.centreCellPx < 1e6)) throwUserError("the centre-sampling cell must be >= 0 pixels");
    if (!(config.replanDeg >= 0.0 && config.replanDeg <= 45.0)) throwUserError("the re-plan angle must be 0..45 degrees");
    if (!(config.pilotReuseDeg >= 0.0 && config.pilotReuseDeg <= 45.0))
        throwUserError("the pilot reuse angle must be 0..45 degrees");
    if (!(config.sharedPathPx >= 0.0 && config.sharedPathPx <= 64.0))
        throwUserError("the one-path dispersion must be 0..64 pixels");
    if (!(config.sharedPathCells >= 0.0 && config.sharedPathCells <= 1e3))
        throwUserError("the one-path dispersion must be 0..1000 grid cells");
    if (config.fNumber != 0.0 && !(config.fNumber >= 0.5 && config.fNumber <= 256.0))
        throwUserError("--f-number must be 0.5..256");
    ctx_ = &ctx;
    config_ = config;
    planKey_ = traceKey_ = imageKey_ = pilotKey_ = FrameKey{};
    frames_ = plansMade_ = traces_ = resolvesOnly_ = pilots_ = 0;
    lens_ = lensAtFNumber(lens, config.fNumber);
    std::vector<optics::Ghost> ghosts = config.ghosts.empty() ? optics::enumerateGhosts(lens_) : config.ghosts;
    if (ghosts.empty()) throwUserError(lens.name + ": the lens has no two-reflection ghosts");
    // The lens's surfaces and indices are uniform buffers of FL_FLARE_MAX_SURFACES (kComputeBindingTypes): the
    // lens readers' limit, checked again for a lens made in code.
    static_assert(FL_FLARE_MAX_SURFACES >= limits::kMaxLensSurfaces, "the flare's surface table holds every lens");
    if (lens_.surfaces.size() > limits::kMaxLensSurfaces) ctx_ = nullptr; // nothing was made: not initialised
    limits::checkAtMost(lens.name, 0, "the number of surfaces", lens_.surfaces.size(), limits::kMaxLensSurfaces);
    std::vector<int> sizes = {8, 16, 32, 64, 128};
    if (config.fixedGrid > 0 && std::find(sizes.begin(), sizes.end(), config.fixedGrid) == sizes.end())
        sizes.push_back(config.fixedGrid);
    const int wavelengths = chooseWavelengthCount(lens_, config.wavelengths);
    upload_ = buildLensUpload(lens_, ghosts, wavelengths, sizes, config.maxAreaScale);
    const uint64_t maxGrid = uint64_t(config.fixedGrid > 0 ? config.fixedGrid : config.maxAdaptiveGrid);
    // And room for cutGridReserve ghosts raised at the cuts to the finest grid that need may give.
    const uint64_t raised = uint64_t(cutGridMax(config)), reserveGhosts = uint64_t(std::min<size_t>(ghosts.size(), size_t(config.cutGridReserve)));
    const uint64_t worst = uint64_t(ghosts.size()) * uint64_t(wavelengths) * maxGrid * maxGrid +
                           (raised > maxGrid ? reserveGhosts * uint64_t(wavelengths) * (raised * raised - maxGrid * maxGrid) : 0u);
    // One storage-buffer binding holds all fine vertices (and one their spectral throughputs, K floats a vertex,
    // where ghosts may go on one path): stay within maxStorageBufferRange.
    const bool onePath = config.sharedPathPx > 0.0 && wavelengths > 1;
    const uint64_t bindable = ctx.properties.limits.maxStorageBufferRange /
                              std::max<uint64_t>(sizeof(gpu::FlareVertex), onePath ? wavelengths * sizeof(float) : 0);
    capacity_ = uint32_t(std::min<uint64_t>({worst, config.maxVertices, bindable}));
    checkDeviceLimits(ctx, ghosts.size(), size_t(wavelengths));
    useReflectanceHalf_ = upload_.reflectance.size() <= size_t(FL_FLARE_REFLECTANCE_HALF_VEC4) * 8 &&
                          ctx.properties.limits.maxUniformBufferRange >= kReflectanceHalfBytes;
    createBuffers();
    createPipelines();
}

// Every buffer is bound whole (one descriptor each), so each must fit the device's maxStorageBufferRange, and
// all of them its device-local memory (the largest such heap; other users of the device are not counted).
// The vertex pool shrinks to fit (capacity_, the plan lowers grids to it) and the splat sums give way to the
// triangle raster (ensureSplatCapacity); the coarse grids of every ghost and wavelength cannot shrink, so
// too many are refused here, before anything is allocated.
uint64_t coarseVertexCount(uint64_t ghosts, uint64_t wavelengths, uint64_t coarseGrid) {
    const uint64_t side = FL_FLARE_TURNED_SIDE(coarseGrid);
    return ghosts * (wavelengths * coarseGrid * coarseGrid + side * side);
}

void FlareRenderer::checkDeviceLimits(const gpu::Context& ctx, size_t ghosts, size_t wavelengths) {
    constexpr double kMiB = 1024.0 * 1024.0;
    storageLimit_ = ctx.properties.limits.maxStorageBufferRange;
    VkDeviceSize heap = 0;
    for (uint32_t i = 0; i < ctx.memoryProperties.memoryHeapCount; ++i)
        if (ctx.memoryProperties.memoryHeaps[i].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
            heap = std::max(heap, ctx.memoryProperties.memoryHeaps[i].size);
    const uint64_t g = uint64_t(config_.coarseGrid);
    const uint64_t perWavelength = uint64_t(ghosts) * g * g * sizeof(gpu::FlareVertex);
    // Each ghost's coarse grids: its wavelengths and the turned light of the sun's disc (coarseVertexCount).
    const uint64_t turned = coarseVertexCount(ghosts, 0, g) * sizeof(gpu::FlareVertex);
    const uint64_t coarse = coarseVertexCount(ghosts, wavelengths, g) * sizeof(gpu::FlareVertex);
    const uint64_t others = coarse + uint64_t(capacity_) * (sizeof(gpu::FlareVertex) + sizeof(gpu::FlareAreaOut)) +
                            blockItemsBytes() + spectralBytes() +
                            uint64_t(ghosts) * wavelengths * sizeof(gpu::FlareItem) +
                            uint64_t(ghosts) * (sizeof(gpu::FlareGhostPlan) + 5 * sizeof(uint32_t));
    char text[512];
    constexpr VkDeviceSize kUniformBytes = std::max(sizeof(gpu::FlareSurface) * FL_FLARE_MAX_SURFACES,
                                                    sizeof(glm::vec4) * FL_FLARE_MAX_SURFACES * FL_FLARE_MAX_WAVELENGTHS);
    if (ctx.properties.limits.maxUniformBufferRange < kUniformBytes) {
        ctx_ = nullptr;
        std::snprintf(text, sizeof(text),
                      "the flare's lens tables need %llu bytes in one uniform buffer, more than this device binds "
                      "(maxUniformBufferRange %u)",
                      (unsigned long long)kUniformBytes, ctx.properties.limits.maxUniformBufferRange);
        throwUserError(text);
    }
    if (coarse > storageLimit_ || others > heap) {
        ctx_ = nullptr; // nothing was made: not initialised
        const bool range = coarse > storageLimit_;
        std::snprintf(text, sizeof(text),
                      "the flare's coarse pass needs %.0f MiB for %zu ghosts x %zu wavelengths on a %d x %d grid "
                      "(and the sun disc's turned light; %.0f MiB with the other flare buffers), more than this "
                      "device %s (%.0f MiB): at most %llu wavelengths here (--wavelengths)",
                      coarse / kMiB, ghosts, wavelengths, config_.coarseGrid, config_.coarseGrid, others / kMiB,
                      range ? "binds in one storage buffer (maxStorageBufferRange)" : "has in device-local memory",
                      (range ? storageLimit_ : heap) / kMiB,
                      (unsigned long long)((std::max<uint64_t>(range ? storageLimit_ : heap, turned) - turned) /
                                           std::max<uint64_t>(perWavelength, 1)));
        throwUserError(text);
    }
    memoryLeft_ = heap - others;
}

void FlareRenderer::createBuffers() {
    const gpu::Context& ctx = *ctx_;
    const size_t ghosts = upload_.ghosts.size(), k = upload_.wavelengthsNm.size();
    constexpr VkBufferUsageFlags kUniform = kStorage | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT;
    header_ = uploadBuffer(ctx, std::vector<gpu::FlareLensHeader>{upload_.header}, kUniform);
    std::vector<gpu::FlareSurface> surfaces = upload_.surfaces;
    surfaces.resize(FL_FLARE_MAX_SURFACES);
    surfaces_ = uploadBuffer(ctx, surfaces, kUniform);
    std::vector<glm::vec4> iors = upload_.iors;
    iors.resize(FL_FLARE_MAX_SURFACES * FL_FLARE_MAX_WAVELENGTHS);
    iors_ = uploadBuffer(ctx, iors, kUniform);
    reflectance_ = uploadBuffer(ctx, upload_.reflectance, kStorage);
    // The half-float copy (flare_common.h kReflectanceHalf), zeros where the table does not fit it.
    std::vector<uint32_t> half(kReflectanceHalfBytes / sizeof(uint32_t), 0u);
    if (useReflectanceHalf_)
        for (size_t e = 0; e < upload_.reflectance.size(); e += 2)
            half[e / 2] = glm::packHalf2x16(glm::vec2(upload_.reflectance[e],
                                                      e + 1 < upload_.reflectance.size() ? upload_.reflectance[e + 1] : 0.0f));
    reflectanceHalf_ = uploadBuffer(ctx, half, kUniform);
    ghosts_ = uploadBuffer(ctx, upload_.ghosts, kStorage);
    auto storage = [&](VkDeviceSize bytes, VkBufferUsageFlags extra = 0) {
        return gpu::createBuffer(ctx, std::max<VkDeviceSize>(bytes, 64),
                                 kStorage | VK_BUFFER_USAGE_TRANSFER_DST_BIT | extra, gpu::MemoryKind::DeviceLocal);
    };
    frame_ = storage(sizeof(gpu::FlareFrame), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    items_ = storage(ghosts * k * sizeof(gpu::FlareItem));
    counters_ = storage(sizeof(gpu::FlareCounters), VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    const uint64_t g = uint64_t(config_.coarseGrid);
    coarse_ = storage(coarseVertexCount(ghosts, k, g) * sizeof(gpu::FlareVertex));
    vertices_ = storage(uint64_t(capacity_) * sizeof(gpu::FlareVertex));
    areas_ = storage(uint64_t(capacity_) * sizeof(gpu::FlareAreaOut));
    blockItems_ = storage(blockItemsBytes());
    spectral_ = storage(spectralBytes());
    plans_ = storage(ghosts * sizeof(gpu::FlareGhostPlan));
    draws_ = storage(ghosts * 5 * sizeof(uint32_t), VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
    for (int i = 0; i < 2; ++i) {
        statsCopies_[i] = gpu::createBuffer(ctx, sizeof(gpu::FlareCounters) + plans_.size,
                                            VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryKind::HostVisible);
        statsCopied_[i] = 0;
    }
    late_ = FlareStats{};
    // Cleared once so that a read before the first full frame sees zeros, never garbage.
    gpu::submitNow(ctx, [&](VkCommandBuffer cmd) {
        for (gpu::Buffer* b : {&frame_, &items_, &counters_, &coarse_, &vertices_, &areas_, &blockItems_, &spectral_, &plans_,
                               &draws_})
            vkCmdFillBuffer(cmd, b->buffer, 0, VK_WHOLE_SIZE, 0);
    });

    const int size = config_.apertureTextureSize;
    const std::vector<float> field = apertureField(config_.aperture, size);
    std::vector<uint8_t> bytes(field.size() * sizeof(float));
    std::memcpy(bytes.data(), field.data(), bytes.size());
    gpu::ImageDesc desc;
    desc.extent = {uint32_t(size), uint32_t(size)};
    desc.format = VK_FORMAT_R32_SFLOAT;
    desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT;
    aperture_ = gpu::createTextureWithData(ctx, desc, {bytes}, 4);
    sampler_ = gpu::createClampSampler(ctx, VK_FILTER_LINEAR);
}

void FlareRenderer::createPipelines() {
    const gpu::Context& ctx = *ctx_;
    std::vector<VkDescriptorSetLayoutBinding> cb;
    for (uint32_t i = 0; i < kComputeBindings; ++i)
        cb.push_back(gpu::binding(i, kComputeBindingTypes[i], VK_SHADER_STAGE_COMPUTE_BIT));
    std::string error;
    // flare_common.h's specialization constants: 0 the lens has aspheres, 1 the sun's disc is drawn (the splat
    // only: a point-sun pipeline and a disc one), 2 the tracer carries the throughput (all but the pilot round,
    // which only finds where the rays pass), 3 the reflectance table is read as half floats from its uniform
    // buffer (where it fits), 4 the wavelength count, 5 the fine trace of the one-path ghosts (every wavelength's
    // throughput along one path), 6 the most blocks of four extended-asphere terms a surface has.
    bool aspheres = false;
    uint32_t extendedBlocks = 0;
    for (const gpu::FlareSurface& s : upload_.surfaces) {
        aspheres = aspheres || uint32_t(s.kind.x) == FL_SURFACE_ASPHERE;
        extendedBlocks = std::max(extendedBlocks, (uint32_t(s.extended.y) + 3u) / 4u);
    }
    const uint32_t wavelengths = uint32_t(upload_.wavelengthsNm.size());
    auto compute = [&](const char* name, gpu::Pipeline& out, bool disc = false, bool throughput = true,
                       bool spectral = false) {
        const std::vector<uint32_t> specialization = {aspheres ? 1u : 0u, disc ? 1u : 0u, throughput ? 1u : 0u,
                                                      useReflectanceHalf_ ? 1u : 0u, wavelengths, spectral ? 1u : 0u,
                                                      extendedBlocks};
        if (!gpu::createComputePipeline(ctx, name, cb, sizeof(gpu::FlarePush), out, error, specialization))
            throw std::runtime_error(std::string("flare: ") + error);
    };
    compute("flare_trace.comp", trace_);
    compute("flare_trace.comp", traceSpectral_, false, true, true);
    compute("flare_trace.comp", pilot_, false, false);
    compute("flare_plan.comp", plan_);
    compute("flare_alloc.comp", alloc_);
    compute("flare_area.comp", area_);
    compute("flare_splat.comp", splatPass_);
    compute("flare_splat.comp", splatDisc_, true);

    const VkShaderStageFlags vf = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    gpu::GraphicsPipelineDesc d;
    d.vertexShader = "flare_ghost.vert";
    d.fragmentShader = "flare_ghost.frag";
    d.colorFormats = {config_.targetFormat};
    d.pushConstantBytes = sizeof(gpu::FlarePush);
    d.bindings = {gpu::binding(0, kRasterBindingTypes[0], vf),
                  gpu::binding(1, kRasterBindingTypes[1], vf),
                  gpu::binding(2, kRasterBindingTypes[2], VK_SHADER_STAGE_VERTEX_BIT),
                  gpu::binding(3, kRasterBindingTypes[3], VK_SHADER_STAGE_VERTEX_BIT),
                  gpu::binding(4, kRasterBindingTypes[4], VK_SHADER_STAGE_VERTEX_BIT),
                  gpu::binding(5, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT),
                  gpu::binding(kRasterSpectralBinding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT)};
    auto graphics = [&](gpu::BlendMode blend, VkPolygonMode mode, gpu::Pipeline& out) {
        d.blend = blend;
        d.polygonMode = mode;
        if (!gpu::createGraphicsPipeline(ctx, d, out, error)) throw std::runtime_error(std::string("flare: ") + error);
    };
    graphics(gpu::BlendMode::Additive, VK_POLYGON_MODE_FILL, rasterAdd_);
    graphics(gpu::BlendMode::Additive, VK_POLYGON_MODE_LINE, rasterGrid_);

    gpu::GraphicsPipelineDesc r;
    r.vertexShader = "fullscreen.vert";
    r.fragmentShader = "flare_resolve.frag";
    r.colorFormats = {config_.targetFormat};
    r.blend = gpu::BlendMode::Additive;
    std::vector<VkDescriptorSetLayoutBinding> levelBindings;
    for (uint32_t i = 0; i < kResolveBindings; ++i) {
        r.bindings.push_back(gpu::binding(i, kResolveBindingTypes[i], VK_SHADER_STAGE_FRAGMENT_BIT));
        levelBindings.push_back(gpu::binding(i, kResolveBindingTypes[i], VK_SHADER_STAGE_COMPUTE_BIT));
    }
    if (!gpu::createGraphicsPipeline(ctx, r, resolve_, error)) throw std::runtime_error(std::string("flare: ") + error);
    if (!gpu::createComputePipeline(ctx, "flare_level_colour.comp", levelBindings, 0, levelColourPass_, error))
        throw std::runtime_error(std::string("flare: ") + error);
}

VkDeviceSize FlareRenderer::ensureSplatCapacity(VkExtent2D extent) {
    VkDeviceSize pixels = 0; // over every splat level (flare_shared.h)
    for (uint32_t l = 0; l < FL_FLARE_SPLAT_LEVELS; ++l)
        pixels += VkDeviceSize(FL_FLARE_LEVEL_SIZE(extent.width, l)) * FL_FLARE_LEVEL_SIZE(extent.height, l);
    const VkDeviceSize need =
        std::max<VkDeviceSize>(pixels * FL_FLARE_SPLAT_WORDS * upload_.wavelengthsNm.size() * sizeof(uint32_t), 64);
    if (!config_.splat || need > storageLimit_ || need > memoryLeft_) {
        // No sums (0): the beauty goes through the triangle raster, the same image (FlareConfig::splat). The
        // compute passes still bind a buffer at the splat binding: a small one unless one is there already.
        if (config_.splat && !splatTooLargeSaid_) {
            const bool range = need > storageLimit_;
            std::fprintf(stderr,
                         "flarelab: warning: the flare's splat sums for %u x %u pixels and %zu wavelengths need %.0f "
                         "MiB, more than this device %s (%.0f MiB): the ghosts are drawn by the triangle raster "
                         "instead (--ghost-raster triangles; at many wavelengths it gives up to ~10%% less ghost "
                         "light than the splat, docs/HARDENING.md)\n",
                         extent.width, extent.height, upload_.wavelengthsNm.size(), need / (1024.0 * 1024.0),
                         range ? "binds in one storage buffer (maxStorageBufferRange)" : "has left in device-local memory",
                         (range ? storageLimit_ : memoryLeft_) / (1024.0 * 1024.0));
            splatTooLargeSaid_ = true;
        }
        if (!splat_.buffer)
            splat_ = gpu::createBuffer(*ctx_, 64, kStorage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryKind::DeviceLocal);
        return 0;
    }
    if (splat_.buffer && splat_.size >= need) return need;
    // A frame recorded earlier (in flight, or earlier in the same command buffer) may still use the old one:
    // it is kept until destroy(). Only a larger target (a window grown) gets here again.
    if (splat_.buffer) retired_.push_back(splat_);
    splat_ = gpu::createBuffer(*ctx_, need, kStorage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryKind::DeviceLocal);
    return need;
}

void FlareRenderer::destroy() {
    if (!ctx_) return;
    const gpu::Context& ctx = *ctx_;
    for (gpu::Pipeline* p :
         {&trace_, &traceSpectral_, &pilot_, &plan_, &alloc_, &area_, &splatPass_, &splatDisc_, &rasterAdd_, &rasterGrid_, &levelColourPass_,
          &resolve_})
        gpu::destroyPipeline(ctx, *p);
    for (gpu::Image& image : levelColour_) gpu::destroyImage(ctx, image);
    for (gpu::Image& image : retiredImages_) gpu::destroyImage(ctx, image);
    retiredImages_.clear();
    levelExtent_ = {};
    for (gpu::Buffer* b : {&header_, &frame_, &surfaces_, &iors_, &reflectance_, &reflectanceHalf_, &ghosts_, &items_, &counters_,
                           &coarse_, &vertices_, &plans_, &areas_, &spectral_, &draws_, &blockItems_, &splat_, &statsCopies_[0],
                           &statsCopies_[1]})
        gpu::destroyBuffer(ctx, *b);
    for (gpu::Buffer& b : retired_) gpu::destroyBuffer(ctx, b);
    retired_.clear();
    gpu::destroyImage(ctx, aperture_);
    if (sampler_) vkDestroySampler(ctx.device, sampler_, nullptr);
    sampler_ = VK_NULL_HANDLE;
    ctx_ = nullptr;
}

void FlareRenderer::dispatchCompute(VkCommandBuffer cmd, const gpu::Pipeline& p, uint32_t mode, uint32_t groups,
                                    const gpu::Buffer& vertexBuffer, bool indirect, VkDeviceSize indirectOffset) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
    const gpu::Buffer* buffers[kApertureBinding] = {&header_, &frame_, &surfaces_, &iors_,        &reflectance_,
                                                    &ghosts_, &items_, &counters_, &vertexBuffer, &plans_,
                                                    &areas_,  &draws_, &splat_};
    VkDescriptorBufferInfo infos[kApertureBinding + 1];
    std::vector<VkWriteDescriptorSet> writes;
    for (uint32_t i = 0; i < kApertureBinding; ++i) {
        infos[i] = {buffers[i]->buffer, 0, VK_WHOLE_SIZE};
        writes.push_back(gpu::writeBuffer(i, kComputeBindingTypes[i], &infos[i]));
    }
    VkDescriptorImageInfo image{sampler_, aperture_.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    writes.push_back(gpu::writeImage(kApertureBinding, kComputeBindingTypes[kApertureBinding], &image));
    // Bound within the device's range also where the table did not fit it (the shader then never reads it).
    infos[kApertureBinding] = {reflectanceHalf_.buffer, 0,
                               std::min<VkDeviceSize>(kReflectanceHalfBytes, ctx_->properties.limits.maxUniformBufferRange)};
    writes.push_back(gpu::writeBuffer(kReflectanceHalfBinding, kComputeBindingTypes[kReflectanceHalfBinding],
                                      &infos[kApertureBinding]));
    const VkDescriptorBufferInfo spectral{spectral_.buffer, 0, VK_WHOLE_SIZE};
    writes.push_back(gpu::writeBuffer(kSpectralBinding, kComputeBindingTypes[kSpectralBinding], &spectral));
    const VkDescriptorBufferInfo blocks{blockItems_.buffer, 0, VK_WHOLE_SIZE};
    writes.push_back(gpu::writeBuffer(kBlockItemsBinding, kComputeBindingTypes[kBlockItemsBinding], &blocks));
    gpu::pushDescriptors(*ctx_, cmd, p, writes);
    gpu::FlarePush push{glm::uvec4(mode, 0u, 0u, 0u)};
    vkCmdPushConstants(cmd, p.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
    if (indirect) {
        vkCmdDispatchIndirect(cmd, counters_.buffer, indirectOffset);
        return;
    }
    const uint32_t gx = std::min(groups, 65535u), gy = gx ? (groups + gx - 1) / gx : 0;
    if (gx) vkCmdDispatch(cmd, gx, gy, 1);
}

void FlareRenderer::ensureLevelColour(VkCommandBuffer cmd, VkExtent2D extent) {
    // Made for the largest target yet (both shaders use the top-left part a smaller one needs), so a window
    // resized back and forth makes them again only when it grows past every earlier size.
    if (levelColour_[0].image && extent.width <= levelExtent_.width && extent.height <= levelExtent_.height) return;
    const VkExtent2D size{std::max(extent.width, levelExtent_.width), std::max(extent.height, levelExtent_.height)};
    for (gpu::Image& image : levelColour_) { // an earlier recorded frame may still read them: kept until destroy()
        if (image.image) retiredImages_.push_back(image);
        image = {};
    }
    for (uint32_t l = 1; l < FL_FLARE_SPLAT_LEVELS; ++l) {
        gpu::Image& image = levelColour_[l - 1];
        image = gpu::createImage2D(*ctx_, {FL_FLARE_LEVEL_SIZE(size.width, l), FL_FLARE_LEVEL_SIZE(size.height, l)},
                                   kLevelColourFormat, VK_IMAGE_USAGE_STORAGE_BIT);
        gpu::transitionImage(cmd, image.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
    }
    levelExtent_ = size;
}

void FlareRenderer::recordResolve(VkCommandBuffer cmd, VkImageView target, VkExtent2D extent, bool clear,
                                  gpu::GpuTimer& timer) {
    timer.begin(cmd, "flare.resolve");
    ensureLevelColour(cmd, extent);
    VkDescriptorBufferInfo ri[4] = {{header_.buffer, 0, VK_WHOLE_SIZE},
                                    {frame_.buffer, 0, VK_WHOLE_SIZE},
                                    {splat_.buffer, 0, VK_WHOLE_SIZE},
                                    {counters_.buffer, 0, VK_WHOLE_SIZE}};
    VkDescriptorImageInfo li[FL_FLARE_SPLAT_LEVELS - 1];
    std::vector<VkWriteDescriptorSet> writes;
    for (uint32_t i = 0; i < 4; ++i)
        writes.push_back(gpu::writeBuffer(i, kResolveBindingTypes[i], &ri[i]));
    for (uint32_t l = 0; l + 1 < FL_FLARE_SPLAT_LEVELS; ++l) {
        li[l] = {VK_NULL_HANDLE, levelColour_[l].view, VK_IMAGE_LAYOUT_GENERAL};
        writes.push_back(gpu::writeImage(4 + l, kResolveBindingTypes[4 + l], &li[l]));
    }
    // The coarse levels' colour: the splat's sums (or the kept ones) are complete before this.
    // (and the last resolve's reads of the level images are done before they are written again).
    gpu::memoryBarrier(cmd, Use::ComputeWrite | Use::FragmentRead, Use::ComputeRead | Use::ComputeWrite);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, levelColourPass_.pipeline);
    gpu::pushDescriptors(*ctx_, cmd, levelColourPass_, writes);
    const VkExtent2D level1{FL_FLARE_LEVEL_SIZE(extent.width, 1), FL_FLARE_LEVEL_SIZE(extent.height, 1)};
    vkCmdDispatch(cmd, (level1.width + 7) / 8, (level1.height + 7) / 8, FL_FLARE_SPLAT_LEVELS - 1);
    gpu::memoryBarrier(cmd, Use::ComputeWrite, Use::FragmentRead);
    gpu::beginColorRendering(cmd, target, extent, clear ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_LOAD);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, resolve_.pipeline);
    gpu::pushDescriptors(*ctx_, cmd, resolve_, writes);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    vkCmdEndRendering(cmd);
    timer.end(cmd);
}

void FlareRenderer::record(VkCommandBuffer cmd, VkImageView target, VkExtent2D extent, const FlareFrameInput& in,
                           gpu::GpuTimer& timer) {
    recordPasses(cmd, target, extent, in, timer);
    recordStatsCopy(cmd);
}

void FlareRenderer::recordPasses(VkCommandBuffer cmd, VkImageView target, VkExtent2D extent, const FlareFrameInput& in,
                                 gpu::GpuTimer& timer) {
    const uint32_t ghostCount = uint32_t(upload_.ghosts.size()), k = uint32_t(upload_.wavelengthsNm.size());
    const VkDeviceSize splatBytes = ensureSplatCapacity(extent);
    const glm::dvec3 light = glm::length(in.lightDirection) > 0.0 ? glm::normalize(in.lightDirection) : glm::dvec3(0, 0, -1);
    // Below ~1 degree of grazing incidence on the entrance plane nothing meaningful enters the lens; a sun
    // hidden by the scene (sunScale 0) lights nothing in the beauty either: no pass then but the allocation
    // (it empties the indirect dispatches and draws). The debug views still show a hidden sun's bundles.
    uint32_t view = FL_FLARE_VIEW_BEAUTY;
    if (in.view == FlareView::Reldist) view = FL_FLARE_VIEW_RELDIST;
    if (in.view == FlareView::Area) view = FL_FLARE_VIEW_AREA;
    if (in.view == FlareView::Aperture) view = FL_FLARE_VIEW_APERTURE;
    if (in.view == FlareView::Grid) view = FL_FLARE_VIEW_GRID;
    const bool lit = view != FL_FLARE_VIEW_BEAUTY || in.sunScale != glm::dvec3(0.0);
    const bool active = light.z > 0.02 && std::isfinite(light.x) && std::isfinite(light.y) && lit;
    const bool splat = splatBytes > 0 && view == FL_FLARE_VIEW_BEAUTY; // 0: no sums (ensureSplatCapacity)
    ++frames_;
    lastActive_ = active;

    // What may be kept from earlier frames (FlareConfig::replanDeg, reuseImage).
    const FrameKey key{true,     active, light,           in.sunScale,     extent,
                       in.soloGhost, view, in.frameWidthMm, in.frameHeightMm, in.sunDiameterDeg};
    auto sameSetting = [](const FrameKey& a, const FrameKey& b) {
        return a.valid && b.valid && a.active == b.active && a.extent.width == b.extent.width &&
               a.extent.height == b.extent.height && a.solo == b.solo && a.frameWidthMm == b.frameWidthMm &&
               a.frameHeightMm == b.frameHeightMm && a.sunDiameterDeg == b.sunDiameterDeg;
    };
    auto brighter = [](const glm::dvec3& now, const glm::dvec3& then) {
        return now.x > 2.0 * then.x || now.y > 2.0 * then.y || now.z > 2.0 * then.z;
    };
    const bool sameImage = splat && config_.reuseImage && sameSetting(key, imageKey_) && imageKey_.view == view &&
                           key.light == imageKey_.light && !brighter(in.sunScale, imageKey_.sunScale);
    const double turnedDeg = glm::degrees(std::acos(std::clamp(glm::dot(light, planKey_.light), -1.0, 1.0)));
    // The vertices of the last trace serve a frame with the same sun that only draws them otherwise (another
    // view of an already traced flare): nothing is planned or traced again.
    const bool sameTrace = sameSetting(key, traceKey_) && key.light == traceKey_.light &&
                           !brighter(in.sunScale, traceKey_.sunScale);
    const bool keepPlan = sameTrace || (config_.replanDeg > 0.0 && sameSetting(key, planKey_) &&
                                        turnedDeg <= config_.replanDeg && !brighter(in.sunScale, planKey_.sunScale));
    const double pilotTurnedDeg = glm::degrees(std::acos(std::clamp(glm::dot(light, pilotKey_.light), -1.0, 1.0)));
    const bool reusePilot = !keepPlan && active && config_.pilotReuseDeg > 0.0 && sameSetting(key, pilotKey_) &&
                            pilotTurnedDeg <= config_.pilotReuseDeg;

    gpu::FlareFrame f{};
    const glm::dvec3 l = active ? light : glm::dvec3(0.0, 0.0, 1.0);
    f.lightDirection = glm::vec4(glm::vec3(l), float(l.z));
    f.fullBox = glm::vec4(fullEntranceBox(lens_, upload_.header.entranceZ, l));
    f.sunScale = glm::vec4(glm::vec3(in.sunScale), 0.0f);
    f.ndcPerSensorMm = glm::vec2(float(-2.0 / in.frameWidthMm), float(2.0 / in.frameHeightMm));
    f.reldistSoftness = float(config_.reldistSoftness);
    f.apertureSoftness = float(config_.aperture.softness);
    f.pilotGrid = uint32_t(config_.coarseGrid);
    f.fixedGrid = uint32_t(std::max(0, config_.fixedGrid));
    f.cullingOn = config_.cullThreshold > 0.0 ? 1u : 0u;
    f.view = view;
    // The coarse grid underestimates peaks (caustics between its vertices): cull against half the
    // threshold so that the promise holds on the fine image (measured by the culling test).
    constexpr double kPeakSafety = 2.0;
    f.cullThreshold = float(std::max(0.0, config_.cullThreshold) / kPeakSafety);
    f.vertexCapacity = capacity_;
    f.boxFromCoarse = config_.boxFromCoarse ? 1u : 0u;
    f.levelSpanPx = float(config_.splatLevelSpanPx);
    const double pixelAreaMm2 = (in.frameWidthMm / std::max(1u, extent.width)) * (in.frameHeightMm / std::max(1u, extent.height));
    const double sunRadiusRad = std::clamp(in.sunDiameterDeg, 0.0, 20.0) * 0.5 * std::numbers::pi / 180.0;
    f.targetPx = glm::vec2(float(extent.width), float(extent.height));
    f.pixelAreaMm2 = float(pixelAreaMm2);
    f.sunRadiusRad = float(sunRadiusRad);
    f.estimateGrid = uint32_t(config_.estimateGrid > 0 ? config_.estimateGrid : config_.coarseGrid);
    // Centre sampling off: no cell is that large.
    f.centreCellPx = config_.centreSampling ? float(config_.centreCellPx) : std::numeric_limits<float>::max();
    f.sharedPathPx = float(config_.sharedPathPx);
    f.sharedPathCells = float(config_.sharedPathCells);
    f.sharedPathFolds = config_.sharedPathFolds ? 1u : 0u;
    f.sharedPathArea = float(config_.sharedPathArea);
    // The light's tangent of the plan the fine boxes come from (this frame's when it plans anew) and of the
    // plan before, for the boxes' shift with the sun (FlareConfig::shiftPlanBoxes).
    auto tangent = [](const glm::dvec3& d) { return glm::vec2(float(d.x / d.z), float(d.y / d.z)); };
    const bool planTangentKnown = planKey_.light.z > 0.05; // the last plan's light (well in front of the lens)
    const bool tangentKnown = active && light.z > 0.05 && (!keepPlan || planTangentKnown);
    f.shiftPlanBoxes = config_.shiftPlanBoxes && tangentKnown ? 1u : 0u;
    if (f.shiftPlanBoxes != 0u) {
        const bool previous = !keepPlan && sameSetting(key, planKey_) && planTangentKnown;
        const glm::vec2 planTan = tangent(keepPlan ? planKey_.light : light);
        const glm::vec2 before = previous ? tangent(planKey_.light) : planTan;
        f.planTan = glm::vec4(planTan, before);
        f.previousPlan = previous ? 1u : 0u;
    }
    f.soloGhost = in.soloGhost >= 0 ? uint32_t(in.soloGhost) : 0xffffffffu;
    f.maxAdaptiveGrid = uint32_t(config_.maxAdaptiveGrid);
    f.sunActive = active ? 1u : 0u;
    f.minAdaptiveGrid = uint32_t(config_.minAdaptiveGrid);
    f.cutLossBudget = float(std::max(0.0, config_.cutLossBudget));
    f.cutGridMax = uint32_t(cutGridMax(config_));
    f.cutFrameBudget = float(std::clamp(config_.cutFrameBudget, 0.0, 1.0));

    // The previous frame's passes, draws and stats copy are done with the buffers before this frame writes
    // them, and its writes are seen by this frame's reads: a kept plan's indirect dispatches and draws read the
    // counters and draw arguments an earlier frame's compute passes wrote.
    const gpu::MemoryUses everyUse = gpu::kAnyShaderRead | Use::ComputeWrite | Use::IndirectRead |
                                     Use::TransferRead | Use::TransferWrite;
    gpu::memoryBarrier(cmd, everyUse, everyUse);
    vkCmdUpdateBuffer(cmd, frame_.buffer, 0, sizeof(f), &f);
    gpu::memoryBarrier(cmd, Use::TransferWrite, gpu::kAnyShaderRead);
    // Each compute pass reads what the one before wrote, the counters among it as indirect arguments.
    const gpu::MemoryUses nextPass = Use::ComputeRead | Use::ComputeWrite | Use::IndirectRead;

    if (sameImage) { // nothing traced: the kept sums under this frame's sun scale
        ++resolvesOnly_;
        recordResolve(cmd, target, extent, in.clearTarget, timer);
        return;
    }

    // Pilot round over the full entrance box (timed alone: every ghost on the coarse grid at the middle
    // wavelength), then the estimating round, every wavelength, over each ghost's pilot box.
    // Both, and the allocation, only when the plan is made anew.
    const uint64_t g = uint64_t(config_.coarseGrid);
    timer.begin(cmd, "flare.pilot");
    if (!keepPlan && active && !reusePilot) {
        dispatchCompute(cmd, pilot_, 0, groupsFor(uint64_t(ghostCount) * pairsOf(g * g)), coarse_, false); // whole pairs a ghost
        gpu::memoryBarrier(cmd, Use::ComputeWrite, nextPass);
        ++pilots_;
        pilotKey_ = key;
    }
    timer.end(cmd);
    // The plan's three scopes are opened in every frame (empty where the plan is kept), as the pilot's is, so
    // that their medians over a run are of the same frames.
    timer.begin(cmd, "flare.coarse");
    if (!keepPlan && active) {
        dispatchCompute(cmd, plan_, reusePilot ? 3 : 0, groupsFor(ghostCount), coarse_, false); // the pilot boxes
        gpu::memoryBarrier(cmd, Use::ComputeWrite, nextPass);
        // With the sun's disc (f.sunRadiusRad > 0) the middle wavelength again at a turned light (flare_trace.comp).
        const uint64_t g2 = f.estimateGrid, side = FL_FLARE_TURNED_SIDE(g2);
        const uint64_t turned = f.sunRadiusRad > 0.0f ? uint64_t(ghostCount) * side * side : 0;
        dispatchCompute(cmd, trace_, 2, groupsFor(pairsOf(uint64_t(ghostCount) * k * g2 * g2 + turned)), coarse_, false);
        gpu::memoryBarrier(cmd, Use::ComputeWrite, nextPass);
    }
    timer.end(cmd);
    timer.begin(cmd, "flare.estimate");
    if (!keepPlan && active) {
        dispatchCompute(cmd, plan_, 1, groupsFor(ghostCount), coarse_, false);
        gpu::memoryBarrier(cmd, Use::ComputeWrite, nextPass);
    }
    timer.end(cmd);
    timer.begin(cmd, "flare.alloc");
    if (!keepPlan) {
        dispatchCompute(cmd, alloc_, 0, 1, coarse_, false);
        gpu::memoryBarrier(cmd, Use::ComputeWrite, nextPass | gpu::kAnyShaderRead);
        ++plansMade_;
        planKey_ = key;
    }
    timer.end(cmd);

    imageKey_ = splat ? key : FrameKey{};
    timer.begin(cmd, "flare.trace");
    if (!sameTrace) {
        // The one-path ghosts' vertices (first) with every wavelength's throughput, then the others'.
        // Their vertices do not overlap, but both may reset the trace's fold counts (plans, counters):
        // ordered like any two passes.
        dispatchCompute(cmd, traceSpectral_, 1, 0, vertices_, true, offsetof(gpu::FlareCounters, dispatchOnePath));
        gpu::memoryBarrier(cmd, Use::ComputeWrite, nextPass);
        dispatchCompute(cmd, trace_, 1, 0, vertices_, true, offsetof(gpu::FlareCounters, dispatchRest));
        gpu::memoryBarrier(cmd, Use::ComputeWrite, nextPass);
    }
    timer.end(cmd);
    timer.begin(cmd, "flare.area");
    if (!sameTrace) {
        dispatchCompute(cmd, area_, 0, 0, vertices_, true);
        ++traces_;
        traceKey_ = key;
    }
    // The raster's draws and the splat's (indirect) dispatch read what the trace and the area pass wrote.
    gpu::memoryBarrier(cmd, Use::ComputeWrite, nextPass | gpu::kAnyShaderRead);
    timer.end(cmd);

    if (splat) {
        timer.begin(cmd, "flare.splat");
        vkCmdFillBuffer(cmd, splat_.buffer, 0, splatBytes, 0); // this target's planes only
        gpu::memoryBarrier(cmd, Use::TransferWrite, Use::ComputeRead | Use::ComputeWrite);
        if (active) dispatchCompute(cmd, f.sunRadiusRad > 0.0f ? splatDisc_ : splatPass_, 0, 0, vertices_, true);
        gpu::memoryBarrier(cmd, Use::ComputeWrite, Use::ComputeRead | Use::FragmentRead);
        timer.end(cmd);
        recordResolve(cmd, target, extent, in.clearTarget, timer);
        return;
    }
    timer.begin(cmd, "flare.raster");
    gpu::beginColorRendering(cmd, target, extent, in.clearTarget ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_LOAD);
    const gpu::Pipeline& p = view == FL_FLARE_VIEW_GRID ? rasterGrid_ : rasterAdd_;
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.pipeline);
    VkDescriptorBufferInfo bi[5] = {{header_.buffer, 0, VK_WHOLE_SIZE},
                                    {frame_.buffer, 0, VK_WHOLE_SIZE},
                                    {plans_.buffer, 0, VK_WHOLE_SIZE},
                                    {vertices_.buffer, 0, VK_WHOLE_SIZE},
                                    {areas_.buffer, 0, VK_WHOLE_SIZE}};
    std::vector<VkWriteDescriptorSet> writes;
    for (uint32_t i = 0; i < 5; ++i)
        writes.push_back(gpu::writeBuffer(i, kRasterBindingTypes[i], &bi[i]));
    VkDescriptorImageInfo image{sampler_, aperture_.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    writes.push_back(gpu::writeImage(5, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &image));
    const VkDescriptorBufferInfo spectral{spectral_.buffer, 0, VK_WHOLE_SIZE};
    writes.push_back(gpu::writeBuffer(kRasterSpectralBinding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, &spectral));
    gpu::pushDescriptors(*ctx_, cmd, p, writes);
    if (active)
        for (uint32_t gi = 0; gi < ghostCount; ++gi) {
            if (in.soloGhost >= 0 && gi != uint32_t(in.soloGhost)) continue;
            gpu::FlarePush push{glm::uvec4(gi, 0u, 0u, 0u)};
            vkCmdPushConstants(cmd, p.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                               sizeof(push), &push);
            vkCmdDrawIndirect(cmd, draws_.buffer, VkDeviceSize(gi) * 5 * sizeof(uint32_t), 1, 0);
        }
    vkCmdEndRendering(cmd);
    timer.end(cmd);
}

std::vector<uint8_t> FlareRenderer::readBuffer(const gpu::Buffer& buffer) const {
    gpu::Buffer staging = gpu::createBuffer(*ctx_, buffer.size, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryKind::HostVisible);
    gpu::submitNow(*ctx_, [&](VkCommandBuffer cmd) {
        VkBufferCopy copy{0, 0, buffer.size};
        vkCmdCopyBuffer(cmd, buffer.buffer, staging.buffer, 1, &copy);
    });
    std::vector<uint8_t> out(buffer.size);
    std::memcpy(out.data(), staging.mapped, out.size());
    gpu::destroyBuffer(*ctx_, staging);
    return out;
}

FlareStats FlareRenderer::statsFrom(const uint8_t* c, const uint8_t* p) const {
    FlareStats s = reuseStats();
    gpu::FlareCounters counters;
    std::memcpy(&counters, c, sizeof(counters));
    s.items = counters.counts.x, s.vertices = counters.counts.y, s.drawn = counters.counts.z;
    s.culled = counters.counts.w, s.lowered = counters.misc.x, s.folds = counters.misc.y;
    s.cutLevel = counters.cull.x, s.culledPeakSum = counters.cull.y;
    for (size_t i = 0; i < upload_.ghostList.size(); ++i) {
        gpu::FlareGhostPlan plan;
        std::memcpy(&plan, p + i * sizeof(plan), sizeof(plan));
        GhostPlanInfo g;
        g.ghost = upload_.ghostList[i];
        g.grid = int(plan.grid.x);
        g.drawn = plan.grid.z != 0;
        g.folds = plan.grid.w;
        g.lowered = plan.misc.z != 0;
        g.splatLevel = plan.misc.w;
        g.sharedPath = plan.paths.x < uint32_t(wavelengthCount());
        g.dispersionPx = plan.dispersion.x;
        g.cellDispersion = plan.dispersion.y;
        g.cutLoss = plan.dispersion.z;
        g.gridBeforeCuts = int(plan.dispersion.w);
        g.energyMm2 = plan.stats.x, g.peakRatio = plan.stats.y, g.variation = plan.stats.z, g.peakDisplay = plan.stats.w;
        s.ghosts.push_back(g);
        s.sharedPaths += g.drawn && g.sharedPath ? 1u : 0u;
        s.raisedAtCuts += g.drawn && g.grid > g.gridBeforeCuts ? 1u : 0u;
    }
    return s;
}

FlareStats FlareRenderer::reuseStats() const {
    FlareStats s;
    s.frames = frames_, s.plansMade = plansMade_, s.traces = traces_, s.resolvesOnly = resolvesOnly_;
    s.pilots = pilots_;
    s.sunActive = lastActive_;
    return s;
}

FlareStats FlareRenderer::readStats() const {
    const std::vector<uint8_t> c = readBuffer(counters_);
    const std::vector<uint8_t> p = readBuffer(plans_);
    return statsFrom(c.data(), p.data());
}

void FlareRenderer::recordStatsCopy(VkCommandBuffer cmd) {
    const uint32_t slot = uint32_t(frames_ % 2);
    gpu::Buffer& copy = statsCopies_[slot];
    if (statsCopied_[slot] != 0) { // recorded two frames ago: complete (see lateStats)
        const uint8_t* bytes = static_cast<const uint8_t*>(copy.mapped);
        late_ = statsFrom(bytes, bytes + sizeof(gpu::FlareCounters));
    }
    gpu::memoryBarrier(cmd, Use::ComputeWrite | Use::TransferWrite, Use::TransferRead);
    VkBufferCopy a{0, 0, sizeof(gpu::FlareCounters)};
    vkCmdCopyBuffer(cmd, counters_.buffer, copy.buffer, 1, &a);
    VkBufferCopy b{0, sizeof(gpu::FlareCounters), plans_.size};
    vkCmdCopyBuffer(cmd, plans_.buffer, copy.buffer, 1, &b);
    gpu::memoryBarrier(cmd, Use::TransferWrite, Use::HostRead);
    statsCopied_[slot] = frames_;
}

std::vector<gpu::FlareGhostPlan> FlareRenderer::readPlans() const {
    const std::vector<uint8_t> p = readBuffer(plans_);
    std::vector<gpu::FlareGhostPlan> plans(upload_.ghostList.size());
    std::memcpy(plans.data(), p.data(), std::min(p.size(), plans.size() * sizeof(gpu::FlareGhostPlan)));
    return plans;
}

std::vector<glm::dvec4> FlareRenderer::readPilotBoxes() const {
    std::vector<glm::dvec4> out;
    for (const gpu::FlareGhostPlan& plan : readPlans()) out.push_back(glm::dvec4(plan.pilotBox));
    return out;
}

FlareRenderer::FineGrid FlareRenderer::readFineGrid(int ghost, int wavelength) const {
    FineGrid out;
    if (ghost < 0 || size_t(ghost) >= upload_.ghostList.size() || wavelength < 0 || wavelength >= wavelengthCount())
        return out;
    const gpu::FlareGhostPlan plan = readPlans()[size_t(ghost)];
    if (plan.grid.z == 0 || plan.grid.x < 2) return out;
    out.n = int(plan.grid.x);
    out.box = glm::dvec4(plan.box);
    const std::vector<uint8_t> v = readBuffer(vertices_);
    const size_t count = size_t(out.n) * size_t(out.n);
    out.sharedPath = plan.paths.x < uint32_t(wavelengthCount());
    const size_t first = size_t(plan.grid.y) + (out.sharedPath ? 0 : size_t(wavelength) * count);
    if ((first + count) * sizeof(gpu::FlareVertex) > v.size()) return FineGrid{};
    out.vertices.resize(count);
    std::memcpy(out.vertices.data(), v.data() + first * sizeof(gpu::FlareVertex), count * sizeof(gpu::FlareVertex));
    if (out.sharedPath) { // the asked wavelength's throughput along the one path (spectral_: K floats a vertex)
        const std::vector<uint8_t> bytes = readBuffer(spectral_);
        const size_t k = size_t(wavelengthCount());
        if ((first + count) * k * sizeof(float) > bytes.size()) return FineGrid{};
        for (size_t i = 0; i < count; ++i)
            std::memcpy(&out.vertices[i].stopB.z, bytes.data() + ((first + i) * k + size_t(wavelength)) * sizeof(float),
                        sizeof(float));
    }
    return out;
}

std::vector<float> FlareRenderer::readOutputs() const {
    std::vector<float> out;
    auto append = [&](const std::vector<uint8_t>& bytes, size_t offset, size_t count) {
        const size_t start = out.size();
        out.resize(start + count);
        std::memcpy(out.data() + start, bytes.data() + offset, count * sizeof(float));
    };
    for (const gpu::Buffer* b : {&coarse_, &vertices_, &areas_}) {
        const std::vector<uint8_t> bytes = readBuffer(*b);
        append(bytes, 0, bytes.size() / sizeof(float));
    }
    const std::vector<uint8_t> plans = readBuffer(plans_); // the float members: box and stats
    for (size_t i = 0; i < upload_.ghostList.size(); ++i)
        append(plans, i * sizeof(gpu::FlareGhostPlan) + offsetof(gpu::FlareGhostPlan, box), 8);
    const std::vector<uint8_t> counters = readBuffer(counters_);
    append(counters, offsetof(gpu::FlareCounters, cull), 4);
    return out;
}

} // namespace fl::flare
