#version 460
// Ghost raster pass: each ghost's grid drawn triangle by triangle (non-indexed, 6 (n - 1)^2 vertices per
// wavelength instance), the vertices pulled from the trace and area passes. Every vertex of a triangle reads
// all three corners and emits the same flat data (corners in target pixels, their attributes, the triangle's
// flux), so the fragment shader can integrate the triangle exactly over its pixel (flare_ghost.frag). To
// reach every pixel the triangle touches, the drawn triangle is a slightly larger one that contains the
// triangle grown by half a pixel diagonal (conservative rasterisation by hand: the edges moved out, or for a
// needle-thin triangle a right triangle around its bounding rectangle, whichever is smaller).
// Sensor mm -> NDC by FlareFrame.ndcPerSensorMm (photograph orientation).
#extension GL_GOOGLE_include_directive : require
#include "flare_shared.h"
#include "flare_coverage.h"

layout(std140, set = 0, binding = 0) uniform HeaderBuf { FlareLensHeader header; };
layout(std140, set = 0, binding = 1) uniform FrameBuf { FlareFrame frame; };
layout(std430, set = 0, binding = 2) readonly buffer PlanBuf { FlareGhostPlan plans[]; };
layout(std430, set = 0, binding = 3) readonly buffer VertexBuf { FlareVertex vertices[]; };
layout(std430, set = 0, binding = 4) readonly buffer AreaBuf { FlareAreaOut areas[]; };
// The one-path ghosts' spectral throughputs, [v * K + w] (flare_common.h's binding 15).
layout(std430, set = 0, binding = 6) readonly buffer SpectralBuf { float spectral[]; };
layout(push_constant) uniform Push { FlarePush push; };

layout(location = 0) flat out vec4 outTri;      // xy: corner 0, zw: corner 1 (target pixels)
layout(location = 1) flat out vec4 outTri2;     // xy: corner 2; z: entrance area * cos / pixel area (flux in
                                                // pixel units); w: irradiance scale (area pass)
layout(location = 2) flat out vec4 outStop[3];  // per corner: stop coordinates at crossings 1 (xy) and 2 (zw)
layout(location = 5) flat out vec4 outRest[3];  // per corner: xy stop crossing 3, z max relative radius, w throughput
layout(location = 8) flat out vec3 outColour;   // the wavelength's RGB weight times the sun
layout(location = 9) flat out uint outPoint;    // 1: the triangle is a point, drawn into its centroid's pixel
layout(location = 10) flat out vec3 outSdf;     // per corner: the worst aperture SDF

const float kReach = 0.7072; // half a pixel diagonal: a pixel overlapping the triangle has its centre this near

vec2 toPixels(vec2 sensorMm) { return (sensorMm * frame.ndcPerSensorMm * 0.5 + 0.5) * frame.targetPx; }

// The three corners of a triangle that contains the triangle p grown by kReach.
void containingTriangle(vec2 p[3], out vec2 q[3]) {
    // A right triangle around the rectangle that bounds p along its longest edge, grown by kReach.
    vec2 e[3] = vec2[3](p[1] - p[0], p[2] - p[1], p[0] - p[2]);
    int longest = dot(e[0], e[0]) >= dot(e[1], e[1]) ? 0 : 1;
    if (dot(e[2], e[2]) > dot(e[longest], e[longest])) longest = 2;
    float len = length(e[longest]);
    vec2 u = len > 0.0 ? e[longest] / len : vec2(1.0, 0.0), v = vec2(-u.y, u.x);
    vec2 lo = vec2(1e30), hi = vec2(-1e30);
    for (int k = 0; k < 3; ++k) {
        vec2 s = vec2(dot(p[k], u), dot(p[k], v));
        lo = min(lo, s);
        hi = max(hi, s);
    }
    lo -= kReach;
    hi += kReach;
    vec2 size = hi - lo;
    q[0] = lo.x * u + lo.y * v;
    q[1] = (lo.x + 2.0 * size.x) * u + lo.y * v;
    q[2] = lo.x * u + (lo.y + 2.0 * size.y) * v;
    float boxArea = 2.0 * size.x * size.y;
    // The triangle with every edge moved out by kReach, when it is smaller (no needle-sharp corner).
    float a2 = flareCross2(e[0], -e[2]);
    if (abs(a2) < 1e-6) return;
    float s = a2 > 0.0 ? 1.0 : -1.0;
    vec2 n[3];
    float c[3];
    for (int k = 0; k < 3; ++k) {
        float l = length(e[k]);
        if (l <= 0.0) return;
        n[k] = s * vec2(e[k].y, -e[k].x) / l; // outward
        c[k] = dot(n[k], p[k]) + kReach;
    }
    vec2 m[3];
    for (int k = 0; k < 3; ++k) { // corner k: where the lines of edges k - 1 and k meet
        int j = (k + 2) % 3;
        float det = flareCross2(n[j], n[k]);
        if (abs(det) < 1e-4) return;
        m[k] = vec2(c[j] * n[k].y - c[k] * n[j].y, n[j].x * c[k] - n[k].x * c[j]) / det;
    }
    if (0.5 * abs(flareCross2(m[1] - m[0], m[2] - m[0])) < boxArea) q = m;
}

