#version 460
// Each pixel receives exactly the part of the triangle's flux that falls inside it: the triangle (flat, in
// target pixels, from flare_ghost.vert) is clipped against the pixel square, and the flux (entrance area *
// cos, times the Fresnel/coating product) is scaled by the clipped area over the triangle's area. So energy
// is conserved triangle by triangle, also where the bundle folds (overlapping triangles add) or a triangle
// is far smaller than a pixel (a caustic: its whole flux lands in the pixel of its centroid), and the image
// is the box-filtered irradiance the reference bins. The aperture cuts are evaluated at the centroid of the
// clipped part: light that stayed inside every clear aperture (max relative radius below 1, an edge ramp of
// at most one pixel) and passed the stop at every crossing (the aperture SDF, the worst crossing).
#extension GL_GOOGLE_include_directive : require
#include "flare_shared.h"
#include "flare_colormap.h"

layout(std430, set = 0, binding = 1) readonly buffer FrameBuf { FlareFrame frame; };
layout(set = 0, binding = 5) uniform sampler2D apertureSdf;
layout(push_constant) uniform Push { FlarePush push; };

layout(location = 0) flat in vec4 inTri;
layout(location = 1) flat in vec4 inTri2;
layout(location = 2) flat in vec4 inStop[3];
layout(location = 5) flat in vec4 inRest[3];
layout(location = 8) flat in vec3 inColour;
layout(location = 9) flat in uint inPoint;
layout(location = 0) out vec4 outColour;

const float kApertureDomain = 1.25;
const float kMaxEdgeRamp = 0.02; // widest pixel-coverage ramp of an edge, in relative radii / SDF units
const float kTinyAreaPx = 1e-3;  // below this a triangle is a point (its clipped area would be all rounding)

float aperture(vec2 c) { return texture(apertureSdf, c / (2.0 * kApertureDomain) + 0.5).r; }
float cross2(vec2 a, vec2 b) { return a.x * b.y - a.y * b.x; }

// Area of the triangle's part inside the unit square (corners relative to the pixel), and its centroid.
float clipToPixel(vec2 a, vec2 b, vec2 c, out vec2 mid) {
    vec2 poly[9], next[9];
    poly[0] = a, poly[1] = b, poly[2] = c;
    int count = 3;
    for (int plane = 0; plane < 4 && count > 0; ++plane) {
        int axis = plane / 2;
        float bound = float(plane % 2), sgn = plane % 2 == 0 ? 1.0 : -1.0; // keep sgn * (x - bound) >= 0
        int m = 0;
        for (int i = 0; i < count; ++i) {
            vec2 s = poly[i], e = poly[(i + 1) % count];
            float ds = sgn * (s[axis] - bound), de = sgn * (e[axis] - bound);
            if (ds >= 0.0) next[m++] = s;
            if ((ds >= 0.0) != (de >= 0.0)) next[m++] = mix(s, e, ds / (ds - de));
        }
        count = m;
        for (int i = 0; i < count; ++i) poly[i] = next[i];
    }
    float area2 = 0.0;
    vec2 sum = vec2(0.0);
    for (int i = 0; i < count; ++i) {
        vec2 s = poly[i], e = poly[(i + 1) % count];
        float cr = cross2(s, e);
        area2 += cr;
        sum += (s + e) * cr;
    }
    mid = abs(area2) > 1e-12 ? sum / (3.0 * area2) : vec2(0.5);
    return 0.5 * abs(area2);
}

