// GLSL: how one traced triangle of a ghost lights the pixels it overlaps, shared by the splat pass
// (flare_splat.comp, the beauty) and the raster pass (flare_ghost.frag, the debug views and the fallback),
// so both integrate the same way. Corners in target pixels relative to the pixel's top-left corner.
#ifndef FLARELAB_FLARE_COVERAGE_H
#define FLARELAB_FLARE_COVERAGE_H

#include "flare_shared.h"

const float kFlarePointEdgePx = 0.25; // a triangle whose edges are all shorter is a point (its flux to one pixel)
const float kFlareTinyAreaPx = 1e-3;  // below this a triangle is a point (its clipped area would be all rounding)
const float kFlareMaxEdgeRamp = 0.02; // widest pixel-coverage ramp of an edge, in relative radii / SDF units

float flareCross2(vec2 a, vec2 b) { return a.x * b.y - a.y * b.x; }

// The splat levels (FL_FLARE_SPLAT_LEVELS in flare_shared.h) of a target: each level's size, and the first
// word of its wavelength 0 plane (k planes a level).
uvec2 flareLevelSize(uvec2 target, uint level) {
    return uvec2(FL_FLARE_LEVEL_SIZE(target.x, level), FL_FLARE_LEVEL_SIZE(target.y, level));
}
uint flareLevelBase(uvec2 target, uint k, uint level) {
    uint words = 0u;
    for (uint l = 0u; l < level; ++l) {
        uvec2 s = flareLevelSize(target, l);
        words += s.x * s.y * k * FL_FLARE_SPLAT_WORDS;
    }
    return words;
}

// One pixel's sum of the splat pass (FL_FLARE_SPLAT_WORDS: lo word the fraction * 2^32, hi word the whole part)
// as the irradiance ratio it adds.
float flareSplatValue(uint lo, uint hi) {
    return (float(hi) + float(lo) * (1.0 / 4294967296.0)) / FL_FLARE_SPLAT_SCALE;
}

// The aperture SDF (engine/flare/aperture.h) at stop coordinates (position / stop radius). Beyond the texture's
// domain it grows by the distance to the domain (the SDF is 1-Lipschitz): a clamped lookup alone would stop at
// the border's value, and a wide edge ramp (the sun's disc) would take light from far outside the stop.
float flareApertureAt(sampler2D sdf, vec2 stopCoord) {
    vec2 inside = clamp(stopCoord, vec2(-FL_FLARE_APERTURE_DOMAIN), vec2(FL_FLARE_APERTURE_DOMAIN));
    return textureLod(sdf, inside / (2.0 * FL_FLARE_APERTURE_DOMAIN) + 0.5, 0.0).r + length(stopCoord - inside);
}
// The worst SDF over a ray's stop crossings: stopA.xy the first, stopA.zw and stopC the second and third
// (for a ghost crossing once all three are the first: `thrice` false reads it once). A loop, not a branch:
// llvmpipe runs both sides of a branch over its SIMD lanes, but leaves a loop once no lane goes on, so a
// ghost crossing once pays one texture lookup, not three (the pilot round 16.1-16.3 -> 15.3-15.4 ms).
float flareStopSdf(sampler2D sdf, vec4 stopA, vec2 stopC, bool thrice) {
    float v = -1e30;
    for (int c = 0; c < (thrice ? 3 : 1); ++c)
        v = max(v, flareApertureAt(sdf, c == 0 ? stopA.xy : c == 1 ? stopA.zw : stopC));
    return v;
}

