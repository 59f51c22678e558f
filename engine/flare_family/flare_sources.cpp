#include "flare_family/flare_sources.h"

#include "render/camera.h"

#include <algorithm>
#include <cmath>

namespace fl::flare_family {

FlareSource projectSource(const glm::dmat4& clipFromWorld, const glm::dvec4& p, const glm::dvec3& irradiance) {
    FlareSource s;
    s.irradianceRgb = irradiance;
    const glm::dvec4 clip = clipFromWorld * p;
    // A light exactly in the camera plane or behind it has w <= 0: no image, and no division by it.
    s.inFront = clip.w > 1e-9 * (std::abs(clip.x) + std::abs(clip.y) + 1e-30);
    if (!s.inFront) return s;
    s.ndc = glm::dvec2(clip.x, clip.y) / clip.w;
    s.depth = p.w == 0.0 ? 0.0 : std::clamp(clip.z / clip.w, 0.0, 1.0);
    s.onScreen = std::abs(s.ndc.x) <= 1.0 && std::abs(s.ndc.y) <= 1.0 && std::isfinite(s.ndc.x) &&
                 std::isfinite(s.ndc.y);
    if (!std::isfinite(s.ndc.x) || !std::isfinite(s.ndc.y)) s.inFront = false;
    return s;
}

static double spotCone(const scene::Light& l, const glm::dvec3& towardCamera) {
    if (l.type != scene::LightType::Spot) return 1.0;
    const double cosOuter = std::cos(double(l.outerConeRad)), cosInner = std::cos(double(l.innerConeRad));
    const double scale = 1.0 / std::max(1e-3, cosInner - cosOuter);
    const double cd = glm::dot(glm::normalize(glm::dvec3(l.directionWorld)), towardCamera);
    const double t = std::clamp(cd * scale - cosOuter * scale, 0.0, 1.0);
    return t * t;
}

FlareFamilyFrame flareFamilyFrame(const render::FrameSettings& settings, const std::vector<scene::Light>& lights,
                                  VkExtent2D extent, double frameWidthMm, double frameHeightMm, double n) {
    FlareFamilyFrame f;
    const float aspect = float(extent.width) / float(std::max(1u, extent.height));
    const glm::dmat4 proj = glm::dmat4(render::clipFromView(settings.camera, aspect));
    const glm::dmat4 clipFromWorld = glm::dmat4(render::clipFromWorld(settings.camera, aspect));
    f.tanHalfFovX = 1.0 / std::abs(proj[0][0]);
    f.tanHalfFovY = 1.0 / std::abs(proj[1][1]);
    f.frameWidthMm = frameWidthMm;
    f.frameHeightMm = frameHeightMm;
    f.workingFNumber = n;
    f.sunDiscInFrame = settings.sky && settings.sun.illuminanceLux > 0.0;
    const glm::dvec3 eye(settings.camera.positionWorld);
    if (settings.sun.illuminanceLux > 0.0) {
        FlareSource sun = projectSource(clipFromWorld, glm::dvec4(glm::dvec3(settings.sun.directionToSunWorld), 0.0),
                                        glm::dvec3(settings.sun.colorLinear) * settings.sun.illuminanceLux *
                                            settings.sun.visibleFraction * settings.exposure);
        sun.isSun = true;
        // The sun's visibility is the fraction of its disc (render/sun_visibility.h) already in its
        // irradiance: the pixel probe, whose footprint changes with the frame size, is not asked.
        sun.visibilityKnown = true;
        f.sources.push_back(sun);
    }
    for (size_t i = 0; i < lights.size(); ++i) {
        if (int(i) == settings.sunLight) continue;
        const scene::Light& l = lights[i];
        const glm::dvec3 color = glm::dvec3(l.colorLinear) * double(l.intensity) * settings.exposure;
        if (l.type == scene::LightType::Directional) {
            f.sources.push_back(projectSource(clipFromWorld, glm::dvec4(-glm::dvec3(l.directionWorld), 0.0), color));
            continue;
        }
        const glm::dvec3 toCamera = eye - glm::dvec3(l.positionWorld);
        const double d2 = std::max(1e-8, glm::dot(toCamera, toCamera));
        const glm::dvec3 e = color * spotCone(l, toCamera / std::sqrt(d2)) / d2;
        f.sources.push_back(projectSource(clipFromWorld, glm::dvec4(glm::dvec3(l.positionWorld), 1.0), e));
    }
    std::stable_sort(f.sources.begin(), f.sources.end(), [](const FlareSource& a, const FlareSource& b) {
        return maxChannel(a.irradianceRgb) > maxChannel(b.irradianceRgb);
    });
    if (f.sources.size() > size_t(kMaxFlareSources)) f.sources.resize(size_t(kMaxFlareSources));
    return f;
}

} // namespace fl::flare_family
