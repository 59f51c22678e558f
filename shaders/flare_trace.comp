#version 460
// Trace pass: one invocation per two grid vertices (traceGhostPair: two rays of a ghost in the same loops).
// Mode 0 (pilot, the pipeline without throughput): every ghost at its middle wavelength on a G x G grid over
// the full entrance box, each ray written as how far it is from passing (pilotMain). Mode 2 (coarse): every
// (ghost, wavelength) on a G x G grid over the ghost's pilot box (the estimating grid,
// FlareFrame.estimateGrid), and with the sun's disc (FlareFrame.sunRadiusRad > 0) the middle wavelength again
// with the light turned away from the axis at its even vertices (turnedBase). Mode 1 (fine): the compacted
// items of the plan pass, each on its own box and grid, found from the allocation's block table, in two
// dispatches: the one-path ghosts' (kSpectral) and the others'.
#extension GL_GOOGLE_include_directive : require
#include "flare_common.h"

layout(local_size_x = FL_FLARE_GROUP) in;
layout(push_constant) uniform Push { FlarePush push; };

// One vertex's ray: `exists` when there is a vertex v to write, `traced` when it has a ray (the pilot may have
// found no box: the vertex is written dead).
struct TraceJob {
    uint ghost, w, out_;
    vec2 entrance;
    vec3 light;
    bool exists, traced;
};

// The job of vertex v (mode 1: of the fine vertices; itemHint: v's item when the caller knows it, else kNone).
TraceJob jobOf(uint v, uint itemHint) {
    TraceJob job;
    job.ghost = 0u;
    job.w = 0u;
    job.out_ = v; // where the vertex is written
    job.entrance = vec2(0.0);
    job.light = frame.lightDirection.xyz;
    job.exists = false;
    job.traced = false;
    uint n, first;
    vec4 box;
    float steps = 0.0; // > 0: the grid's steps across its box (the turned light's: half its estimating grid's)
    if (push.args.x == 2u) { // the estimating round's grids, over each ghost's pilot box
        n = frame.estimateGrid;
        uint perItem = n * n;
        uint item = v / perItem;
        uint K = header.counts.z;
        uint grids = header.counts.y * K * perItem; // then the turned light's grids (turnedBase)
        if (v < grids) {
            job.ghost = item / K;
            job.w = item % K;
            first = item * perItem;
            job.out_ = coarseBase(job.ghost, job.w) + (v - first);
        } else {
            // The turned light: the even vertices of the ghost's estimating grid (a grid of `side`, twice the
            // spacing), the middle wavelength.
            uint side = FL_FLARE_TURNED_SIDE(n), u = v - grids;
            job.ghost = u / (side * side);
            if (frame.sunRadiusRad <= 0.0 || job.ghost >= header.counts.y) return job;
            job.w = K / 2u;
            first = v - u % (side * side);
            job.out_ = turnedBase(job.ghost) + u % (side * side);
            job.light = flareTurnedLight();
            steps = 0.5 * float(n - 1u);
            n = side;
        }
        box = plans[job.ghost].box;
        job.exists = true;
        if (!(box.x < box.z && box.y < box.w)) return job; // the pilot found nothing: no ray to trace
    } else {
        // The spectral pipeline traces the one-path ghosts' vertices, the other the rest (FlareCounters.ranges).
        if (v >= (kSpectral ? counters.ranges.x : counters.counts.y)) return job;
        FlareItem it = items[itemHint != kNone ? itemHint : flareItemOfVertex(v)];
        job.ghost = it.ids.x;
        job.w = it.ids.y;
        n = it.ids.z;
        first = it.ids.w;
        box = it.box;
        // A kept plan's box moved with the sun: its centroid a t / |t| at the plan, a + da/d|t| (|t| - |t_plan|)
        // along this frame's azimuth now (flare_plan.comp estimate).
        vec2 t = frame.lightDirection.xy / frame.lightDirection.z, tPlan = frame.planTan.xy;
        float r = length(t), rPlan = length(tPlan);
        if (frame.shiftPlanBoxes != 0u && plans[job.ghost].paths.y != 0u && r > 1e-4 && rPlan > 1e-4) {
            vec4 e = plans[job.ghost].extent; // y: da/d|t|, z: a at the plan
            vec2 move = (e.z + e.y * (r - rPlan)) * (t / r) - e.z * (tPlan / rPlan);
            box += vec4(move, move);
        }
        job.exists = true;
        // The fold counts are of this trace (the area pass adds them): cleared here, not only by a new plan, so
        // that over a kept plan they do not add up from frame to frame (the splat's centre sampling reads them).
        if (v == first) plans[job.ghost].grid.w = 0u;
        if (v == 0u) counters.misc.y = 0u;
    }
    uint local = v - first;
    uint i = local % n, j = local / n;
    vec2 f = vec2(float(i), float(j)) / (steps > 0.0 ? steps : float(n - 1u));
    job.entrance = mix(box.xy, box.zw, f);
    job.traced = true;
    return job;
}

