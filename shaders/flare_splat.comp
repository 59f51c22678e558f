#version 460
// Splat pass: the ghosts' beauty image without the rasteriser. One invocation per fine-grid vertex, which
// owns the two triangles of its quad (the area pass's split); each triangle lands exactly in the pixels it
// overlaps: row by row over the rows it spans, the columns its edges reach in that row, each pixel's share
// flux x (triangle area inside the pixel / triangle area) (flare_coverage.h: whole pixels inside take the
// fast path, the others the closed-form clip), times the cuts at the centroid of that part. The cuts are
// classified per triangle first: a triangle wholly inside the clear apertures and the stop needs no cut per
// pixel, one wholly outside lands nowhere. A triangle far below a pixel gives its flux to its centroid's pixel.
// The sums are fixed point, one scalar plane per wavelength (FL_FLARE_SPLAT_* in flare_shared.h): 32-bit
// atomics only, so any Vulkan 1.3 device runs it, and the image is the same bit for bit whatever order the
// invocations ran in. flare_resolve.frag weights the planes into colour and adds them to the target.
#extension GL_GOOGLE_include_directive : require
#include "flare_common.h"
#include "flare_coverage.h"

layout(local_size_x = FL_FLARE_GROUP) in;

uint gLevel;   // the ghost's splat level (FL_FLARE_SPLAT_LEVELS): pixels 2^level target pixels wide
ivec2 gSize;   // that level's size in its pixels
uint gPlane;   // first word of this invocation's wavelength plane at that level
bool gThrice;  // the ghost crosses the stop three times (else the three stop coordinates are one)

vec2 toPixels(vec2 sensorMm) {
    return (sensorMm * frame.ndcFromSensorMm.xy * 0.5 + 0.5) * frame.target.xy / float(1u << gLevel);
}

// Adds g (>= 0) to a pixel: lo word its fraction * 2^32, hi word its whole part plus the lo word's carry.
void deposit(ivec2 px, float g) {
    float s = g * FL_FLARE_SPLAT_SCALE;
    if (!(s > 0.0) || isinf(s)) return;
    uint word = gPlane + (uint(px.y) * uint(gSize.x) + uint(px.x)) * FL_FLARE_SPLAT_WORDS;
    float whole = floor(s);
    uint lo = uint(min((s - whole) * 4294967296.0, 4294967040.0));
    uint hiAdd = uint(min(whole, 4294967040.0));
    uint old = atomicAdd(splat[word], lo);
    if (old + lo < old) hiAdd += 1u; // the lo word wrapped
    if (hiAdd != 0u) atomicAdd(splat[word + 1u], hiAdd);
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
    if (hi.x < 0.0 || hi.y < 0.0 || lo.x >= float(size.x) || lo.y >= float(size.y)) return; // off the target
    float a2 = flareCross2(p[1] - p[0], p[2] - p[0]);
    float areaPx = 0.5 * abs(a2);
    vec2 e0 = p[1] - p[0], e1 = p[2] - p[1], e2 = p[0] - p[2];
    float longest2 = max(dot(e0, e0), max(dot(e1, e1), dot(e2, e2)));
    float softR = frame.ndcFromSensorMm.z, softS = frame.ndcFromSensorMm.w;
    if (longest2 < kFlarePointEdgePx * kFlarePointEdgePx || areaPx < kFlareTinyAreaPx) {
        // A point: its whole flux, cut at its centroid with the softest ramps, to the centroid's pixel.
        vec2 c = (p[0] + p[1] + p[2]) / 3.0;
        ivec2 px = ivec2(floor(c));
        if (any(lessThan(px, ivec2(0))) || any(greaterThanEqual(px, size))) return;
        vec4 s = (stop[0] + stop[1] + stop[2]) / 3.0;
        vec2 sc = (stopC[0] + stopC[1] + stopC[2]) / 3.0;
        float w = (thrCorner.x + thrCorner.y + thrCorner.z) / 3.0 *
                  flareLensCut((relCorner.x + relCorner.y + relCorner.z) / 3.0, softR) *
                  flareStopCut(flareStopSdf(apertureSdf, s, sc, gThrice), softS);
        if (w > 0.0) deposit(px, flux * w);
        return;
    }
    float wr = flareRampWidth(softR, flareGradient(p[0], p[1], p[2], a2, relCorner));
    float ws = flareRampWidth(softS, flareGradient(p[0], p[1], p[2], a2, sdfCorner));
    // The cuts over the whole triangle. The relative radius is interpolated linearly: its corners bound it.
    // The stop SDF (1-Lipschitz in stop coordinates, which are linear over the triangle) is within the
    // triangle's widest stop-coordinate extent of its worst corner value.
    float relLo = min(relCorner.x, min(relCorner.y, relCorner.z));
    float relHi = max(relCorner.x, max(relCorner.y, relCorner.z));
    if (flareLensCut(relLo, wr) <= 0.0) return;
    bool lensWhole = flareLensCut(relHi, wr) >= 1.0;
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
    if (flareStopCut(sdfLo - reach, ws) <= 0.0) return;
    bool stopWhole = flareStopCut(sdfHi + reach, ws) >= 1.0;
    bool cutFree = lensWhole && stopWhole;
    float perPx = flux / areaPx;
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
            float w = dot(l, thrCorner);
            if (!cutFree) {
                vec4 s = l.x * stop[0] + l.y * stop[1] + l.z * stop[2];
                vec2 sc = l.x * stopC[0] + l.y * stopC[1] + l.z * stopC[2];
                if (!lensWhole) w *= flareLensCut(dot(l, relCorner), wr);
                if (!stopWhole) w *= flareStopCut(flareStopSdf(apertureSdf, s, sc, gThrice), ws);
            }
            if (w > 0.0) deposit(ivec2(x, y), perPx * covered * w);
        }
    }
}

void main() {
    uint v = globalInvocation();
    if (v >= counters.counts.y) return;
    uint lo = 0u, hi = counters.counts.x - 1u;
    while (lo < hi) {
        uint mid = (lo + hi + 1u) / 2u;
        if (items[mid].ids.w <= v) lo = mid; else hi = mid - 1u;
    }
    FlareItem it = items[lo];
    uint n = it.ids.z, first = it.ids.w;
    uint i = (v - first) % n, j = (v - first) / n;
    if (i + 1u >= n || j + 1u >= n) return;
    gLevel = plans[it.ids.x].misc.w;
    gSize = ivec2(flareLevelSize(uvec2(frame.target.xy), gLevel));
    gPlane = flareLevelBase(uvec2(frame.target.xy), header.counts.z, gLevel) +
             it.ids.y * uint(gSize.x) * uint(gSize.y) * FL_FLARE_SPLAT_WORDS;
    gThrice = ghosts[it.ids.x].ids.z != 0u;
    vec2 cell = (it.box.zw - it.box.xy) / float(n - 1u);
    // Entrance area * cos of one triangle over the sensor area of one pixel of the level.
    float flux = 0.5 * abs(cell.x * cell.y) * frame.lightDirection.w / (frame.target.z * float(1u << (2u * gLevel)));
    vec2 scale = areas[v].value.xy; // 0: the triangle touches a missed ray
    if (scale.x > 0.0) splatTriangle(uint[3](v, v + 1u, v + n), flux);
    if (scale.y > 0.0) splatTriangle(uint[3](v + 1u, v + n + 1u, v + n), flux);
}
