// GLSL side of the flare compute passes: the one descriptor layout every flare compute shader shares
// (engine/flare/flare_renderer.cpp pushes all bindings), and the sequential ghost tracer.
// The tracer follows optics/trace.cpp step for step, in float: the cap nearest the vertex, Snell, TIR ends
// the ray, a miss ends the ray, leaving a clear aperture only raises the max relative radius; every stop
// crossing is recorded (a ghost with b < stop < a crosses it three times: docs/FACTS.md).
#ifndef FLARELAB_FLARE_COMMON_H
#define FLARELAB_FLARE_COMMON_H

#include "flare_shared.h"
#include "flare_coverage.h"

layout(std140, set = 0, binding = 0) uniform HeaderBuf { FlareLensHeader header; };
layout(std140, set = 0, binding = 1) uniform FrameBuf { FlareFrame frame; };
layout(std140, set = 0, binding = 2) uniform SurfaceBuf { FlareSurface surfaces[FL_FLARE_MAX_SURFACES]; };
layout(std140, set = 0, binding = 3) uniform IorBuf { vec4 iors[FL_FLARE_MAX_WAVELENGTHS * FL_FLARE_MAX_SURFACES]; };          // [w * S + s]: n before, n after, their ratios before / after, after / before
layout(std430, set = 0, binding = 4) buffer ReflBuf { float reflectance[]; }; // [((w * S + s) * 2 + side) * K + j]
layout(std430, set = 0, binding = 5) buffer GhostBuf { FlareGhost ghosts[]; };
layout(std430, set = 0, binding = 6) buffer ItemBuf { FlareItem items[]; };
layout(std430, set = 0, binding = 7) buffer CounterBuf { FlareCounters counters; };
layout(std430, set = 0, binding = 8) buffer VertexBuf { FlareVertex vertices[]; };
layout(std430, set = 0, binding = 9) buffer PlanBuf { FlareGhostPlan plans[]; };
layout(std430, set = 0, binding = 10) buffer AreaBuf { FlareAreaOut areas[]; };
layout(std430, set = 0, binding = 11) buffer DrawBuf { uint draws[]; };       // 5 uints per ghost
layout(std430, set = 0, binding = 12) buffer SplatBuf { uint splat[]; };   // flare_splat.comp
layout(set = 0, binding = 13) uniform sampler2D apertureSdf;
// The same table as packed half floats (entry e: half e % 2 of uint e / 2), read where kReflectanceHalf.
layout(std140, set = 0, binding = 14) uniform ReflHalfBuf { uvec4 reflectanceHalf[FL_FLARE_REFLECTANCE_HALF_VEC4]; };
// The one-path ghosts' fine vertices: each wavelength's throughput along the middle wavelength's path,
// [v * K + w] (the fine trace's kSpectral pipeline writes it; the splat and the raster read it).
layout(std430, set = 0, binding = 15) buffer SpectralBuf { float spectral[]; };
// The item holding the first vertex of each block of FL_FLARE_BLOCK_VERTICES fine vertices (flare_alloc.comp).
layout(std430, set = 0, binding = 16) buffer BlockBuf { uint blockItems[]; };

const uint kNone = 0xffffffffu;

// Specialization constants (engine/flare/flare_renderer.cpp sets them from the lens). llvmpipe runs both
// sides of a branch over its SIMD lanes whether or not any lane takes it, so code a lens cannot use is
// compiled out: a lens without aspheres does not pay for the Newton iteration at every surface.
layout(constant_id = 0) const bool kLensHasAspheres = true;
// 1: the frame draws the sun's disc (FlareFrame.sunRadiusRad > 0): the splat's disc code, compiled out of the
// point sun's pipeline (the renderer holds both).
layout(constant_id = 1) const bool kSunDisc = true;
// 0: the pilot round's pipeline (flare_trace.comp runs pilotMain): the tracer leaves the throughput at 1 (no
// reflectance lookups: the pilot only finds where the rays pass, and the reflectance table's storage-buffer
// reads were a quarter of the trace on llvmpipe).
layout(constant_id = 2) const bool kThroughput = true;
// 1: the reflectance table is read from the half-float uniform buffer (it fits FL_FLARE_REFLECTANCE_HALF_VEC4 and
// the device binds 64 KiB of uniforms): a gather on llvmpipe instead of the storage buffer's lane-by-lane loads.
layout(constant_id = 3) const bool kReflectanceHalf = false;
// The lens's wavelength count (header.counts.z), so that loops over the wavelengths unroll.
layout(constant_id = 4) const uint kWavelengths = 1u;
// 1: the fine trace of the one-path ghosts (FlareGhostPlan.paths): every wavelength's throughput carried along
// the middle wavelength's path (spectral[]), over the vertices [0, FlareCounters.ranges.x); 0: the others'.
layout(constant_id = 5) const bool kSpectral = false;
// The lens's most blocks of four extended-asphere terms (FlareSurface.terms), so that the polynomial's loop runs
// no further than the lens needs: llvmpipe runs it at every surface step under a mask (0: no extended asphere).
layout(constant_id = 6) const int kExtendedBlocks = FL_SURFACE_MAX_TERMS / 4;

