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
#include "flare_coverage.h"

layout(std140, set = 0, binding = 1) uniform FrameBuf { FlareFrame frame; };
layout(set = 0, binding = 5) uniform sampler2D apertureSdf;
layout(push_constant) uniform Push { FlarePush push; };

layout(location = 0) flat in vec4 inTri;
layout(location = 1) flat in vec4 inTri2;
layout(location = 2) flat in vec4 inStop[3];
layout(location = 5) flat in vec4 inRest[3];
layout(location = 8) flat in vec3 inColour;
layout(location = 9) flat in uint inPoint;
layout(location = 10) flat in vec3 inSdf; // per corner: the worst aperture SDF (its gradient sets the edge ramp)
layout(location = 0) out vec4 outColour;

void main() {
    uint view = frame.view;
    if (view == FL_FLARE_VIEW_GRID) { // wireframe of the true triangles
        outColour = vec4(normalize(max(abs(inColour), vec3(1e-6))) * 0.125, 0.0);
        return;
    }
    vec2 pixel = floor(gl_FragCoord.xy);
    vec2 a = inTri.xy - pixel, b = inTri.zw - pixel, c = inTri2.xy - pixel;
    float a2 = flareCross2(b - a, c - a);
    float areaPx = 0.5 * abs(a2);
    bool tiny = inPoint != 0u || areaPx < kFlareTinyAreaPx;
    vec2 q;
    float covered; // the triangle's area inside this pixel (pixels)
    if (inPoint != 0u) { // drawn into its centroid's pixel only (flare_ghost.vert)
        q = (a + b + c) / 3.0;
        covered = areaPx;
    } else if (tiny) {
        q = (a + b + c) / 3.0;
        covered = all(greaterThanEqual(q, vec2(0.0))) && all(lessThan(q, vec2(1.0))) ? areaPx : 0.0;
    } else if (flarePixelInside(a, b, c, a2)) { // the common case: the whole pixel inside the triangle
        q = vec2(0.5);
        covered = 1.0;
    } else {
        covered = flareClipToPixel(a, b, c, q);
    }
    // Barycentric coordinates of q; the cuts' ramps from the per-pixel gradients across the triangle.
    vec3 l = tiny ? vec3(1.0 / 3.0)
                  : vec3(flareCross2(b - q, c - q), flareCross2(c - q, a - q), flareCross2(a - q, b - q)) / a2;
    vec4 stopA = l.x * inStop[0] + l.y * inStop[1] + l.z * inStop[2];
    vec4 rest = l.x * inRest[0] + l.y * inRest[1] + l.z * inRest[2];
    vec2 gradR = tiny ? vec2(0.0) : flareGradient(a, b, c, a2, vec3(inRest[0].z, inRest[1].z, inRest[2].z));
    vec2 gradS = tiny ? vec2(0.0) : flareGradient(a, b, c, a2, inSdf);
    float reldist = rest.z, throughput = rest.w;
    float insideLens = flareLensCut(reldist, flareRampWidth(frame.reldistSoftness, gradR));
    float sdf = flareStopSdf(apertureSdf, stopA, rest.xy, true);
    float insideStop = flareStopCut(sdf, flareRampWidth(frame.apertureSoftness, gradS));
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
