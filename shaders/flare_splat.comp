#version 460
// Splat pass: the ghosts' beauty image without the rasteriser. One invocation per fine-grid vertex, which
// owns the two triangles of its quad (the area pass's split); each triangle lands exactly in the pixels it
// overlaps: row by row over the rows it spans, the columns its edges reach in that row, each pixel's share
// flux x (triangle area inside the pixel / triangle area) (flare_coverage.h: whole pixels inside take the
// fast path, the others the closed-form clip), times the cuts at the centroid of that part. The cuts are
// classified per triangle first: a triangle wholly inside the clear apertures and the stop needs no cut per
// pixel, one wholly outside lands nowhere. A triangle far below a pixel gives its flux to its centroid's pixel.
// A ghost whose grid cells span FlareFrame.centreCellPx pixels or more and whose bundle does not fold samples
// pixel centres instead of clipping: each pixel whose centre a triangle holds takes the triangle's irradiance
// there over one pixel (nearly every pixel these few-pixel triangles touch is an edge pixel, which the exact
// clip made the splat's main cost).
// The sums are fixed point, one scalar plane per wavelength (FL_FLARE_SPLAT_* in flare_shared.h): 32-bit
// atomics only, so any Vulkan 1.3 device runs it, and the image is the same bit for bit whatever order the
// invocations ran in. flare_resolve.frag weights the planes into colour and adds them to the target.
#extension GL_GOOGLE_include_directive : require
#include "flare_common.h"
#include "flare_coverage.h"

layout(local_size_x = FL_FLARE_GROUP) in;

uint gLevel;   // the ghost's splat level (FL_FLARE_SPLAT_LEVELS): pixels 2^level target pixels wide
ivec2 gSize;   // that level's size in its pixels
uint gPlane;   // first word of this invocation's first wavelength plane at that level
// The wavelength planes the item lands in: its own, or all K for a ghost on one path (FlareGhostPlan.paths),
// each taking the middle wavelength's light times the triangle's throughput ratio of that wavelength (its
// corners' spectral throughputs summed over their middle-wavelength ones: the colour is constant across a
// triangle, as it varies across the ghost).
bool gOnePath;
uint gPlaneWords;
float gRatio[FL_FLARE_MAX_WAVELENGTHS];
bool gThrice;  // the ghost crosses the stop three times (else the three stop coordinates are one)
bool gCentre;  // the item's triangles sample pixel centres (else each is clipped to its pixels exactly)
// The sun's disc as the ghost images it, in pixels of its level (FlareGhostPlan.disc): the ellipse's covariance
// (with a quarter pixel added in quadrature, so a flat one still has an inverse), its inverse, its half-axes.
bool gDisc;       // false: a point sun
bool gDiscWhole;  // every triangle lands as the ellipse (FlareGhostPlan.misc.y)
// The triangles on the ghost's edges land as the ellipse: its edge ramp would span more than
// FL_FLARE_DISC_WIDE_RAMP stop radii, and the values beyond the edge would be extrapolated that far.
bool gDiscWide;
mat2 gDiscCov, gDiscInv;
float gDiscLonger, gDiscShorter;
float gStopPerPx; // stop radii per pixel of the level across the ghost (its stop image's scale; 0: unknown)

vec2 toPixels(vec2 sensorMm) {
    return (sensorMm * frame.ndcPerSensorMm * 0.5 + 0.5) * frame.targetPx / float(1u << gLevel);
}

// Adds g (>= 0) to a pixel of each of the item's planes: lo word its fraction * 2^32, hi word its whole part
// plus the lo word's carry.
void deposit(ivec2 px, float g) {
    uint word = gPlane + (uint(px.y) * uint(gSize.x) + uint(px.x)) * FL_FLARE_SPLAT_WORDS;
    for (uint k = 0u; k < kWavelengths; ++k, word += gPlaneWords) { // unrolled: kWavelengths is a constant
        if (k > 0u && !gOnePath) break;
        float s = g * (gOnePath ? gRatio[k] : 1.0) * FL_FLARE_SPLAT_SCALE;
        if (!(s > 0.0) || isinf(s)) continue;
        float whole = floor(s);
        uint lo = uint(min((s - whole) * 4294967296.0, 4294967040.0));
        uint hiAdd = uint(min(whole, 4294967040.0));
        uint old = atomicAdd(splat[word], lo);
        if (old + lo < old) hiAdd += 1u; // the lo word wrapped
        if (hiAdd != 0u) atomicAdd(splat[word + 1u], hiAdd);
    }
}