void main() {
    FlareGhostPlan plan = plans[push.args.x];
    uint n = plan.grid.x;
    uint t = uint(gl_VertexIndex) / 3u, corner = uint(gl_VertexIndex) % 3u;
    uint quad = t / 2u, side = t % 2u;
    uint w = uint(gl_InstanceIndex);
    bool onePath = plan.paths.x < header.counts.z; // the middle wavelength's grid for every instance
    uint v00 = plan.grid.y + (onePath ? 0u : w) * n * n + (quad / (n - 1u)) * n + quad % (n - 1u);
    uint ids[3] = side == 0u ? uint[3](v00, v00 + 1u, v00 + n) : uint[3](v00 + 1u, v00 + n + 1u, v00 + n);
    float scale = areas[v00].value[side];
    vec2 p[3];
    bool alive = scale > 0.0;
    for (int k = 0; k < 3; ++k) {
        FlareVertex fv = vertices[ids[k]];
        alive = alive && fv.sensor.w > 0.5;
        p[k] = toPixels(fv.sensor.xy);
        outStop[k] = fv.stopA;
        float throughput = onePath ? spectral[ids[k] * header.counts.z + w] : fv.stopB.z;
        outRest[k] = vec4(fv.stopB.xy, fv.sensor.z, throughput);
        outSdf[k] = fv.stopB.w;
    }
    outTri = vec4(p[0], p[1]);
    vec2 cell = (plan.box.zw - plan.box.xy) / float(n - 1u);
    outTri2 = vec4(p[2], 0.5 * abs(cell.x * cell.y) * frame.lightDirection.w / frame.pixelAreaMm2, scale);
    outColour = header.rgbWeight[w].rgb * frame.sunScale.rgb;
    if (!alive) { // a triangle touching a missed ray, or a collapsed one: nothing to draw
        gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
        return;
    }
    outPoint = 0u;
    vec2 q[3] = p;
    if (frame.view != FL_FLARE_VIEW_GRID) {
        vec2 e0 = p[1] - p[0], e1 = p[2] - p[1], e2 = p[0] - p[2];
        if (max(dot(e0, e0), max(dot(e1, e1), dot(e2, e2))) < kFlarePointEdgePx * kFlarePointEdgePx) {
            // Far smaller than a pixel: all its flux goes to the pixel of its centroid (moved by less than
            // its size), drawn as a speck around that pixel's centre: one fragment instead of a grown triangle.
            outPoint = 1u;
            vec2 centre = floor((p[0] + p[1] + p[2]) / 3.0) + 0.5;
            vec2 speck[3] = vec2[3](vec2(-0.05, -0.05), vec2(0.1, -0.05), vec2(-0.05, 0.1));
            gl_Position = vec4((centre + speck[corner]) / frame.targetPx * 2.0 - 1.0, 0.0, 1.0);
            return;
        }
        containingTriangle(p, q);
    }
    gl_Position = vec4(q[corner] / frame.targetPx * 2.0 - 1.0, 0.0, 1.0);
}