void main() {
    uint view = frame.config.w;
    if (view == FL_FLARE_VIEW_GRID) { // wireframe of the true triangles
        outColour = vec4(normalize(max(abs(inColour), vec3(1e-6))) * 0.125, 0.0);
        return;
    }
    vec2 pixel = floor(gl_FragCoord.xy);
    vec2 a = inTri.xy - pixel, b = inTri.zw - pixel, c = inTri2.xy - pixel;
    float a2 = cross2(b - a, c - a);
    float areaPx = 0.5 * abs(a2);
    bool tiny = inPoint != 0u || areaPx < kTinyAreaPx;
    vec2 q;
    float covered; // the triangle's area inside this pixel (pixels)
    if (inPoint != 0u) { // drawn into its centroid's pixel only (flare_ghost.vert)
        q = (a + b + c) / 3.0;
        covered = areaPx;
    } else if (tiny) {
        q = (a + b + c) / 3.0;
        covered = all(greaterThanEqual(q, vec2(0.0))) && all(lessThan(q, vec2(1.0))) ? areaPx : 0.0;
    } else {
        // The common case first: the whole pixel inside the triangle (all four corners inside every edge).
        float s = a2 > 0.0 ? 1.0 : -1.0;
        vec2 ea = b - a, eb = c - b, ec = a - c;
        bool inside = true;
        for (int k = 0; k < 4 && inside; ++k) {
            vec2 p = vec2(float(k & 1), float(k >> 1));
            inside = s * cross2(ea, p - a) >= 0.0 && s * cross2(eb, p - b) >= 0.0 && s * cross2(ec, p - c) >= 0.0;
        }
        if (inside) {
            q = vec2(0.5);
            covered = 1.0;
        } else {
            covered = clipToPixel(a, b, c, q);
        }
    }
    // Barycentric coordinates of q and the gradient (per pixel) of the relative radius.
    vec3 l = tiny ? vec3(1.0 / 3.0) : vec3(cross2(b - q, c - q), cross2(c - q, a - q), cross2(a - q, b - q)) / a2;
    vec4 stopA = l.x * inStop[0] + l.y * inStop[1] + l.z * inStop[2];
    vec4 rest = l.x * inRest[0] + l.y * inRest[1] + l.z * inRest[2];
    vec2 grad = tiny ? vec2(0.0)
                     : (inRest[0].z * vec2(b.y - c.y, c.x - b.x) + inRest[1].z * vec2(c.y - a.y, a.x - c.x) +
                        inRest[2].z * vec2(a.y - b.y, b.x - a.x)) / a2;
    float reldist = rest.z, throughput = rest.w;
    float wr = max(frame.ndcFromSensorMm.z, min(abs(grad.x) + abs(grad.y), kMaxEdgeRamp));
    float insideLens = clamp(0.5 - (reldist - 1.0) / wr, 0.0, 1.0);
    float sdf = max(aperture(stopA.xy), max(aperture(stopA.zw), aperture(rest.xy)));
    float wa = max(frame.ndcFromSensorMm.w, min(fwidth(sdf), kMaxEdgeRamp)); // before any lane leaves
    float insideStop = clamp(0.5 - sdf / wa, 0.0, 1.0);
    if (covered <= 0.0 && inPoint == 0u) discard;
    float share = tiny ? 1.0 : covered / areaPx; // of the triangle's flux, in this pixel
    if (view == FL_FLARE_VIEW_BEAUTY) {
        outColour = vec4(inColour * (inTri2.z * share * throughput * insideLens * insideStop), 0.0);
        return;
    }
    // Debug views add up over the ghosts, each weighted by how bright it is before any aperture cut
    // (display white 1 -> full strength at 0.05), so bright ghosts show and faint giant ones fade out; and by
    // the pixel's coverage, so a view is as sharp as the beauty.
    vec3 irradiance = inColour * (inTri2.w * throughput);
    float strength = clamp(dot(abs(irradiance), vec3(0.2126, 0.7152, 0.0722)) * 20.0, 0.02, 1.0);
    vec3 col;
    if (view == FL_FLARE_VIEW_RELDIST) {
        col = flareReldistColour(reldist);
    } else if (view == FL_FLARE_VIEW_AREA) {
        float decades = log(max(inTri2.w, 1e-8)) / log(10.0); // 1e-3 .. 1e2
        col = flareLogColourMap((decades + 3.0) / 5.0) * (0.3 + 0.7 * insideLens * insideStop);
    } else { // FL_FLARE_VIEW_APERTURE
        col = vec3(0.5 + 0.5 * rest.xy, insideStop) * (0.3 + 0.7 * insideLens);
    }
    outColour = vec4(col * (strength * 0.5 * min(covered, 1.0)), 0.0);
}