// The weight of the pixel centred d pixels from the ellipse's centre: 1 inside, 0 beyond, ramping over 2 soft
// pixels across its edge (its radius along d, R = |d| / rho, against |d|).
float discWeight(vec2 d, float soft) {
    float rho = sqrt(max(0.0, dot(d, gDiscInv * d)));
    float len = length(d);
    if (rho <= 0.0) return 1.0;
    return clamp(((1.0 - rho) * (len / rho) + soft) / (2.0 * soft), 0.0, 1.0);
}

// Adds flux spread over the ellipse centred at c, its edge ramping over 2 soft pixels: the triangle's light as
// the sun's disc images it when the triangle is small beside the ellipse. The weights are normalised over the
// whole ellipse, so light falling beyond the target is lost as it is on the sensor.
void depositDisc(vec2 c, float flux, float soft) {
    vec2 reach = sqrt(vec2(gDiscCov[0][0], gDiscCov[1][1])) + soft;
    ivec2 a = ivec2(floor(c - reach)), b = ivec2(floor(c + reach));
    float total = 0.0;
    for (int y = a.y; y <= b.y; ++y)
        for (int x = a.x; x <= b.x; ++x) total += discWeight(vec2(x, y) + 0.5 - c, soft);
    if (!(total > 0.0)) return;
    float perWeight = flux / total;
    ivec2 lo = max(a, ivec2(0)), hi = min(b, gSize - 1);
    for (int y = lo.y; y <= hi.y; ++y)
        for (int x = lo.x; x <= hi.x; ++x) {
            float w = discWeight(vec2(x, y) + 0.5 - c, soft);
            if (w > 0.0) deposit(ivec2(x, y), perWeight * w);
        }
}

// The cuts of the triangle path: the pixel ramp, or with the sun's disc (disc > 0, half-width in value units)
// its edge profile.
float lensCut(float rel, float ramp, float disc) {
    return kSunDisc && disc > 0.0 ? flareDiscEdge((1.0 - rel) / disc) : flareLensCut(rel, ramp);
}
float stopCut(float sdf, float ramp, float disc) {
    return kSunDisc && disc > 0.0 ? flareDiscEdge(-sdf / disc) : flareStopCut(sdf, ramp);
}

// A pixel's weight at barycentric coordinates l of its triangle: the throughput there times the cuts the
// triangle's classification left to take per pixel (lensWhole, stopWhole: wholly inside, no cut), both pixel
// walks of splatTriangle alike.
float weightAt(vec3 l, vec3 thrCorner, vec3 relCorner, vec4 stop[3], vec2 stopC[3], bool lensWhole, bool stopWhole,
               float wr, float ws, float discR, float discS) {
    float w = dot(l, thrCorner);
    if (!lensWhole) w *= lensCut(dot(l, relCorner), wr, discR);
    if (!stopWhole) {
        vec4 s = l.x * stop[0] + l.y * stop[1] + l.z * stop[2];
        vec2 sc = l.x * stopC[0] + l.y * stopC[1] + l.z * stopC[2];
        w *= stopCut(flareStopSdf(apertureSdf, s, sc, gThrice), ws, discS);
    }
    return w;
}

