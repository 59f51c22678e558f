#version 460
// Plan pass, part 1: one invocation per ghost reads its coarse grids (all wavelengths), in two rounds: a
// pilot over the full entrance box finds where the ghost's rays pass, then over that pilot box it estimates
// what the full computation would give: the entrance box of the rays that pass every aperture (plus 1.5
// coarse cells), the energy on the sensor, the peak irradiance ratio (from the exact quad areas), and how
// much the bundle deforms (coefficient of variation of the area scale), which picks the fine grid.
#extension GL_GOOGLE_include_directive : require
#include "flare_common.h"

layout(local_size_x = FL_FLARE_GROUP) in;

layout(push_constant) uniform Push { FlarePush push; };

// How far a vertex is from passing every aperture (<= 0: it passes): the worse of the relative radius over 1
// and the stop's SDF (stop radii); +inf for a ray that missed.
float missBy(FlareVertex v) { return v.sensor.w > 0.5 ? max(v.sensor.z - 1.0, v.stopB.w) : 1e30; }

// Mode 0 (pilot): over the coarse grid of the middle wavelength over the full entrance box, the box of the rays that pass (plus 1.5
// cells) or, when none passes, 1.5 cells around the ray that came nearest: a bundle narrower than a coarse
// cell slips between the vertices, and the second coarse pass, over this box, finds it. An empty box when
// no ray arrives at all.
void pilot(uint g) {
    uint G = frame.config.x, K = header.counts.z;
    vec4 full = frame.fullBox;
    vec2 cell = (full.zw - full.xy) / float(G - 1u);
    vec2 lo = vec2(1e30), hi = vec2(-1e30), nearest = vec2(0.0);
    float best = 1e30;
    { // the middle wavelength alone (flare_trace.comp traces only it in the pilot round)
        uint base = (g * K + K / 2u) * G * G;
        for (uint j = 0u; j < G; ++j)
            for (uint i = 0u; i < G; ++i) {
                FlareVertex v = vertices[base + j * G + i];
                vec2 e = full.xy + cell * vec2(float(i), float(j));
                float m = missBy(v);
                if (m <= 0.0 && vertexPasses(v)) {
                    lo = min(lo, e);
                    hi = max(hi, e);
                }
                if (m < best) {
                    best = m;
                    nearest = e;
                }
            }
    }
    vec4 box = vec4(0.0);
    if (lo.x <= hi.x) box = vec4(lo - 1.5 * cell, hi + 1.5 * cell);
    else if (best < 1e29) box = vec4(nearest - 1.5 * cell, nearest + 1.5 * cell);
    if (box.x < box.z) box = vec4(max(full.xy, box.xy), min(full.zw, box.zw));
    plans[g].box = box;
}