// The pilot round (mode 0): vertices 2p and 2p + 1 of a ghost's G x G grid over the full entrance box (the
// renderer dispatches (G * G + 1) / 2 invocations a ghost, so that a pair never spans two ghosts), at the
// ghost's middle wavelength (it only finds where the bundle passes, and dispersion moves that by a fraction
// of a coarse cell, which the pilot box's margin covers), written where the coarse grids' layout (ghost,
// wavelength) keeps them, each as how far its ray is from passing (storePilotMiss).
void pilotMain() {
    uint n = frame.pilotGrid, perItem = n * n, pairs = (perItem + 1u) / 2u;
    uint ghost = globalInvocation() / pairs;
    if (ghost >= header.counts.y) return;
    uint local0 = 2u * (globalInvocation() - ghost * pairs), local1 = min(local0 + 1u, perItem - 1u);
    vec4 box = frame.fullBox;
    float spacing = float(n - 1u);
    vec2 e0 = mix(box.xy, box.zw, vec2(float(local0 % n), float(local0 / n)) / spacing);
    vec2 e1 = mix(box.xy, box.zw, vec2(float(local1 % n), float(local1 / n)) / spacing);
    uint w = header.counts.z / 2u;
    vec3 light = frame.lightDirection.xyz;
    FlareVertex r0, r1;
    traceGhostPair(ghost, w, w, e0, e1, light, light, 0u, 0u, false, r0, r1);
    uint base = coarseBase(ghost, w);
    storePilotMiss(base + local0, missBy(r0));
    storePilotMiss(base + local1, missBy(r1)); // an odd grid's last pair: the same ray twice
}

void main() {
    if (!kThroughput) {
        pilotMain();
        return;
    }
    uint v0 = 2u * globalInvocation();
    uint hint0 = kNone, hint1 = kNone;
    if (push.args.x == 1u) {
        if (!kSpectral) v0 += counters.ranges.x;
        // One item search for both vertices: items are contiguous, so v0 + 1 is in v0's item or the next.
        if (v0 < counters.counts.y) {
            hint0 = flareItemOfVertex(v0);
            uint n = items[hint0].ids.z;
            hint1 = v0 + 1u < items[hint0].ids.w + n * n ? hint0 : min(hint0 + 1u, counters.counts.x - 1u);
        }
    }
    TraceJob j0 = jobOf(v0, hint0), j1 = jobOf(v0 + 1u, hint1);
    // The two rays share the loops where they share the ghost's path; the second is traced on its own where it
    // does not (at most once an item, where its vertex count is odd).
    bool together = j0.traced && j1.traced && j1.ghost == j0.ghost;
    FlareVertex dead = FlareVertex(vec4(0.0), vec4(0.0), vec4(0.0));
    FlareVertex r0 = dead, r1 = dead;
    if (j0.traced)
        traceGhostPair(j0.ghost, j0.w, together ? j1.w : j0.w, j0.entrance, together ? j1.entrance : j0.entrance,
                       j0.light, together ? j1.light : j0.light, v0 * kWavelengths, (v0 + 1u) * kWavelengths,
                       together, r0, r1);
    if (j1.traced && !together) r1 = traceGhost(j1.ghost, j1.w, j1.entrance, j1.light, (v0 + 1u) * kWavelengths);
    if (j0.exists) vertices[j0.out_] = r0;
    if (j1.exists) vertices[j1.out_] = r1;
}