// A triangle landing at its centroid, its flux cut there: as the sun's disc (spread: the ellipse around the
// centroid) for a triangle small beside the disc or on an edge of a ghost whose edges land as the disc, else as
// a point (its whole flux to the centroid's pixel, the softest ramps: spanR = spanS = 0). discR, discS > 0: the
// cuts take the disc's edge profile of those half-widths, as the triangles of the ghost's edges around it do
// (FL_FLARE_DISC_WIDE_RAMP); else ramps as wide as the values change across the triangle (about the share of it
// inside). One call site in splatTriangle: llvmpipe runs every inlined copy of it (its aperture lookups, the
// ellipse's loops) over all lanes, taken or not.
void splatAtCentroid(vec2 p[3], vec4 stop[3], vec2 stopC[3], vec3 relCorner, vec3 thrCorner, vec3 sdfCorner, float a2,
                     float areaPx, float longest2, float flux, float discR, float discS, bool spread) {
    float edgePx = sqrt(longest2);
    vec2 c = (p[0] + p[1] + p[2]) / 3.0;
    vec4 s = (stop[0] + stop[1] + stop[2]) / 3.0;
    vec2 sc = (stopC[0] + stopC[1] + stopC[2]) / 3.0;
    float spanR = 0.0, spanS = 0.0;
    if (spread && areaPx >= kFlareTinyAreaPx) {
        spanR = length(flareGradient(p[0], p[1], p[2], a2, relCorner)) * edgePx;
        spanS = length(flareGradient(p[0], p[1], p[2], a2, sdfCorner)) * edgePx;
    }
    float softR = frame.reldistSoftness, softS = frame.apertureSoftness;
    float rel = (relCorner.x + relCorner.y + relCorner.z) / 3.0;
    float sdf = flareStopSdf(apertureSdf, s, sc, gThrice);
    float w = (thrCorner.x + thrCorner.y + thrCorner.z) / 3.0 *
              (discR > 0.0 ? flareDiscEdge((1.0 - rel) / discR) : flareLensCut(rel, max(softR, spanR))) *
              (discS > 0.0 ? flareDiscEdge(-sdf / discS) : flareStopCut(sdf, max(softS, spanS)));
    if (!(w > 0.0)) return;
    if (kSunDisc && spread) {
        depositDisc(c, flux * w, max(0.5, 0.5 * edgePx));
        return;
    }
    ivec2 px = ivec2(floor(c));
    if (any(lessThan(px, ivec2(0))) || any(greaterThanEqual(px, gSize))) return;
    deposit(px, flux * w);
}