// Mode 1: the estimates, over the coarse grids of each ghost's pilot box.
void estimate(uint g) {
    uint G = frame.config.x, K = header.counts.z;
    vec4 pilotBox = plans[g].box;
    bool traced = pilotBox.x < pilotBox.z && pilotBox.y < pilotBox.w;
    vec2 cell = (pilotBox.zw - pilotBox.xy) / float(G - 1u);
    float entranceArea = cell.x * cell.y * frame.lightDirection.w;
    vec2 lo = vec2(1e30), hi = vec2(-1e30), sensorLo = vec2(1e30), sensorHi = vec2(-1e30);
    float energy = 0.0, peakDisplay = 0.0, peakRatio = 0.0;
    float sum = 0.0, sumSq = 0.0, count = 0.0;
    for (uint w = 0u; w < K && traced; ++w) {
        uint base = (g * K + w) * G * G;
        float peakW = 0.0;
        for (uint j = 0u; j < G; ++j)
            for (uint i = 0u; i < G; ++i) {
                FlareVertex v = vertices[base + j * G + i];
                if (vertexPasses(v)) {
                    vec2 e = pilotBox.xy + cell * vec2(float(i), float(j));
                    lo = min(lo, e);
                    hi = max(hi, e);
                    sensorLo = min(sensorLo, v.sensor.xy);
                    sensorHi = max(sensorHi, v.sensor.xy);
                }
                if (i + 1u >= G || j + 1u >= G) continue;
                FlareVertex v10 = vertices[base + j * G + i + 1u];
                FlareVertex v01 = vertices[base + (j + 1u) * G + i];
                FlareVertex v11 = vertices[base + (j + 1u) * G + i + 1u];
                if (v.sensor.w < 0.5 || v10.sensor.w < 0.5 || v01.sensor.w < 0.5 || v11.sensor.w < 0.5) continue;
                float passing = float(vertexPasses(v)) + float(vertexPasses(v10)) + float(vertexPasses(v01)) +
                                float(vertexPasses(v11));
                if (passing == 0.0) continue;
                float t = 0.25 * (v.stopB.z + v10.stopB.z + v01.stopB.z + v11.stopB.z);
                energy += entranceArea * t * passing * 0.25 / float(K);
                // Quads only partly inside still carry the local irradiance: they count for the peak, so a
                // bundle narrower than a coarse cell is not underestimated. The peak is of the irradiance over
                // at least one target pixel (a focused ghost puts its flux into one pixel, not a point).
                float a = abs(signedQuadArea(v.sensor.xy, v10.sensor.xy, v01.sensor.xy, v11.sensor.xy));
                float scale = min(entranceArea / max(a, frame.target.z), header.entrance.y);
                peakW = max(peakW, scale * t);
                sum += scale;
                sumSq += scale * scale;
                count += 1.0;
            }
        vec3 colour = abs(header.rgbWeight[w].rgb * frame.sunScale.rgb);
        peakDisplay += peakW * max(colour.r, max(colour.g, colour.b));
        peakRatio = max(peakRatio, peakW);
    }
    float mean = count > 0.0 ? sum / count : 0.0;
    float variation = count > 1.0 ? sqrt(max(0.0, sumSq / count - mean * mean)) / max(mean, 1e-30) : 0.0;

    vec4 box = frame.fullBox;
    if (frame.cull.z > 0.5 && lo.x <= hi.x) {
        box.xy = max(box.xy, lo - 1.5 * cell);
        box.zw = min(box.zw, hi + 1.5 * cell);
    }
    // The splat level: the coarsest at which the ghost still spans frame.cull.w pixels (0: level 0 for all).
    uint level = 0u;
    float spanPx = 0.0; // the ghost's size in target pixels
    if (sensorLo.x <= sensorHi.x) {
        vec2 extent = (sensorHi - sensorLo) / sqrt(frame.target.z);
        spanPx = max(extent.x, extent.y);
    }
    if (frame.cull.w > 0.0)
        while (level + 1u < FL_FLARE_SPLAT_LEVELS && spanPx / float(2u << level) >= frame.cull.w) level++;
    uint n = frame.config.y;
    if (n == 0u) {
        n = variation < 0.03 ? 8u : variation < 0.1 ? 16u : variation < 0.3 ? 32u : variation < 0.8 ? 64u : 128u;
        n = min(max(n, frame.select.w), frame.select.y);
        // No finer than the ghost's size in the pixels of its splat level needs: about two grid cells per
        // pixel across it at level 0, one on the coarser levels (the splat integrates each triangle over its
        // pixels exactly, so finer cells only cost vertices).
        if (spanPx > 0.0) {
            float need = (level > 0u ? 1.0 : 2.0) * spanPx / float(1u << level);
            uint cap = need <= 8.0 ? 8u : need <= 16.0 ? 16u : need <= 32.0 ? 32u : need <= 64.0 ? 64u : 128u;
            n = min(n, cap);
        }
    }
    plans[g].grid = uvec4(n, 0u, 0u, 0u);
    plans[g].box = box;
    plans[g].stats = vec4(energy, peakRatio, variation, peakDisplay);
    plans[g].misc = uvec4(0u, 0u, 0u, level);
}

void main() {
    uint g = globalInvocation();
    if (g >= header.counts.y) return;
    if (push.args.x == 0u) pilot(g);
    else estimate(g);
}