uint globalInvocation() {
    return (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * FL_FLARE_GROUP + gl_LocalInvocationIndex;
}

// The fine pass's item holding vertex v (< counters.counts.y): the last whose first vertex is at or before it
// (the allocation lays the items out in order), from the item of v's block's first vertex on (blockItems; a
// block spans one or two items where a grid holds at least FL_FLARE_BLOCK_VERTICES vertices, 8 x 8 or more).
// The trace, area and splat passes all find it so: a binary search over the default's items was some 2.5 ms of
// its splat on llvmpipe, which loads a storage buffer lane by lane.
uint flareItemOfVertex(uint v) {
    uint it = blockItems[v / FL_FLARE_BLOCK_VERTICES];
    while (it + 1u < counters.counts.x && items[it + 1u].ids.w <= v) ++it;
    return it;
}

float apertureValue(vec2 stopCoord) { return flareApertureAt(apertureSdf, stopCoord); }

// The extended asphere's sum A_i x^i (derivative false) or sum i A_i x^(i-1) (true), by Horner's rule from
// the highest block down; blocks past the count hold zeros, and the loop has constant bounds so that every
// index is a constant once unrolled (no dynamically indexed copy of the surface).
float extendedPolynomial(FlareSurface s, float x, bool derivative) {
    int blocks = (int(s.extended.y) + 3) / 4;
    float sum = 0.0;
    for (int b = min(kExtendedBlocks, FL_SURFACE_MAX_TERMS / 4) - 1; b >= 0; --b) {
        if (b >= blocks) continue;
        vec4 a = s.terms[b];
        float i0 = float(4 * b + 1);
        if (derivative) {
            sum = sum * x + (i0 + 3.0) * a.w;
            sum = sum * x + (i0 + 2.0) * a.z;
            sum = sum * x + (i0 + 1.0) * a.y;
            sum = sum * x + i0 * a.x;
        } else {
            sum = (sum + a.w) * x;
            sum = (sum + a.z) * x;
            sum = (sum + a.y) * x;
            sum = (sum + a.x) * x;
        }
    }
    return sum;
}

float sagOf(FlareSurface s, float r2) {
    float c = s.geometry.y;
    float k = kLensHasAspheres && s.kind.x == FL_SURFACE_ASPHERE ? s.geometry.z : 0.0;
    float root = 1.0 - (1.0 + k) * c * c * r2;
    if (root < 0.0) return 1e30;
    float z = c * r2 / (1.0 + sqrt(root));
    if (kLensHasAspheres && s.kind.x == FL_SURFACE_ASPHERE) {
        float p = r2;
        for (int i = 0; i < 4; ++i, p *= r2) z += s.asphere0[i] * p;
        for (int i = 0; i < 4; ++i, p *= r2) z += s.asphere1[i] * p;
        if (kExtendedBlocks > 0 && s.extended.y > 0.0) {
            float rho2 = r2 * s.extended.x * s.extended.x;
            z += extendedPolynomial(s, s.extended.z == 1.0 ? sqrt(rho2) : rho2, false);
        }
    }
    return z;
}

// d sag / d r, divided by r (finite at r = 0, except for an odd asphere's rho^1 term, a cone: there r is
// kept above 1e-12 R, so that the normal (-k x, -k y, 1) stays finite and tends to the cone's).
float sagSlopeOverR(FlareSurface s, float r2) {
    float c = s.geometry.y;
    float k = kLensHasAspheres && s.kind.x == FL_SURFACE_ASPHERE ? s.geometry.z : 0.0;
    float root = 1.0 - (1.0 + k) * c * c * r2;
    float slope = root > 0.0 ? c / sqrt(root) : 1e30;
    if (kLensHasAspheres && s.kind.x == FL_SURFACE_ASPHERE) {
        float p = 1.0; // d/dr a_i r^(2i) / r = 2i a_i r^(2i-2)
        for (int i = 0; i < 4; ++i, p *= r2) slope += 2.0 * float(i + 1) * s.asphere0[i] * p;
        for (int i = 0; i < 4; ++i, p *= r2) slope += 2.0 * float(i + 5) * s.asphere1[i] * p;
        if (kExtendedBlocks > 0 && s.extended.y > 0.0) {
            float invR = s.extended.x;
            float rho2 = r2 * invR * invR;
            if (s.extended.z == 1.0) {
                // d/dr sum A_i rho^i / r = (sum i A_i rho^(i-1)) / (R r)
                float rho = max(sqrt(rho2), 1e-12);
                slope += extendedPolynomial(s, rho, true) * invR * invR / rho;
            } else {
                // d/dr sum A_i rho^(2i) / r = 2 (sum i A_i rho^(2i-2)) / R^2
                slope += 2.0 * extendedPolynomial(s, rho2, true) * invR * invR;
            }
        }
    }
    return slope;
}

// v (of length near 1) scaled to length 1 to second order: one Newton step of 1 / sqrt(|v|^2) from 1, without
// the square root and division of normalize(), each several multiplies' cost on llvmpipe. For the refracted and
// reflected directions and a sphere's normal, which are of unit length but for rounding (a few 1e-7).
vec3 renormalized(vec3 v) { return v * (1.5 - 0.5 * dot(v, v)); }

// Ray against the sphere of curvature c (1 / c: invC) through the local origin; the root of optics/trace.cpp's rule.
// In curvature form (c |p + t d|^2 - 2 (p_z + t d_z) = 0) so that flat-ish surfaces stay exact in float. A plane
// (|c| < 1e-9) takes the near root C / q, which for c = 0 is -p_z / d_z bit for bit (C = -2 p_z, q = 2 d_z).
// Without branches: llvmpipe runs both sides of each under a mask, so a select costs less than a branch.
bool intersectSphere(float c, float invC, vec3 p, vec3 d, out float t) {
    float B = c * dot(p, d) - d.z;
    float C = c * dot(p, p) - 2.0 * p.z;
    float disc = B * B - c * C;
    float q = -B - (B >= 0.0 ? 1.0 : -1.0) * sqrt(max(disc, 0.0));
    // Roots: C / q (finite as c -> 0: the vertex cap) and q / c.
    float tNear = q != 0.0 ? C / q : 0.0;
    float tFar = q * invC;
    bool planar = abs(c) < 1e-9;
    bool closer = (d.z > 0.0) != (c < 0.0);
    t = planar ? tNear : closer ? min(tNear, tFar) : max(tNear, tFar);
    return planar ? d.z != 0.0 : disc >= 0.0;
}

// z(t) - sag(r(t)) of an asphere along the ray and its derivative, and the sag's slope over r there (k: the
// normal is (-k x, -k y, 1)); false outside the conic's domain.
bool asphereResidual(FlareSurface s, vec3 p, vec3 d, float t, out float f, out float df, out float k) {
    vec3 q = p + t * d;
    float r2 = dot(q.xy, q.xy);
    float sag = sagOf(s, r2);
    k = sagSlopeOverR(s, r2);
    f = q.z - sag;
    df = d.z - k * dot(q.xy, d.xy);
    return sag < 1e29 && df != 0.0 && !isnan(df) && !isinf(df);
}

// `alive`: false for a ray already dead, which an asphere's Newton iteration leaves out (it loops while any lane
// has not converged, and a dead ray's values are anything).
bool intersectSurface(FlareSurface s, vec3 pWorld, vec3 d, bool alive, out float t, out vec3 normal) {
    vec3 p = pWorld - vec3(0.0, 0.0, s.geometry.x);
    uint kind = uint(s.kind.x);
    // A flat surface and the stop: the plane, through the sphere's formula with c = 0 (its normal (0, 0, 1)).
    float c = kind == FL_SURFACE_FLAT || kind == FL_SURFACE_STOP ? 0.0 : s.geometry.y;
    bool hit = intersectSphere(c, s.kind.w, p, d, t);
    vec3 h = p + t * d;
    // |n|^2 = 1 + c (c |h|^2 - 2 h_z): 1 on the sphere, and h is on it to its rounding (c |h|^2 - 2 h_z, twice the
    // distance from the sphere, about 1e-6 mm), so |n| is 1 to some 1e-7 without a renormalisation, which was a
    // fifteenth of the estimating trace on llvmpipe (60 -> 56 ms; the images' L1 against the reference the same).
    normal = vec3(-c * h.x, -c * h.y, 1.0 - c * h.z);
    if (!kLensHasAspheres || kind != FL_SURFACE_ASPHERE || !alive) return hit;
    // Aspheres (even, extended, odd): Newton on z(t) - sag(r(t)) from the base sphere or, for a flat base, the
    // vertex plane (bounded iterations, as the CPU tracer).
    if (!hit) {
        if (d.z == 0.0) return false;
        t = -p.z / d.z;
    }
    // An extended asphere's polynomial is a sum of large terms of both signs (a patent's A3..A20 reach some
    // 100 mm each at the rim and cancel to the sag): in float z - sag is known to about 1e-5 mm only, so its
    // Newton stops at 1e-4 mm (0.1 um along the ray) instead of chasing rounding, and backtracks (halves a
    // step that does not reduce |f|, as the CPU tracer: across an odd asphere's cone tip, or outside the
    // clear aperture) above that. Other aspheres keep their tolerance and plain Newton, bit for bit.
    // At most 24 Newton steps, each halved at most 12 times. One residual a pass of the loop (the start, then
    // every step tried: a halving is a pass of its own), and the normal from the last one's slope: llvmpipe
    // runs this code under a mask at every surface of the path, asphere or not, and a pass with no lane left
    // costs one residual where the nested loops cost four and the normal a fifth (the same sequence of values,
    // bit for bit).
    bool extended = s.extended.y > 0.0;
    float floorMm = extended ? 1e-4 : 0.0;
    float f = 0.0, df = 1.0, step = 0.0; // the accepted point's residual and derivative; the step tried from it
    int steps = 0, halvings = 0;
    for (int pass = 0; pass < 1 + 24 * 13; ++pass) {
        float tTried = t - step;
        float fTried, dfTried, k;
        if (!asphereResidual(s, p, d, tTried, fTried, dfTried, k)) return false;
        if (pass > 0 && extended && halvings < 12 && abs(fTried) > abs(f) && abs(f) > floorMm) {
            step *= 0.5;
            ++halvings;
            continue;
        }
        t = tTried;
        f = fTried;
        df = dfTried;
        if (pass > 0 && abs(step) < max(1e-6 * max(1.0, abs(t)), floorMm)) {
            vec3 h = p + t * d;
            normal = normalize(vec3(-k * h.x, -k * h.y, 1.0));
            return true;
        }
        if (pass > 0 && ++steps == 24) return false;
        step = f / df;
        halvings = 0;
    }
    return false;
}

// The ray's new direction o at unit normal nIn: the mirror direction where `reflects`, else Snell with eta =
// n1 / n2; false at total internal reflection (o is then meaningless). Both are d scaled plus the normal
// turned to face the ray scaled (the mirror's: d + 2 cos(i) n), so one formula and one renormalisation serve
// both (llvmpipe computes every side of a select).
bool redirectRay(vec3 d, vec3 nIn, float eta, bool reflects, out vec3 o) {
    float cosI = -dot(nIn, d);
    vec3 n = cosI < 0.0 ? -nIn : nIn;
    cosI = abs(cosI);
    float sin2T = eta * eta * (1.0 - cosI * cosI);
    float alongN = reflects ? 2.0 * cosI : eta * cosI - sqrt(max(1.0 - sin2T, 0.0));
    o = renormalized((reflects ? 1.0 : eta) * d + alongN * n); // unit for unit d and n
    return reflects || sin2T <= 1.0;
}

float surfaceReflectance(uint w, uint s, bool fromImageSide, float cosI) {
    const uint K = FL_FLARE_REFLECTANCE_SAMPLES;
    uint base = ((w * header.counts.x + s) * 2u + (fromImageSide ? 1u : 0u)) * K;
    float f = clamp(cosI, 0.0, 1.0) * float(K - 1);
    uint i = min(uint(f), K - 2u);
    if (kReflectanceHalf) {
        uint e0 = base + i, e1 = e0 + 1u;
        uint w0 = reflectanceHalf[e0 / 8u][(e0 / 2u) % 4u], w1 = reflectanceHalf[e1 / 8u][(e1 / 2u) % 4u];
        vec2 h0 = unpackHalf2x16(w0), h1 = unpackHalf2x16(w1);
        return mix((e0 & 1u) != 0u ? h0.y : h0.x, (e1 & 1u) != 0u ? h1.y : h1.x, f - float(i));
    }
    return mix(reflectance[base + i], reflectance[base + i + 1u], f - float(i));
}

struct TraceState {
    vec3 p, d;
    float reldist2, throughput, apertureWorst; // reldist2: the square of the max relative radius
    float spectralThroughput[FL_FLARE_MAX_WAVELENGTHS]; // kSpectral: every wavelength's along this path
    vec2 stop[3];
    uint crossings;
    bool alive;
};

// One surface of the path, without branches: llvmpipe runs both sides of every branch under a mask whether or
// not a lane takes it, and each masked write costs a load, a select and a store, so the step computes what
// every case needs and selects. A ray that died goes on being computed (its values are never read: the vertex
// is written as dead) and its table indices stay in range (surfaceReflectance clamps them).
void traceStep(inout TraceState st, uint w, uint si, bool reflectHere) {
    FlareSurface s = surfaces[si];
    float t;
    vec3 n;
    // The pilot round (no throughput) only asks where rays pass: a ray already outside twice a clear aperture
    // cannot, and takes an asphere's base sphere instead of its Newton iteration (past the clear aperture an
    // extended polynomial grows fast and the iteration is slow to converge: the Sigma 14-24mm's pilot 594 ->
    // 426-431 ms).
    bool exact = kThroughput || st.reldist2 <= 4.0;
    bool hit = intersectSurface(s, st.p, st.d, st.alive && exact, t, n);
    st.alive = st.alive && hit && !isnan(t);
    st.p += t * st.d;
    // The stop: its crossing recorded (the aperture is looked up once the path is done, in traceGhost: a texture
    // fetch inside the surface loop costs every step on llvmpipe), by selects, not an indexed store (llvmpipe
    // stores to a dynamically indexed local array lane by lane). Nothing else happens there.
    bool atStop = uint(s.kind.x) == FL_SURFACE_STOP;
    vec2 c = st.p.xy * s.kind.z;
    st.stop[0] = atStop && st.crossings == 0u ? c : st.stop[0];
    st.stop[1] = atStop && st.crossings == 1u ? c : st.stop[1];
    st.stop[2] = atStop && st.crossings == 2u ? c : st.stop[2];
    st.crossings += atStop ? 1u : 0u;
    // The max relative radius, squared (its root once, at the end).
    st.reldist2 = atStop ? st.reldist2 : max(st.reldist2, dot(st.p.xy, st.p.xy) * (s.kind.z * s.kind.z));
    bool forward = st.d.z > 0.0;
    vec4 ior = iors[w * header.counts.x + si]; // before, after, before / after, after / before
    float cosI = abs(dot(n, st.d));
    // A refraction between equal media changes nothing unless the surface is coated (its reflectance).
    bool acts = !atStop && (reflectHere || ior.x != ior.y || s.kind.y != 0.0);
    // One table lookup for either case; the spectral trace looks up every wavelength's (the path's own among
    // them: traceGhost takes its throughput from there).
    float r = kThroughput && !kSpectral ? surfaceReflectance(w, si, !forward, cosI) : 0.0;
    if (kSpectral)
        for (uint k = 0u; k < kWavelengths; ++k) {
            float rk = surfaceReflectance(k, si, !forward, cosI);
            st.spectralThroughput[k] *= acts ? (reflectHere ? rk : 1.0 - rk) : 1.0;
        }
    vec3 o;
    bool redirected = redirectRay(st.d, n, forward ? ior.z : ior.w, reflectHere, o);
    st.alive = st.alive && (!acts || redirected); // total internal reflection ends the ray
    st.throughput *= acts ? (reflectHere ? r : 1.0 - r) : 1.0;
    st.d = acts ? o : st.d;
}

// The coarse grids' layout: per ghost its K wavelengths, G x G vertices each (G the pilot's grid, the most the
// estimating round uses), then for every ghost the turned light's grid of the sun's disc (flareTurnedLight:
// the middle wavelength at the estimating grid's even vertices, FL_FLARE_TURNED_SIDE(G) squared a ghost).
uint coarseBase(uint ghost, uint w) { return (ghost * header.counts.z + w) * frame.pilotGrid * frame.pilotGrid; }
uint turnedBase(uint ghost) {
    uint side = FL_FLARE_TURNED_SIDE(frame.pilotGrid);
    return header.counts.y * header.counts.z * frame.pilotGrid * frame.pilotGrid + ghost * side * side;
}
// How far the light is turned for the sun's disc (radians): the disc's radius, at least 0.2 degrees so that the
// coarse grid's centroids move by more than their rounding.
float flareTurnAngle() { return max(frame.sunRadiusRad, 0.0035); }
// The direction perpendicular to the light in the plane of the light and the axis, away from the axis (+x
// for a light along the axis): the light turned that way by flareTurnAngle gives the ghost's radial motion.
vec3 flareRadialTurn(vec3 l) {
    vec2 away = length(l.xy) > 1e-6 ? normalize(l.xy) : vec2(1.0, 0.0);
    return normalize(vec3(away * l.z, -length(l.xy)));
}
vec3 flareTurnedLight() {
    vec3 l = frame.lightDirection.xyz;
    return normalize(l + tan(flareTurnAngle()) * flareRadialTurn(l));
}

TraceState traceStart(vec2 entrance, vec3 light) {
    TraceState st;
    st.p = vec3(entrance, header.entranceZ);
    st.d = light;
    st.reldist2 = 0.0;
    st.throughput = 1.0;
    if (kSpectral)
        for (uint k = 0u; k < kWavelengths; ++k) st.spectralThroughput[k] = 1.0;
    st.apertureWorst = -1e3;
    st.stop[0] = st.stop[1] = st.stop[2] = vec2(0.0);
    st.crossings = 0u;
    st.alive = true;
    return st;
}

// From the last surface to the sensor, the stop's aperture looked up, the vertex made. kSpectral: every
// wavelength's throughput written to spectral[] from spectralOut on (0 where the ray failed) when `store`.
FlareVertex traceEnd(TraceState st, uint w, uint spectralOut, bool store) {
    if (st.alive && st.d.z > 0.0) st.p += ((header.sensorZ - st.p.z) / st.d.z) * st.d;
    else st.alive = false;
    if (kSpectral) st.throughput = st.spectralThroughput[w];
    if (st.crossings == 1u) st.stop[1] = st.stop[2] = st.stop[0];
    if (st.crossings == 0u) st.apertureWorst = -1.0;
    else st.apertureWorst = flareStopSdf(apertureSdf, vec4(st.stop[0], st.stop[1]), st.stop[2], st.crossings > 1u);
    FlareVertex v;
    bool ok = st.alive && !isnan(st.p.x) && !isnan(st.p.y) && !isinf(st.p.x) && !isinf(st.p.y) &&
              !isnan(st.throughput) && abs(st.p.x) < 1e6 && abs(st.p.y) < 1e6;
    v.sensor = ok ? vec4(st.p.xy, sqrt(st.reldist2), 1.0) : vec4(0.0);
    v.stopA = ok ? vec4(st.stop[0], st.stop[1]) : vec4(0.0);
    v.stopB = ok ? vec4(st.stop[2], st.throughput, st.apertureWorst) : vec4(0.0, 0.0, 0.0, 1e3);
    if (kSpectral && store)
        for (uint k = 0u; k < kWavelengths; ++k) {
            float t = st.spectralThroughput[k];
            spectral[spectralOut + k] = ok && !isnan(t) ? t : 0.0;
        }
    return v;
}

// A ghost's path (b < a): surfaces 0..a (reflecting at a), a-1..b (reflecting at b), b+1..last, written once:
// its length, its k-th surface and whether it reflects there. One loop over k (not one per leg) also keeps each
// inlined surface step to one copy.
uint ghostPathLength(uint a, uint b) { return header.counts.x + 2u * (a - b); }
uint ghostPathSurface(uint k, uint a, uint b) { return k <= a ? k : k <= 2u * a - b ? 2u * a - k : k - 2u * (a - b); }
bool ghostPathReflects(uint k, uint a, uint b) { return k == a || k == 2u * a - b; }

// Traces ghost's path, then to the sensor, the light travelling along `light`.
FlareVertex traceGhost(uint ghost, uint w, vec2 entrance, vec3 light, uint spectralOut) {
    TraceState st = traceStart(entrance, light);
    uint a = ghosts[ghost].ids.x, b = ghosts[ghost].ids.y;
    for (uint k = 0u; k < ghostPathLength(a, b) && st.alive; ++k)
        traceStep(st, w, ghostPathSurface(k, a, b), ghostPathReflects(k, a, b));
    return traceEnd(st, w, spectralOut, true);
}

// Two rays of one ghost's path (their wavelengths and lights may differ) in the same loops: the path's bounds,
// the surface's loads and the loops' bookkeeping are shared, and the two chains of dependent steps overlap
// (the pilot round on llvmpipe 74 -> 66-70 ms against one ray an invocation). The loop ends once neither ray
// is alive (a ray that missed a surface or was reflected totally is written dead whatever follows): llvmpipe
// runs a loop until the last lane of its SIMD group leaves it, so this pays where whole groups die, as over the
// pilot round's full entrance box (its trace 58 -> 18 ms on the Nikon 28-75mm at 10 degrees). The second ray's
// spectral throughputs are stored when store1.
void traceGhostPair(uint ghost, uint w0, uint w1, vec2 entrance0, vec2 entrance1, vec3 light0, vec3 light1,
                    uint spectralOut0, uint spectralOut1, bool store1, out FlareVertex v0, out FlareVertex v1) {
    TraceState s0 = traceStart(entrance0, light0), s1 = traceStart(entrance1, light1);
    uint a = ghosts[ghost].ids.x, b = ghosts[ghost].ids.y;
    for (uint k = 0u; k < ghostPathLength(a, b) && (s0.alive || s1.alive); ++k) {
        uint s = ghostPathSurface(k, a, b);
        bool reflects = ghostPathReflects(k, a, b);
        traceStep(s0, w0, s, reflects);
        traceStep(s1, w1, s, reflects);
    }
    v0 = traceEnd(s0, w0, spectralOut0, true);
    v1 = traceEnd(s1, w1, spectralOut1, store1);
}

// How far a traced vertex is from passing every aperture (< 0: it passes, flare_plan.comp's pilot): the worse of
// the relative radius over 1 and the stop's SDF (stop radii); 1e30 for a ray that missed.
float missBy(FlareVertex v) { return v.sensor.w > 0.5 ? max(v.sensor.z - 1.0, v.stopB.w) : 1e30; }
// The pilot round's vertices hold their miss alone, in their first word (llvmpipe stores a storage buffer lane
// by lane, and the whole vertex cost 9 of the round's 67 ms): written by flare_trace.comp's pilotMain, read by
// flare_plan.comp's pilot, and by nothing else (the estimating round writes whole vertices over them).
void storePilotMiss(uint vertex, float miss) { vertices[vertex].sensor.x = miss; }
float pilotMiss(uint vertex) { return vertices[vertex].sensor.x; }

// Signed area of the grid quad p00 p10 p11 p01: half the cross product of its diagonals (exact).
float signedQuadArea(vec2 p00, vec2 p10, vec2 p01, vec2 p11) {
    vec2 d1 = p11 - p00, d2 = p01 - p10;
    return 0.5 * (d1.x * d2.y - d1.y * d2.x);
}

// The half-axes (longer, shorter) of the ellipse of covariance (xx, xy, yy): the square roots of its eigenvalues.
vec2 flareEllipseHalfAxes(float xx, float xy, float yy) {
    float half_ = 0.5 * (xx + yy);
    float root = sqrt(max(0.0, half_ * half_ - (xx * yy - xy * xy)));
    return sqrt(max(vec2(0.0), vec2(half_ + root, half_ - root)));
}

bool vertexPasses(FlareVertex v) { return v.sensor.w > 0.5 && v.sensor.z < 1.0 && v.stopB.w < 0.0; }

#endif