void splatTriangle(uint ids[3], float flux) {
    vec2 p[3], stopC[3];   // target pixels; third stop crossing
    vec4 stop[3];          // first and second stop crossings
    vec3 relCorner, thrCorner, sdfCorner; // max relative radius, throughput, worst aperture SDF
    for (int k = 0; k < 3; ++k) {
        FlareVertex fv = vertices[ids[k]];
        p[k] = toPixels(fv.sensor.xy);
        stop[k] = fv.stopA;
        stopC[k] = fv.stopB.xy;
        relCorner[k] = fv.sensor.z;
        thrCorner[k] = fv.stopB.z;
        sdfCorner[k] = fv.stopB.w;
    }
    ivec2 size = gSize;
    vec2 lo = min(p[0], min(p[1], p[2])), hi = max(p[0], max(p[1], p[2]));
    float pad = kSunDisc && gDisc ? gDiscLonger + max(hi.x - lo.x, hi.y - lo.y) : 0.0; // the disc's reach
    if (hi.x + pad < 0.0 || hi.y + pad < 0.0 || lo.x - pad >= float(size.x) || lo.y - pad >= float(size.y)) return; // off the target
    if (gOnePath) { // each wavelength's throughput over the middle one's, over the triangle's corners
        float middle = thrCorner.x + thrCorner.y + thrCorner.z;
        for (uint k = 0u; k < kWavelengths; ++k) {
            float sum = spectral[ids[0] * kWavelengths + k] + spectral[ids[1] * kWavelengths + k] +
                        spectral[ids[2] * kWavelengths + k];
            gRatio[k] = middle > 0.0 ? sum / middle : 0.0;
        }
    }
    float a2 = flareCross2(p[1] - p[0], p[2] - p[0]);
    float areaPx = 0.5 * abs(a2);
    vec2 e0 = p[1] - p[0], e1 = p[2] - p[1], e2 = p[0] - p[2];
    float longest2 = max(dot(e0, e0), max(dot(e1, e1), dot(e2, e2)));
    float softR = frame.reldistSoftness, softS = frame.apertureSoftness;
    // How the triangle lands: walking its pixels, or at its centroid (as the disc or as a point) with the cuts'
    // half-widths centreR, centreS (splatAtCentroid, called once below).
    bool atCentroid = false, spread = false;
    float centreR = 0.0, centreS = 0.0;
    if (kSunDisc && gDiscWhole) {
        atCentroid = spread = true;
    } else if (kSunDisc && gDisc && areaPx < kFlareTinyAreaPx) { // a point, its gradients all rounding: the disc's stop profile
        atCentroid = spread = true;
        centreS = gDiscWide ? 0.0 : gDiscLonger * gStopPerPx;
    } else if (!(kSunDisc && gDisc) && (longest2 < kFlarePointEdgePx * kFlarePointEdgePx || areaPx < kFlareTinyAreaPx)) {
        atCentroid = true; // a point: its whole flux, cut at its centroid with the softest ramps, to the centroid's pixel
    }
    // Else the cuts over the triangle, and whether it lands at its centroid after all.
    float wr = 0.0, ws = 0.0, discR = 0.0, discS = 0.0;
    bool lensWhole = true, stopWhole = true;
    if (!atCentroid) {
        vec2 gradR = flareGradient(p[0], p[1], p[2], a2, relCorner), gradS = flareGradient(p[0], p[1], p[2], a2, sdfCorner);
        wr = flareRampWidth(softR, gradR);
        ws = flareRampWidth(softS, gradS);
        // With the sun's disc, on a ghost whose edges take the disc's profile (not gDiscWide), the cut edges ramp
        // over half-widths (value units) of the ellipse along the values' gradients (its support, sqrt(n . C n)
        // times the gradient), at least half the pixel ramp. The stop's is scaled by the ghost's stop image as a
        // whole, not the triangle's own gradient: a ramp as wide in stop radii on both sides of the edge moves as
        // much light out as in, where a bundle compressed beyond the edge would take in more. The relative
        // radius's is capped at FL_FLARE_DISC_WIDE_RAMP.
        if (kSunDisc && gDisc && !gDiscWide) {
            float g = length(gradR);
            vec2 n = g > 0.0 ? gradR / g : vec2(1.0, 0.0);
            discR = min(max(sqrt(max(0.0, dot(n, gDiscCov * n))) * g, 0.5 * wr), FL_FLARE_DISC_WIDE_RAMP);
            g = length(gradS);
            n = g > 0.0 ? gradS / g : vec2(1.0, 0.0);
            discS = max(sqrt(max(0.0, dot(n, gDiscCov * n))) * gStopPerPx, 0.5 * ws);
        }
        // The cuts over the whole triangle. The relative radius is interpolated linearly: its corners bound it.
        // The stop SDF (1-Lipschitz in stop coordinates, which are linear over the triangle) is within the
        // triangle's widest stop-coordinate extent of its worst corner value.
        float relLo = min(relCorner.x, min(relCorner.y, relCorner.z));
        float relHi = max(relCorner.x, max(relCorner.y, relCorner.z));
        if (lensCut(relLo, wr, discR) <= 0.0) return;
        lensWhole = lensCut(relHi, wr, discR) >= 1.0;
        float sdfLo = 1e30, sdfHi = -1e30, reach = 0.0;
        for (int k = 0; k < 3; ++k) {
            float v = sdfCorner[k]; // the tracer's flareStopSdf at the corner (FlareVertex.stopB.w)
            sdfLo = min(sdfLo, v);
            sdfHi = max(sdfHi, v);
            vec4 ds = stop[(k + 1) % 3] - stop[k];
            vec2 dc = stopC[(k + 1) % 3] - stopC[k];
            reach = max(reach, max(length(ds.xy), gThrice ? max(length(ds.zw), length(dc)) : 0.0));
        }
        // One texel of bilinear filtering on top of the Lipschitz bound (the texture is not exactly the SDF).
        reach += 2.0 * FL_FLARE_APERTURE_DOMAIN / float(textureSize(apertureSdf, 0).x);
        if (stopCut(sdfLo - reach, ws, discS) <= 0.0) return;
        stopWhole = stopCut(sdfHi + reach, ws, discS) >= 1.0;
        bool cutFree = lensWhole && stopWhole;
        // Small triangles land as the disc (their flux cut as their neighbours' on an edge), and so do those on
        // the edges of a ghost whose edge ramps would be too wide (gDiscWide).
        if (kSunDisc && gDisc && (longest2 < pow(FL_FLARE_DISC_SMALL_EDGE * gDiscShorter, 2.0) || (gDiscWide && !cutFree))) {
            atCentroid = spread = true;
            centreR = cutFree ? 0.0 : discR;
            centreS = cutFree ? 0.0 : discS;
        }
    }
    if (atCentroid) {
        splatAtCentroid(p, stop, stopC, relCorner, thrCorner, sdfCorner, a2, areaPx, longest2, flux, centreR, centreS, spread);
        return;
    }
    float perPx = flux / areaPx;
    if (gCentre) {
        // Centre sampling: each pixel whose centre lies inside the triangle takes the triangle's irradiance there
        // (times one pixel). The rule is half-open in x and y and each edge is evaluated from its lower end, so
        // the two triangles sharing an edge compute the same crossing and every centre is counted once.
        int y0 = max(int(ceil(lo.y - 0.5)), 0), y1 = min(int(ceil(hi.y - 0.5)) - 1, size.y - 1);
        for (int y = y0; y <= y1; ++y) {
            float yc = float(y) + 0.5;
            float xl = 1e30, xr = -1e30;
            for (int k = 0; k < 3; ++k) {
                vec2 a = p[k], b = p[(k + 1) % 3];
                bool up = a.y < b.y || (a.y == b.y && a.x < b.x);
                vec2 u = up ? a : b, t = up ? b : a;
                if (!(u.y <= yc && yc < t.y)) continue;
                float x = u.x + (yc - u.y) * ((t.x - u.x) / (t.y - u.y));
                xl = min(xl, x);
                xr = max(xr, x);
            }
            int x0 = max(int(ceil(xl - 0.5)), 0), x1 = min(int(ceil(xr - 0.5)) - 1, size.x - 1);
            for (int x = x0; x <= x1; ++x) {
                vec2 q = vec2(float(x), yc) + vec2(0.5, 0.0);
                vec3 l = vec3(flareCross2(p[1] - q, p[2] - q), flareCross2(p[2] - q, p[0] - q),
                              flareCross2(p[0] - q, p[1] - q)) / a2;
                float w = weightAt(l, thrCorner, relCorner, stop, stopC, lensWhole, stopWhole, wr, ws, discR, discS);
                if (w > 0.0) deposit(ivec2(x, y), perPx * w);
            }
        }
        return;
    }
    int y0 = max(int(floor(lo.y)), 0), y1 = min(int(floor(hi.y)), size.y - 1);
    for (int y = y0; y <= y1; ++y) {
        // The columns the triangle reaches within the row [y, y + 1]: its edges clipped to the row.
        float bandLo = float(y), bandHi = float(y + 1);
        float xl = 1e30, xr = -1e30;
        for (int k = 0; k < 3; ++k) {
            vec2 a = p[k], b = p[(k + 1) % 3];
            float t0 = 0.0, t1 = 1.0;
            if (a.y == b.y) {
                if (a.y < bandLo || a.y > bandHi) continue;
            } else {
                float ta = (bandLo - a.y) / (b.y - a.y), tb = (bandHi - a.y) / (b.y - a.y);
                t0 = max(0.0, min(ta, tb));
                t1 = min(1.0, max(ta, tb));
                if (t0 > t1) continue;
            }
            float xa = mix(a.x, b.x, t0), xb = mix(a.x, b.x, t1);
            xl = min(xl, min(xa, xb));
            xr = max(xr, max(xa, xb));
        }
        if (xl > xr) continue;
        int x0 = max(int(floor(xl)), 0), x1 = min(int(floor(xr)), size.x - 1);
        for (int x = x0; x <= x1; ++x) {
            vec2 o = vec2(float(x), float(y));
            vec2 a = p[0] - o, b = p[1] - o, c = p[2] - o;
            vec2 q;
            float covered;
            if (flarePixelInside(a, b, c, a2)) {
                q = vec2(0.5);
                covered = 1.0;
            } else {
                covered = flareClipToPixel(a, b, c, q);
                if (covered <= 0.0) continue;
            }
            vec3 l = vec3(flareCross2(b - q, c - q), flareCross2(c - q, a - q), flareCross2(a - q, b - q)) / a2;
            float w = weightAt(l, thrCorner, relCorner, stop, stopC, lensWhole, stopWhole, wr, ws, discR, discS);
            if (w > 0.0) deposit(ivec2(x, y), perPx * covered * w);
        }
    }
}