// One directed edge's part of the area and first moments of a polygon clipped to the unit square: the
// integrals over x in [0, 1] of h, x h and h^2 / 2 along the edge, h = clamp(y, 0, 1) (the polygon's
// coverage of the column at x is the sum of these over its edges, signed by direction). Parametric in t so
// that steep edges need no slope; piecewise linear or constant between the crossings of x = 0, 1 and
// y = 0, 1. Returns (area, moment x, moment y) times the edge's dx.
vec3 flareEdgeIntegrals(vec2 p, vec2 q) {
    vec2 d = q - p;
    if (d.x == 0.0) return vec3(0.0);
    // The t range where 0 <= x <= 1.
    float tx0 = (0.0 - p.x) / d.x, tx1 = (1.0 - p.x) / d.x;
    float ta = clamp(min(tx0, tx1), 0.0, 1.0), tb = clamp(max(tx0, tx1), 0.0, 1.0);
    if (ta >= tb) return vec3(0.0);
    // Breakpoints where y crosses 0 and 1, inside [ta, tb].
    float ty0 = ta, ty1 = ta;
    if (d.y != 0.0) {
        float u = (0.0 - p.y) / d.y, v = (1.0 - p.y) / d.y;
        ty0 = clamp(min(u, v), ta, tb);
        ty1 = clamp(max(u, v), ta, tb);
    }
    float t[4] = float[4](ta, ty0, ty1, tb);
    vec3 sum = vec3(0.0);
    for (int k = 0; k < 3; ++k) {
        float s = t[k], e = t[k + 1], len = e - s;
        if (len <= 0.0) continue;
        float xs = p.x + s * d.x, xe = p.x + e * d.x;
        float ym = p.y + 0.5 * (s + e) * d.y;
        if (ym >= 1.0) { // clamped to the top: h = 1
            sum += len * vec3(1.0, 0.5 * (xs + xe), 0.5);
        } else if (ym > 0.0) { // h = y, linear in t
            float ys = clamp(p.y + s * d.y, 0.0, 1.0), ye = clamp(p.y + e * d.y, 0.0, 1.0);
            sum += len * vec3(0.5 * (ys + ye), (2.0 * xs * ys + xs * ye + xe * ys + 2.0 * xe * ye) / 6.0,
                              (ys * ys + ys * ye + ye * ye) / 6.0);
        }
    }
    return sum * d.x;
}

// Area of the triangle's part inside the unit square [0,1]^2 (corners relative to the pixel), and the
// centroid of that part (the pixel centre when it is empty). Exact, in closed form per edge.
float flareClipToPixel(vec2 a, vec2 b, vec2 c, out vec2 mid) {
    vec3 m = flareEdgeIntegrals(a, b) + flareEdgeIntegrals(b, c) + flareEdgeIntegrals(c, a);
    // The edge sums integrate the region below the polygon's upper boundary minus the lower: for a clockwise
    // (in these axes) triangle the sign is flipped; the moments carry the same sign.
    float area = abs(m.x);
    mid = area > 1e-12 ? m.yz / m.x : vec2(0.5);
    return area;
}

// True when the whole unit pixel square lies inside the triangle (twice its signed area a2).
bool flarePixelInside(vec2 a, vec2 b, vec2 c, float a2) {
    float s = a2 > 0.0 ? 1.0 : -1.0;
    vec2 ea = b - a, eb = c - b, ec = a - c;
    for (int k = 0; k < 4; ++k) {
        vec2 p = vec2(float(k & 1), float(k >> 1));
        if (s * flareCross2(ea, p - a) < 0.0 || s * flareCross2(eb, p - b) < 0.0 || s * flareCross2(ec, p - c) < 0.0)
            return false;
    }
    return true;
}

// Gradient (per pixel) of a value given at the three corners, over twice the signed area a2.
vec2 flareGradient(vec2 a, vec2 b, vec2 c, float a2, vec3 values) {
    return (values.x * vec2(b.y - c.y, c.x - b.x) + values.y * vec2(c.y - a.y, a.x - c.x) +
            values.z * vec2(a.y - b.y, b.x - a.x)) / a2;
}

// Coverage ramps of the cuts: inside every clear aperture (max relative radius below 1) and inside the stop
// (aperture SDF below 0), each over the larger of its softness and the value's change across one pixel
// (capped at kFlareMaxEdgeRamp), so a hard edge is antialiased over about a pixel.
float flareLensCut(float reldist, float rampWidth) { return clamp(0.5 - (reldist - 1.0) / rampWidth, 0.0, 1.0); }
float flareStopCut(float sdf, float rampWidth) { return clamp(0.5 - sdf / rampWidth, 0.0, 1.0); }
// The fraction of a disc on the inner side of a straight edge, the edge at t disc radii from its centre
// (t > 0: the centre inside): the profile the sun's disc gives a sharp edge of a ghost.
float flareDiscEdge(float t) {
    t = clamp(t, -1.0, 1.0);
    return clamp(0.5 + (t * sqrt(max(0.0, 1.0 - t * t)) + asin(t)) / 3.14159265, 0.0, 1.0);
}
float flareRampWidth(float softness, vec2 gradient) {
    return max(softness, min(abs(gradient.x) + abs(gradient.y), kFlareMaxEdgeRamp));
}

#endif
