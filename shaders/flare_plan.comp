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

// Mode 0 (pilot): over the coarse grid of the middle wavelength over the full entrance box, the box of the rays that pass (plus 1.5
// cells) or, when none passes, 1.5 cells around the ray that came nearest: a bundle narrower than a coarse
// cell slips between the vertices, and the second coarse pass, over this box, finds it. An empty box when
// no ray arrives at all.
void pilot(uint g) {
    uint G = frame.pilotGrid, K = header.counts.z;
    vec4 full = frame.fullBox;
    vec2 cell = (full.zw - full.xy) / float(G - 1u);
    vec2 lo = vec2(1e30), hi = vec2(-1e30), nearest = vec2(0.0);
    float best = 1e30;
    { // the middle wavelength alone (flare_trace.comp traces only it in the pilot round)
        uint base = coarseBase(g, K / 2u);
        for (uint j = 0u; j < G; ++j)
            for (uint i = 0u; i < G; ++i) {
                vec2 e = full.xy + cell * vec2(float(i), float(j));
                float m = pilotMiss(base + j * G + i);
                if (m < 0.0) {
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
    plans[g].pilotBox = box;
}

// The sun's disc as ghost g images it (FlareGhostPlan.disc): the disc of directions (radius FlareFrame.sunRadiusRad)
// mapped to the sensor by how the ghost's light moves as the light turns, in target pixels. Radially: the
// throughput-weighted centroids of the passing coarse vertices (every other one each way) at the middle
// wavelength and with the light turned away from the axis (coarseBase, turnedBase). Tangentially: turning the light by d
// about the axis's perpendicular rotates the whole image by d / sin(theta) about the axis (the lens is
// rotationally symmetric), so the centroid c moves by |c| / sin(theta) per radian, perpendicular to c; near
// the axis, as far as radially. The near-axis shift (FlareGhost.image) where a centroid is missing. Returns
// the ellipse's covariance (xx, xy, yy) and its longer half-axis; 0 for a point sun.
vec4 discEllipse(uint g) {
    float alpha = frame.sunRadiusRad;
    if (!(alpha > 0.0)) return vec4(0.0);
    uint G = frame.estimateGrid, K = header.counts.z;
    uint side = FL_FLARE_TURNED_SIDE(G);
    vec2 c[2] = vec2[2](vec2(0.0), vec2(0.0));
    float weight[2] = float[2](0.0, 0.0);
    for (uint j = 0u; j < side; ++j)
        for (uint i = 0u; i < side; ++i) {
            FlareVertex v[2] = FlareVertex[2](vertices[coarseBase(g, K / 2u) + 2u * j * G + 2u * i],
                                              vertices[turnedBase(g) + j * side + i]);
            for (uint k = 0u; k < 2u; ++k) {
                if (!vertexPasses(v[k])) continue;
                c[k] += v[k].sensor.xy * v[k].stopB.z;
                weight[k] += v[k].stopB.z;
            }
        }
    vec3 l = frame.lightDirection.xyz;
    vec3 r3 = flareRadialTurn(l);
    vec2 radialDir = length(r3.xy) > 1e-6 ? normalize(r3.xy) : vec2(1.0, 0.0);
    vec2 jr = ghosts[g].image.x * radialDir; // sensor mm per radian, radially
    vec2 jt = ghosts[g].image.x * vec2(-radialDir.y, radialDir.x);
    if (weight[0] > 0.0 && weight[1] > 0.0) {
        vec2 c0 = c[0] / weight[0];
        jr = (c[1] / weight[1] - c0) / flareTurnAngle();
        float sinTheta = length(l.xy);
        jt = sinTheta > 2.0 * flareTurnAngle() ? vec2(-c0.y, c0.x) / sinTheta : vec2(-jr.y, jr.x);
    }
    mat2 toPx = mat2(frame.ndcPerSensorMm.x * 0.5 * frame.targetPx.x, 0.0, 0.0, frame.ndcPerSensorMm.y * 0.5 * frame.targetPx.y);
    mat2 p = toPx * mat2(jr, jt) * alpha;
    mat2 cov = p * transpose(p);
    vec4 e = vec4(cov[0][0], cov[0][1], cov[1][1], flareEllipseHalfAxes(cov[0][0], cov[0][1], cov[1][1]).x);
    return any(isinf(e)) || any(isnan(e)) ? vec4(0.0) : e;
}

// Grids by need at the cuts (FlareFrame.cutLossBudget). The splat interpolates the relative radius and the
// stop's SDF linearly across each triangle and cuts where they reach the edge, and it drops a triangle one of
// whose corners' rays missed a surface or met total internal reflection. Both lose light where the grid is
// coarse beside how the edges curve: on a fisheye's front group a ghost lost a quarter of its energy on a
// 16 x 16 grid. From the middle wavelength's estimating grid, over each pair of neighbouring vertices of which
// one passes and the other does not, this predicts the area those cuts misplace, in cells of that grid and
// weighted by the passing vertex's throughput: x, where both rays arrive, the linear interpolation's error at
// the pair's midpoint (a quarter of the cut value's second difference, over 8) over the value's step, the
// distance the edge moves, which falls with the square of the cell; y, where one ray is dead, a cell's band
// (its triangles dropped). That band narrows with the cell and its light fades toward the edge (a ray near
// total internal reflection is hardly transmitted): on the fisheye's ghost the loss fell 6 to 16 times a
// halving, so it is taken to fall with the square of the cell too. z: the passing vertices' throughput, the
// ghost's area in those cells. Each edge is crossed by rows and columns alike, so the sums count it twice.
vec3 cutMisplaced(uint base, uint G) {
    vec3 sums = vec3(0.0);
    for (uint j = 0u; j < G; ++j)
        for (uint i = 0u; i < G; ++i) {
            FlareVertex v = vertices[base + j * G + i];
            bool pv = vertexPasses(v);
            if (pv) sums.z += v.stopB.z;
            for (uint dir = 0u; dir < 2u; ++dir) {
                uvec2 step = dir == 0u ? uvec2(1u, 0u) : uvec2(0u, 1u);
                uvec2 q = uvec2(i, j) + step;
                if (q.x >= G || q.y >= G) continue;
                FlareVertex u = vertices[base + q.y * G + q.x];
                bool pu = vertexPasses(u);
                if (pv == pu) continue;
                float t = pv ? v.stopB.z : u.stopB.z;
                if (v.sensor.w < 0.5 || u.sensor.w < 0.5) {
                    sums.y += t;
                    continue;
                }
                // The neighbours beyond the pair on its line, where their rays arrive: the second difference.
                bool hasBefore = i >= step.x && j >= step.y, hasAfter = q.x + step.x < G && q.y + step.y < G;
                FlareVertex before = v, after = u;
                if (hasBefore) before = vertices[base + (j - step.y) * G + (i - step.x)];
                if (hasAfter) after = vertices[base + (q.y + step.y) * G + (q.x + step.x)];
                hasBefore = hasBefore && before.sensor.w > 0.5;
                hasAfter = hasAfter && after.sensor.w > 0.5;
                if (!hasBefore && !hasAfter) continue;
                // Both cut values (the splat interpolates each on its own): the one whose edge lies between.
                for (uint k = 0u; k < 2u; ++k) {
                    float c0 = k == 0u ? before.sensor.z - 1.0 : before.stopB.w;
                    float c1 = k == 0u ? v.sensor.z - 1.0 : v.stopB.w;
                    float c2 = k == 0u ? u.sensor.z - 1.0 : u.stopB.w;
                    float c3 = k == 0u ? after.sensor.z - 1.0 : after.stopB.w;
                    if ((c1 < 0.0) == (c2 < 0.0)) continue;
                    float d2 = hasBefore && hasAfter ? 0.5 * (c0 - c1 - c2 + c3) : hasBefore ? c0 - 2.0 * c1 + c2 : c1 - 2.0 * c2 + c3;
                    float stepValue = abs(c2 - c1);
                    if (stepValue > 0.0) sums.x += t * min(abs(d2) / (8.0 * stepValue), 0.5);
                }
            }
        }
    return sums;
}

// Mode 1: the estimates, over the coarse grids of each ghost's pilot box.
void estimate(uint g) {
    uint G = frame.estimateGrid, K = header.counts.z;
    vec4 pilotBox = plans[g].box;
    bool traced = pilotBox.x < pilotBox.z && pilotBox.y < pilotBox.w;
    vec2 cell = (pilotBox.zw - pilotBox.xy) / float(G - 1u);
    float entranceArea = cell.x * cell.y * frame.lightDirection.w;
    vec2 lo = vec2(1e30), hi = vec2(-1e30), sensorLo = vec2(1e30), sensorHi = vec2(-1e30);
    float energy = 0.0, peakDisplay = 0.0, peakRatio = 0.0;
    float sum = 0.0, sumSq = 0.0, count = 0.0;
    vec4 disc = traced ? discEllipse(g) : vec4(0.0);
    // The ellipse's area on the sensor (mm^2), at least a target pixel.
    float discAreaMm2 = max(3.14159265 * sqrt(max(0.0, disc.x * disc.z - disc.y * disc.y)), 1.0) * frame.pixelAreaMm2;
    // Dispersion: how far a ray's landing moves between each wavelength and the middle one, over the rays that
    // pass at both (FlareGhostPlan.paths); measured only where some ray passes at both for every wavelength.
    float spreadMm = 0.0;
    bool spreadKnown = true;
    // And how far the quads' corners move between the wavelengths over the quads' own size on the sensor (the
    // throughput-weighted mean): a thin or focused ghost (a crescent, a caustic) changes its shape with a move
    // far below a pixel, which the wavelengths side by side widen and one path would not.
    float cellMoves = 0.0, cellWeight = 0.0;
    // A bundle that folds (a caustic) stays off one path: where and how sharply it focuses changes with the
    // wavelength, and the wavelengths' caustics side by side soften its peak as one path would not.
    bool positiveQuads = false, negativeQuads = false;
    uint middle = coarseBase(g, K / 2u);
    vec2 passCentroid = vec2(0.0);
    float passWeight = 0.0;
    // The vertices that pass, per wavelength: where the wavelengths are cut apart at the apertures (one passes
    // where another is vignetted), one path would give every wavelength the middle one's area.
    float passing[FL_FLARE_MAX_WAVELENGTHS];
    for (uint w = 0u; w < uint(FL_FLARE_MAX_WAVELENGTHS); ++w) passing[w] = 0.0;
    for (uint w = 0u; w < K && traced; ++w) {
        uint base = coarseBase(g, w);
        float peakW = 0.0, energyW = 0.0, passW = 0.0;
        bool bothPass = false;
        for (uint j = 0u; j < G; ++j)
            for (uint i = 0u; i < G; ++i) {
                FlareVertex v = vertices[base + j * G + i];
                if (vertexPasses(v)) {
                    passW += 1.0;
                    vec2 e = pilotBox.xy + cell * vec2(float(i), float(j));
                    lo = min(lo, e);
                    hi = max(hi, e);
                    if (w == K / 2u) { // the passing rays' centroid (the box's move with the sun, below)
                        passCentroid += e * v.stopB.z;
                        passWeight += v.stopB.z;
                    }
                    sensorLo = min(sensorLo, v.sensor.xy);
                    sensorHi = max(sensorHi, v.sensor.xy);
                    FlareVertex m = vertices[middle + j * G + i];
                    if (vertexPasses(m)) {
                        spreadMm = max(spreadMm, length(v.sensor.xy - m.sensor.xy));
                        bothPass = true;
                    }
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
                energyW += entranceArea * t * passing * 0.25;
                // Quads only partly inside still carry the local irradiance: they count for the peak, so a
                // bundle narrower than a coarse cell is not underestimated. The peak is of the irradiance over
                // at least one target pixel (a focused ghost puts its flux into one pixel, not a point).
                float signedA = signedQuadArea(v.sensor.xy, v10.sensor.xy, v01.sensor.xy, v11.sensor.xy);
                float a = abs(signedA);
                if (w == K / 2u) { // the bundle folds where its quads take both orientations
                    if (signedA > 0.0) positiveQuads = true;
                    if (signedA < 0.0) negativeQuads = true;
                }
                float scale = min(entranceArea / max(a, frame.pixelAreaMm2), header.entrance.y);
                peakW = max(peakW, scale * t);
                if (w != K / 2u) { // how far the quad's corners move from the middle wavelength's, over its size
                    uint m = middle + j * G + i;
                    FlareVertex m00 = vertices[m], m10 = vertices[m + 1u], m01 = vertices[m + G], m11 = vertices[m + G + 1u];
                    if (m00.sensor.w > 0.5 && m10.sensor.w > 0.5 && m01.sensor.w > 0.5 && m11.sensor.w > 0.5) {
                        float am = abs(signedQuadArea(m00.sensor.xy, m10.sensor.xy, m01.sensor.xy, m11.sensor.xy));
                        float moved = 0.25 * (length(v.sensor.xy - m00.sensor.xy) + length(v10.sensor.xy - m10.sensor.xy) +
                                              length(v01.sensor.xy - m01.sensor.xy) + length(v11.sensor.xy - m11.sensor.xy));
                        float weight = t * passing;
                        cellMoves += weight * min(moved / max(sqrt(am), 1e-9), 1e3);
                        cellWeight += weight;
                    }
                }
                sum += scale;
                sumSq += scale * scale;
                count += 1.0;
            }
        energy += energyW / float(K);
        spreadKnown = spreadKnown && bothPass;
        passing[w] = passW; // K <= FL_FLARE_MAX_WAVELENGTHS (checked on the host)
        // Blurred by the disc, no pixel holds more than the ghost's energy over the disc's area: the point
        // image's peak bounded by that (still an upper bound, so the culling keeps its promise).
        if (disc.w > 0.0) peakW = min(peakW, energyW / discAreaMm2);
        vec3 colour = abs(header.rgbWeight[w].rgb * frame.sunScale.rgb);
        peakDisplay += peakW * max(colour.r, max(colour.g, colour.b));
        peakRatio = max(peakRatio, peakW);
    }
    float mean = count > 0.0 ? sum / count : 0.0;
    float variation = count > 1.0 ? sqrt(max(0.0, sumSq / count - mean * mean)) / max(mean, 1e-30) : 0.0;

    float spanPx = 0.0; // the ghost's size in target pixels
    if (sensorLo.x <= sensorHi.x) {
        vec2 extent = (sensorHi - sensorLo) / sqrt(frame.pixelAreaMm2);
        spanPx = max(extent.x, extent.y);
    }
    // The ellipse's half-axes (target pixels); below FL_FLARE_DISC_MIN_PX the disc is a point.
    vec2 axes = flareEllipseHalfAxes(disc.x, disc.y, disc.z);
    bool hasDisc = axes.x >= FL_FLARE_DISC_MIN_PX;
    float discPx = hasDisc ? axes.x : 0.0;
    float discMm = discPx * sqrt(frame.pixelAreaMm2);
    // The disc splatted whole per triangle where it is as large as half the ghost (its shape then hardly shows);
    // else the cut edges take the disc's profile, which reaches discMm beyond the edges on the sensor.
    bool discWhole = hasDisc && discPx >= FL_FLARE_DISC_WHOLE_SPAN * spanPx;
    vec4 box = frame.fullBox;
    if (frame.boxFromCoarse != 0u && lo.x <= hi.x) {
        // 1.5 cells of the pilot's grid over this box (the margin the plan had when both rounds used it), at
        // least 1.1 cells of this coarser one: the bundle's edge lies within a cell of its last passing vertex.
        vec2 margin = max(1.1 * cell, 1.5 * (pilotBox.zw - pilotBox.xy) / float(frame.pilotGrid - 1u));
        if (hasDisc && !discWhole) {
            // Rays out to the disc's reach beyond the edges: the sensor margin back in entrance units (the
            // larger of the two axes' scales, with a quarter more), at most half the box again on each side.
            vec2 entranceExtent = hi - lo, sensorExtent = max(sensorHi - sensorLo, vec2(1e-6));
            float perMm = max(entranceExtent.x / sensorExtent.x, entranceExtent.y / sensorExtent.y);
            margin += min(vec2(1.25 * discMm * perMm), 0.5 * entranceExtent);
        }
        box.xy = max(box.xy, lo - margin);
        box.zw = min(box.zw, hi + margin);
    }
    // The splat level: the coarsest at which the ghost, blurred by the disc, still spans frame.levelSpanPx pixels
    // (0: level 0 for all).
    uint level = 0u;
    float blurredSpanPx = spanPx + 2.0 * discPx;
    if (frame.levelSpanPx > 0.0)
        while (level + 1u < FL_FLARE_SPLAT_LEVELS && blurredSpanPx / float(2u << level) >= frame.levelSpanPx) level++;
    uint n = frame.fixedGrid;
    if (n == 0u) {
        n = variation < 0.03 ? 8u : variation < 0.1 ? 16u : variation < 0.3 ? 32u : variation < 0.8 ? 64u : 128u;
        n = min(max(n, frame.minAdaptiveGrid), frame.maxAdaptiveGrid);
        // No finer than the ghost's size in the pixels of its splat level needs: about two grid cells per
        // pixel across it at level 0, one on the coarser levels (the splat integrates each triangle over its
        // pixels exactly, so finer cells only cost vertices).
        if (spanPx > 0.0 && !discWhole) {
            // Cells need not be finer than half the ellipse's shorter half-axis either: it blurs finer detail away.
            float levelPx = float(1u << level), shorter = hasDisc ? axes.y : 0.0;
            float need = spanPx / levelPx / max(level > 0u ? 1.0 : 0.5, 0.5 * shorter / levelPx);
            uint cap = need <= 8.0 ? 8u : need <= 16.0 ? 16u : need <= 32.0 ? 32u : need <= 64.0 ? 64u : 128u;
            n = min(n, cap);
        }
    }
    // Where the disc hides the ghost's shape a 16 x 16 grid carries its energy (also under a fixed grid: each
    // triangle then lands as a whole disc, and more of them would only cost time).
    if (discWhole) n = min(n, 16u);
    // What the cuts would misplace on this grid (cutMisplaced): (x + y) s^2 / 2z with s the fine cell over the
    // estimating one. The allocation, which knows the flare's energy, raises the grid by it (flare_alloc.comp).
    float cutLoss = 0.0;
    if (frame.fixedGrid == 0u && frame.cutLossBudget > 0.0 && traced) {
        vec3 m = cutMisplaced(middle, G);
        float s = float(G - 1u) / float(max(n, 2u) - 1u);
        if (m.z > 0.0) cutLoss = 0.5 * (m.x + m.y) * s * s / m.z;
    }
    // One path for all the wavelengths where the dispersion moves no landing by more than frame.sharedPathPx
    // pixels of the ghost's level: the middle wavelength's grid, carrying every wavelength's throughput.
    float spreadPx = spreadMm / sqrt(frame.pixelAreaMm2) / float(1u << level);
    float cellSpread = cellWeight > 0.0 ? cellMoves / cellWeight : 1e30;
    // The largest difference of a wavelength's passing area from the middle one's, over the middle one's; a
    // difference of two vertices is the grid's rounding along the edge, not vignetting.
    float areaSpread = 0.0;
    for (uint w = 0u; w < K && traced; ++w) {
        float d = abs(passing[w] - passing[K / 2u]);
        if (d > 2.0) areaSpread = max(areaSpread, d / max(passing[K / 2u], 1.0));
    }
    bool onePath = K > 1u && traced && spreadKnown && frame.sharedPathPx > 0.0 && spreadPx <= frame.sharedPathPx &&
                   cellSpread <= frame.sharedPathCells && areaSpread <= frame.sharedPathArea &&
                   (frame.sharedPathFolds != 0u || !(positiveQuads && negativeQuads));
    // How the fine box moves with the sun (FlareFrame.shiftPlanBoxes). The lens is rotationally symmetric, so
    // the ghost's passing rays lie symmetrically about the light's azimuth and their centroid on the entrance
    // plane is a * t / |t| (t the light's tangent, a function of |t| alone): turning the light about the axis
    // turns the centroid with it, and moving it away from the axis moves a by da / d|t|, measured here between
    // the last two plans. The centroid is the throughput-weighted one of the middle wavelength's passing rays
    // (it moves smoothly where the box's edges move by whole cells of this grid; summed in the loop above).
    // Near the axis (|t| below 1e-4) the azimuth is unknown and nothing moves; where |t| did not change, the
    // last plan's rate stays.
    float r1 = length(frame.planTan.xy), r0 = length(frame.planTan.zw);
    bool hasPassCentroid = passWeight > 0.0 && r1 > 1e-4;
    float a1 = hasPassCentroid ? dot(passCentroid / passWeight, frame.planTan.xy / r1) : 0.0;
    bool before = frame.previousPlan != 0u && plans[g].paths.y != 0u;
    float rate = 0.0;
    if (before && hasPassCentroid) {
        rate = abs(r1 - r0) > 1e-5 ? (a1 - plans[g].extent.z) / (r1 - r0) : plans[g].extent.y;
        rate = isnan(rate) || isinf(rate) ? 0.0 : clamp(rate, -1e4, 1e4);
    }
    plans[g].paths = uvec4(onePath ? 1u : K, hasPassCentroid ? 1u : 0u, 0u, 0u);
    plans[g].dispersion = vec4(spreadPx, min(cellSpread, 1e3), cutLoss, float(n));
    plans[g].grid = uvec4(n, 0u, 0u, 0u);
    plans[g].box = box;
    plans[g].stats = vec4(energy, peakRatio, variation, peakDisplay);
    plans[g].misc = uvec4(0u, discWhole ? 1u : 0u, 0u, level);
    plans[g].disc = hasDisc ? vec4(disc.xyz, spanPx) : vec4(0.0);
    plans[g].extent = vec4(spanPx, rate, a1, 0.0);
}

void main() {
    uint g = globalInvocation();
    if (g >= header.counts.y) return;
    if (push.args.x == 0u) pilot(g);
    else if (push.args.x == 3u) plans[g].box = plans[g].pilotBox; // the last pilot's box (FlareConfig::pilotReuseDeg)
    else estimate(g);
}