void main() {
    uint v = globalInvocation();
    if (v >= counters.counts.y) return;
    FlareItem it = items[flareItemOfVertex(v)];
    uint n = it.ids.z, first = it.ids.w;
    uint i = (v - first) % n, j = (v - first) / n;
    if (i + 1u >= n || j + 1u >= n) return;
    FlareGhostPlan plan = plans[it.ids.x];
    gLevel = plan.misc.w;
    gSize = ivec2(flareLevelSize(uvec2(frame.targetPx), gLevel));
    gPlaneWords = uint(gSize.x) * uint(gSize.y) * FL_FLARE_SPLAT_WORDS;
    gPlane = flareLevelBase(uvec2(frame.targetPx), header.counts.z, gLevel);
    gOnePath = plan.paths.x < kWavelengths; // every plane, by the triangle's ratios (splatTriangle)
    if (!gOnePath) gPlane += it.ids.y * gPlaneWords;
    gThrice = ghosts[it.ids.x].ids.z != 0u;
    gCentre = plan.extent.x / float(1u << gLevel) / float(n - 1u) >= frame.centreCellPx && plan.grid.w == 0u;
    vec4 disc = plan.disc / vec4(vec3(float(1u << (2u * gLevel))), float(1u << gLevel));
    gDisc = kSunDisc && disc.x + disc.z > 0.0;
    gStopPerPx = disc.w > 0.0 ? 2.0 / disc.w : 0.0;
    if (gDisc) {
        gDiscCov = mat2(disc.x + 0.0625, disc.y, disc.y, disc.z + 0.0625);
        vec2 axes = flareEllipseHalfAxes(gDiscCov[0][0], gDiscCov[0][1], gDiscCov[1][1]);
        gDiscLonger = axes.x;
        gDiscShorter = axes.y;
        if (gDiscLonger > FL_FLARE_DISC_MAX_PX) { // bounded work per triangle: the ellipse shrunk to fit
            float k = FL_FLARE_DISC_MAX_PX / gDiscLonger;
            gDiscCov *= k * k;
            gDiscLonger *= k;
            gDiscShorter *= k;
        }
        gDiscInv = inverse(gDiscCov);
        gDisc = gDiscLonger >= FL_FLARE_DISC_MIN_PX;
    }
    gDiscWhole = gDisc && plan.misc.y != 0u;
    gDiscWide = gDisc && !(gStopPerPx > 0.0 && gDiscLonger * gStopPerPx <= FL_FLARE_DISC_WIDE_RAMP);
    vec2 cell = (it.box.zw - it.box.xy) / float(n - 1u);
    // Entrance area * cos of one triangle over the sensor area of one pixel of the level.
    float flux = 0.5 * abs(cell.x * cell.y) * frame.lightDirection.w / (frame.pixelAreaMm2 * float(1u << (2u * gLevel)));
    vec2 scale = areas[v].value.xy; // 0: the triangle touches a missed ray
    if (scale.x > 0.0) splatTriangle(uint[3](v, v + 1u, v + n), flux);
    if (scale.y > 0.0) splatTriangle(uint[3](v + 1u, v + n + 1u, v + n), flux);
}
