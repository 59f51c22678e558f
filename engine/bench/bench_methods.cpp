#include "bench/bench_methods.h"

#include "bench/image_error.h"
#include "core/error.h"
#include "flare/flare_camera.h"
#include "flare/flare_quality.h"
#include "flare/sensor_image.h"
#include "flare_family/screen_ghosts.h"
#include "flare_family/visibility.h"
#include "gpu/resources.h"
#include "render/renderer.h"

#include <glm/gtc/packing.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>

namespace fl::bench {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::string cullName(double c) {
    if (c <= 0.0) return "c0";
    char b[32];
    std::snprintf(b, sizeof(b), "c%.0e", c);
    return b;
}

// Repeated frames, each submitted and waited for: warm-up first, then up to `frames` (at least 3 when the
// budget runs out). One slow first frame (over a second) is the only warm-up.
template <class Record>
void timeFrames(const gpu::Context& ctx, const TimingSettings& t, Record&& record, MethodRun& out) {
    gpu::GpuTimer timer;
    timer.init(ctx);
    if (t.profile) timer.enableProfiling(ctx);
    std::map<std::string, std::vector<double>> passes;
    std::vector<std::string> order;
    std::vector<double> wall, cpu;
    int warmup = t.warmup;
    double measuredMs = 0.0;
    for (int i = 0;; ++i) {
        double recordMs = 0.0;
        const Clock::time_point start = Clock::now();
        gpu::submitNow(ctx, [&](VkCommandBuffer cmd) {
            const Clock::time_point r0 = Clock::now();
            timer.reset(cmd);
            record(cmd, timer, i);
            recordMs = msSince(r0);
        });
        const double frameMs = msSince(start);
        if (i == 0 && frameMs > 1000.0) warmup = std::min(warmup, 1);
        if (i < warmup) continue;
        wall.push_back(frameMs), cpu.push_back(recordMs);
        measuredMs += frameMs;
        for (const gpu::GpuTimer::Scope& s : timer.read(ctx)) {
            if (!passes.count(s.name)) order.push_back(s.name);
            passes[s.name].push_back(s.milliseconds);
        }
        if (int(wall.size()) >= t.frames || (measuredMs > t.budgetSeconds * 1000.0 && wall.size() >= 3)) break;
    }
    timer.destroy(ctx);
    out.frames = int(wall.size());
    out.wallMs = median(wall);
    for (double w : wall) out.wallMeanMs += w / double(wall.size());
    out.cpuRecordMs = median(cpu);
    out.gpuMs = 0.0;
    for (const std::string& n : order) {
        out.passes.push_back({n, median(passes[n])});
        out.gpuMs += out.passes.back().milliseconds;
    }
}

gpu::Image colorTarget(const gpu::Context& ctx, VkExtent2D extent, VkFormat format) {
    gpu::ImageDesc d;
    d.extent = extent;
    d.format = format;
    d.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    gpu::Image image = gpu::createImage(ctx, d);
    gpu::submitNow(ctx, [&](VkCommandBuffer cmd) {
        gpu::transitionImage(cmd, image.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    });
    return image;
}

// Names the output buffers (FlareRenderer::readOutputs order) that hold NaN or Inf.
std::string nonFiniteBuffers(const std::vector<float>& out, size_t coarseFloats, size_t ghosts, size_t& count) {
    const size_t plans = ghosts * 8, counters = 4;
    const size_t rest = out.size() >= coarseFloats + plans + counters ? out.size() - coarseFloats - plans - counters : 0;
    const size_t capacity = rest / 16;
    const std::pair<const char*, size_t> parts[] = {
        {"coarse", coarseFloats}, {"vertices", capacity * 12}, {"areas", capacity * 4}, {"plans", plans},
        {"counters", counters}};
    std::string where;
    size_t offset = 0;
    count = 0;
    for (const auto& [name, size] : parts) {
        size_t n = 0;
        for (size_t i = offset; i < std::min(out.size(), offset + size); ++i) n += std::isfinite(out[i]) ? 0 : 1;
        if (n > 0) where += std::string(where.empty() ? "" : ", ") + name + " " + std::to_string(n);
        count += n;
        offset += size;
    }
    return where;
}

void runTraced(const gpu::Context& ctx, const optics::Lens& lens, const BenchMethod& m, const BenchScene& scene,
               const TimingSettings& t, MethodRun& out) {
    flare::FlareConfig config = m.config;
    config.aperture = apertureSettingsFor(scene.aperture);
    config.targetFormat = VK_FORMAT_R16G16B16A16_SFLOAT; // the app's flare target
    const VkExtent2D extent{std::max(1u, t.width / uint32_t(m.resolutionDivisor)),
                            std::max(1u, t.height / uint32_t(m.resolutionDivisor))};
    const flare::LensCamera camera = flare::lensCamera(lens, t.width, t.height);
    {
        flare::FlareRenderer renderer;
        struct Guard {
            flare::FlareRenderer& r;
            ~Guard() { r.destroy(); }
        } guard{renderer};
        renderer.init(ctx, lens, config);
        gpu::Image target = colorTarget(ctx, extent, config.targetFormat);
        flare::FlareFrameInput in;
        in.lightDirection = scene.lightDirection;
        in.sunScale = glm::dvec3(scene.sunScale);
        in.frameWidthMm = camera.frameWidthMm, in.frameHeightMm = camera.frameHeightMm;
        in.clearTarget = true;
        timeFrames(ctx, t, [&](VkCommandBuffer cmd, gpu::GpuTimer& timer, int frame) {
            in.lightDirection = flare::tiltLightDirection(scene.lightDirection, t.sunStepDeg * frame);
            renderer.record(cmd, target.view, extent, in, timer);
        }, out);
        gpu::destroyImage(ctx, target);
        out.stats = renderer.readStats();
        out.wavelengths = renderer.wavelengthCount();
        if (t.checkOutputs) {
            const size_t k = size_t(renderer.wavelengthCount()), g = size_t(renderer.config().coarseGrid);
            const size_t ghosts = renderer.upload().ghostList.size();
            const std::vector<float> outputs = renderer.readOutputs();
            const size_t coarseFloats = flare::coarseVertexCount(ghosts, k, g) * 12;
            out.nonFiniteWhere = nonFiniteBuffers(outputs, coarseFloats, ghosts, out.nonFinite);
            // FlareVertex: 12 floats, sensor.w (index 3) is 1 for a valid vertex, 0 for missed or TIR.
            const size_t capacity = (outputs.size() - coarseFloats - ghosts * 8 - 4) / 16;
            const size_t used = std::min<size_t>(out.stats.vertices, capacity);
            size_t lost = 0;
            for (size_t v = 0; v < used; ++v) lost += outputs[coarseFloats + v * 12 + 3] == 1.0f ? 0 : 1;
            out.lostFraction = used > 0 ? double(lost) / double(used) : 0.0;
        }
    }
    config.targetFormat = VK_FORMAT_R32G32B32A32_SFLOAT; // renderSensorImage's
    flare::FlareRenderer renderer;
    struct Guard {
        flare::FlareRenderer& r;
        ~Guard() { r.destroy(); }
    } guard{renderer};
    renderer.init(ctx, lens, config);
    const glm::dvec3 scale(scene.sunScale);
    // A method that keeps its plan over replanDeg of sun motion is measured at its worst: the plan made for a
    // sun that far back (toward the axis), the image drawn for the scene's sun with that plan. One that starts
    // its plans from the last pilot round's boxes (pilotReuseDeg) made that plan from a pilot traced for a sun
    // pilotReuseDeg further back still.
    if (config.replanDeg > 0.0 && config.pilotReuseDeg > config.replanDeg)
        flare::renderSensorImage(ctx, renderer,
                                 flare::tiltLightDirection(scene.lightDirection, -0.99 * (config.replanDeg + config.pilotReuseDeg)),
                                 scene.compareWidth, scene.compareHeight, -1, scale);
    if (config.replanDeg > 0.0)
        flare::renderSensorImage(ctx, renderer, flare::tiltLightDirection(scene.lightDirection, -0.99 * config.replanDeg),
                                 scene.compareWidth, scene.compareHeight, -1, scale);
    out.image = flare::renderSensorImage(ctx, renderer, scene.lightDirection, scene.compareWidth, scene.compareHeight,
                                         -1, scale).rgba;
    const std::vector<optics::Ghost>& list = renderer.upload().ghostList;
    const std::vector<optics::Ghost> all = optics::enumerateGhosts(lens);
    for (size_t top : scene.topGhosts) {
        const auto it = std::find(list.begin(), list.end(), all.at(top));
        if (it == list.end()) {
            out.topImages.push_back(std::vector<float>(out.image.size(), 0.0f));
            continue;
        }
        out.topImages.push_back(flare::renderSensorImage(ctx, renderer, scene.lightDirection, scene.compareWidth,
                                                         scene.compareHeight, int(it - list.begin()), scale).rgba);
    }
    size_t bad = countNonFinite(out.image);
    if (bad > 0) {
        out.nonFinite += bad;
        out.nonFiniteWhere += std::string(out.nonFiniteWhere.empty() ? "" : ", ") + "image " + std::to_string(bad);
    }
}

// The paraxial sprites of the sun on an RGBA16F target covering frameWidthMm x frameHeightMm.
struct SpriteTarget {
    gpu::Image hdr, depth;
    VkExtent2D extent{};
    flare_family::FlareFamilyFrame frame;
};

SpriteTarget spriteTarget(const gpu::Context& ctx, VkExtent2D extent, double frameWidthMm, double frameHeightMm,
                          const BenchScene& scene, const flare_family::ParaxialGhostSet& set) {
    SpriteTarget t;
    t.extent = extent;
    t.hdr = colorTarget(ctx, extent, render::Renderer::kHdrFormat);
    gpu::ImageDesc d;
    d.extent = extent;
    d.format = render::Renderer::kDepthFormat;
    d.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
    t.depth = gpu::createImage(ctx, d);
    gpu::submitNow(ctx, [&](VkCommandBuffer cmd) {
        gpu::transitionImage(cmd, t.depth.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                             VK_IMAGE_ASPECT_DEPTH_BIT);
        VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        a.imageView = t.depth.view;
        a.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
        a.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        a.clearValue.depthStencil = {0.0f, 0}; // reverse Z: far
        VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
        ri.renderArea = {{0, 0}, extent};
        ri.layerCount = 1;
        ri.pDepthAttachment = &a;
        vkCmdBeginRendering(cmd, &ri);
        vkCmdEndRendering(cmd);
    });
    // The sun as the only source, visible regardless of the probe (offscreen lights forced visible), with
    // an irradiance that makes a unit irradiance ratio the sun scale (the traced ghosts' units).
    flare_family::FlareFamilyFrame& f = t.frame;
    f.frameWidthMm = frameWidthMm, f.frameHeightMm = frameHeightMm;
    f.workingFNumber = 4.0; // cancels: the irradiance below divides by the same factor
    f.offscreenLights = true;
    flare_family::FlareSource sun;
    sun.irradianceRgb = glm::dvec3(scene.sunScale / flare::radiancePerIrradiance(f.workingFNumber));
    const glm::dvec3 l = glm::normalize(scene.lightDirection);
    const glm::dvec2 slope(l.x / l.z, l.y / l.z);
    // Photograph position of the paraxial direct image (x right, y up) -> Vulkan NDC (y down).
    // (paraxial_compare.cpp: a ghost lies at -centerRatio * directImagePerSlopeMm * slope in the photograph.)
    const glm::dvec2 photoMm = -set.directImagePerSlopeMm * slope;
    sun.ndc = glm::dvec2(photoMm.x / (0.5 * frameWidthMm), -photoMm.y / (0.5 * frameHeightMm));
    sun.inFront = l.z > 0.02;
    sun.onScreen = false;
    sun.isSun = true;
    f.sources.push_back(sun);
    return t;
}

void destroySpriteTarget(const gpu::Context& ctx, SpriteTarget& t) {
    gpu::destroyImage(ctx, t.hdr);
    gpu::destroyImage(ctx, t.depth);
}

void recordSprites(VkCommandBuffer cmd, SpriteTarget& t, flare_family::LightVisibility& vis,
                   flare_family::ScreenGhostPass& pass, gpu::GpuTimer& timer) {
    gpu::beginColorRendering(cmd, t.hdr.view, t.extent, VK_ATTACHMENT_LOAD_OP_CLEAR);
    vkCmdEndRendering(cmd);
    render::HdrPassInfo info{t.hdr.image, t.hdr.view, t.depth.view, t.extent, VK_NULL_HANDLE, nullptr};
    vis.record(cmd, info, t.frame);
    pass.record(cmd, info, t.frame, vis, timer);
}

void runParaxial(const gpu::Context& ctx, const optics::Lens& lens, const BenchMethod& m, const BenchScene& scene,
                 const TimingSettings& t, MethodRun& out) {
    flare_family::ScreenGhostSettings ss;
    ss.aperture = apertureSettingsFor(scene.aperture);
    ss.wavelengths = m.wavelengths;
    ss.cullThreshold = m.cullThreshold;
    ss.includeSun = true;
    ss.haloStrength = 0.0; // not physical: the reference has none
    flare_family::ScreenGhostPass pass;
    flare_family::LightVisibility vis;
    struct Guard {
        flare_family::ScreenGhostPass& p;
        flare_family::LightVisibility& v;
        ~Guard() { p.destroy(), v.destroy(); }
    } guard{pass, vis};
    pass.init(ctx, lens, ss);
    vis.init(ctx);
    out.wavelengths = int(pass.ghosts().wavelengthsNm.size());
    const flare::LensCamera camera = flare::lensCamera(lens, t.width, t.height);
    const VkExtent2D extent{std::max(1u, t.width / uint32_t(m.resolutionDivisor)),
                            std::max(1u, t.height / uint32_t(m.resolutionDivisor))};
    SpriteTarget timed = spriteTarget(ctx, extent, camera.frameWidthMm, camera.frameHeightMm, scene, pass.ghosts());
    timeFrames(ctx, t, [&](VkCommandBuffer cmd, gpu::GpuTimer& timer, int) { recordSprites(cmd, timed, vis, pass, timer); },
               out);
    out.sprites = pass.spritesDrawn();
    destroySpriteTarget(ctx, timed);
    size_t bad = 0;
    for (const gpu::GpuFlareSprite& s : pass.lastSprites())
        for (const glm::vec4& v : {s.centerHalfSize, s.color, s.params})
            for (int c = 0; c < 4; ++c) bad += std::isfinite(v[c]) ? 0 : 1;
    if (bad > 0) out.nonFiniteWhere = "sprites " + std::to_string(bad);

    const int h = scene.compareHeight > 0 ? scene.compareHeight
                                          : std::max(1, int(std::lround(scene.compareWidth * lens.sensorHeightMm / lens.sensorWidthMm)));
    const VkExtent2D sensorExtent{uint32_t(scene.compareWidth), uint32_t(h)};
    SpriteTarget sensor = spriteTarget(ctx, sensorExtent, lens.sensorWidthMm, lens.sensorHeightMm, scene, pass.ghosts());
    gpu::GpuTimer timer;
    timer.init(ctx);
    gpu::submitNow(ctx, [&](VkCommandBuffer cmd) {
        timer.reset(cmd);
        recordSprites(cmd, sensor, vis, pass, timer);
    });
    timer.destroy(ctx);
    const std::vector<uint8_t> bytes =
        gpu::readbackImage(ctx, sensor.hdr.image, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, sensorExtent, 8);
    destroySpriteTarget(ctx, sensor);
    out.image.resize(bytes.size() / 2);
    for (size_t i = 0; i < out.image.size(); ++i) {
        uint16_t half;
        std::memcpy(&half, bytes.data() + 2 * i, 2);
        out.image[i] = i % 4 == 3 ? 1.0f : glm::unpackHalf1x16(half);
    }
    const size_t imageBad = countNonFinite(out.image);
    if (imageBad > 0)
        out.nonFiniteWhere += std::string(out.nonFiniteWhere.empty() ? "" : ", ") + "image " + std::to_string(imageBad);
    out.nonFinite = bad + imageBad;
}

} // namespace

flare::ApertureSettings apertureSettingsFor(const optics::ApertureShape& shape) {
    flare::ApertureSettings a;
    a.blades = shape.blades;
    a.rotationDeg = shape.rotationDeg;
    return a;
}

std::vector<BenchMethod> benchMethods(const MethodListOptions& o, size_t ghostCount) {
    const std::vector<int> grids = !o.grids.empty() ? o.grids : o.quick ? std::vector<int>{8, 16, 32}
                                                                        : std::vector<int>{8, 16, 32, 64, 128};
    const std::vector<int> wls = !o.wavelengths.empty() ? o.wavelengths : o.quick ? std::vector<int>{1, 3}
                                                                                  : std::vector<int>{1, 3, 7, 11};
    const std::vector<double> culls = !o.culls.empty() ? o.culls : o.quick ? std::vector<double>{1e-2, 1e-3}
                                                                           : std::vector<double>{1e-2, 1e-3, 1e-4, 1e-5};
    std::vector<BenchMethod> out;
    // Grenier's 2017 implementation ("Physically Based Lens Flare"): every ghost on a 32x32 grid over the full entrance box, 3 wavelengths, no culling.
    BenchMethod base;
    base.series = "2017 baseline";
    base.name = "baseline-g32-w3";
    base.config.fixedGrid = 32;
    base.config.wavelengths = 3;
    base.config.cullThreshold = 0.0;
    base.config.boxFromCoarse = false;
    base.config.coarseGrid = 8; // needed by the renderer's plan pass only; that implementation had none
    base.config.maxVertices = uint32_t(std::min<uint64_t>(ghostCount * 3 * 32 * 32, o.maxVertices));
    base.isBaseline = true;
    out.push_back(base);
    for (int w : wls)
        for (int n : grids) {
            const uint64_t vertices = uint64_t(ghostCount) * uint64_t(w) * uint64_t(n) * uint64_t(n);
            if (vertices > o.maxVertices) continue;
            BenchMethod m;
            m.series = "fixed grid (" + std::to_string(w) + " wavelength" + (w > 1 ? "s)" : ")");
            m.name = "fixed-g" + std::to_string(n) + "-w" + std::to_string(w);
            m.config.fixedGrid = n;
            m.config.wavelengths = w;
            m.config.cullThreshold = 0.0;
            m.config.maxVertices = uint32_t(vertices);
            out.push_back(m);
        }
    for (double c : culls) {
        BenchMethod m;
        m.series = "adaptive grids + culling";
        m.name = "adaptive-" + cullName(c);
        m.config.cullThreshold = c;
        out.push_back(m);
    }
    // The presets of the app (--flare-quality), culling at the app's default threshold.
    for (flare::FlareQuality q : {flare::FlareQuality::Draft, flare::FlareQuality::Default, flare::FlareQuality::Quality}) {
        BenchMethod m;
        m.series = "presets (--flare-quality)";
        m.name = std::string("preset-") + flare::flareQualityName(q);
        m.config = flare::withFlareQuality(flare::FlareConfig{}, q);
        m.isDefault = q == flare::FlareQuality::Default;
        out.push_back(m);
    }
    // The presets that trace ghosts of little dispersion on one path, with every wavelength traced instead:
    // what the one path (FlareConfig::sharedPathPx) buys and costs (not in the quick sweep).
    for (flare::FlareQuality q : {flare::FlareQuality::Draft, flare::FlareQuality::Default}) {
        if (o.quick) break;
        BenchMethod m;
        m.series = "presets, every wavelength traced";
        m.name = std::string("preset-") + flare::flareQualityName(q) + "-every-wavelength";
        m.config = flare::withFlareQuality(flare::FlareConfig{}, q);
        m.config.sharedPathPx = 0.0;
        out.push_back(m);
    }
    const std::vector<double> paraxialCulls = o.quick ? std::vector<double>{1e-3} : std::vector<double>{1e-2, 1e-3, 1e-4, 0.0};
    for (double c : paraxialCulls) {
        BenchMethod m;
        m.series = "paraxial sprites";
        m.name = "paraxial-w3-" + cullName(c);
        m.kind = MethodKind::Paraxial;
        m.wavelengths = 3;
        m.cullThreshold = c;
        out.push_back(m);
    }
    if (!o.only.empty()) {
        std::vector<BenchMethod> kept;
        for (const std::string& name : o.only) {
            auto it = std::find_if(out.begin(), out.end(), [&](const BenchMethod& m) { return m.name == name; });
            if (it == out.end()) {
                std::string names;
                for (const BenchMethod& m : out) names += (names.empty() ? "" : ", ") + m.name;
                throwUserError("--methods: no method '" + name + "' (there are: " + names + ")");
            }
            kept.push_back(*it);
        }
        out = kept;
    }
    for (BenchMethod& m : out) m.resolutionDivisor = o.resolutionDivisor;
    if (o.resolutionDivisor != 1)
        for (size_t i = 0, n = out.size(); i < n; ++i)
            if (out[i].isBaseline || out[i].isDefault) {
                BenchMethod full = out[i];
                full.series = "full resolution (baseline, default)";
                full.name += "-res1";
                full.resolutionDivisor = 1;
                full.isDefault = full.isBaseline = false;
                out.push_back(full);
            }
    return out;
}

MethodRun runMethod(const gpu::Context& ctx, const optics::Lens& lens, const BenchMethod& method,
                    const BenchScene& scene, const TimingSettings& timing) {
    MethodRun out;
    if (method.kind == MethodKind::Traced)
        runTraced(ctx, lens, method, scene, timing, out);
    else
        runParaxial(ctx, lens, method, scene, timing, out);
    return out;
}

} // namespace fl::bench
