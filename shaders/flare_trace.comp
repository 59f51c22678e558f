#version 460
// Trace pass: one invocation per grid vertex. Mode 0 (pilot): every ghost at its middle wavelength on a G x G
// grid over the full entrance box. Mode 2 (coarse): every (ghost, wavelength) on a G x G grid over the ghost's
// pilot box (the estimating grid, FlareFrame.estimateGrid), and with the sun's disc (FlareFrame.sunRadiusRad > 0) the
// middle wavelength again with the light turned away from the axis at its even vertices (turnedBase). Mode 1 (fine): the compacted items of the plan pass, each on its own box and grid,
// found by binary search on their first vertex, in two dispatches: the one-path ghosts' (kSpectral) and the others'.
#extension GL_GOOGLE_include_directive : require
#include "flare_common.h"

layout(local_size_x = FL_FLARE_GROUP) in;
layout(push_constant) uniform Push { FlarePush push; };

void main() {
    uint v = globalInvocation();
    uint ghost, w, n, first;
    uint out_ = v; // where the vertex is written
    vec4 box;
    vec3 light = frame.lightDirection.xyz;
    float steps = 0.0; // > 0: the grid's steps across its box (the turned light's: half its estimating grid's)
    if (push.args.x != 1u) { // the coarse grids: 0 over the full entrance box, 2 over each ghost's pilot box
        n = push.args.x == 0u ? frame.pilotGrid : frame.estimateGrid;
        uint perItem = n * n;
        uint item = v / perItem;
        uint K = header.counts.z;
        if (push.args.x == 0u) {
            // The pilot traces the middle wavelength alone (one item a ghost), written where the coarse grids'
            // layout (ghost, wavelength) keeps it: it only finds where the bundle passes, and dispersion moves
            // that by a fraction of a coarse cell, which the pilot box's margin covers.
            if (item >= header.counts.y) return;
            ghost = item;
            w = K / 2u;
            first = item * perItem;
            out_ = coarseBase(ghost, w) + (v - first);
        } else {
            uint grids = header.counts.y * K * perItem; // then the turned light's grids (turnedBase)
            if (v < grids) {
                ghost = item / K;
                w = item % K;
                first = item * perItem;
                out_ = coarseBase(ghost, w) + (v - first);
            } else {
                // The turned light: the even vertices of the ghost's estimating grid (a grid of `side`, twice the
                // spacing), the middle wavelength.
                uint side = FL_FLARE_TURNED_SIDE(n), u = v - grids;
                ghost = u / (side * side);
                if (frame.sunRadiusRad <= 0.0 || ghost >= header.counts.y) return;
                w = K / 2u;
                first = v - u % (side * side);
                out_ = turnedBase(ghost) + u % (side * side);
                light = flareTurnedLight();
                steps = 0.5 * float(n - 1u);
                n = side;
            }
        }
        box = push.args.x == 0u ? frame.fullBox : plans[ghost].box;
        if (!(box.x < box.z && box.y < box.w)) { // the pilot found nothing: no ray to trace
            vertices[out_] = FlareVertex(vec4(0.0), vec4(0.0), vec4(0.0));
            return;
        }
    } else {
        // The spectral pipeline traces the one-path ghosts' vertices, the other the rest (FlareCounters.ranges).
        if (!kSpectral) v += counters.ranges.x;
        if (v >= (kSpectral ? counters.ranges.x : counters.counts.y)) return;
        out_ = v;
        FlareItem it = items[flareItemOfVertex(v)];
        ghost = it.ids.x;
        w = it.ids.y;
        n = it.ids.z;
        first = it.ids.w;
        box = it.box;
        // The fold counts are of this trace (the area pass adds them): cleared here, not only by a new plan, so
        // that over a kept plan they do not add up from frame to frame (the splat's centre sampling reads them).
        if (v == first) plans[ghost].grid.w = 0u;
        if (v == 0u) counters.misc.y = 0u;
    }
    uint local = v - first;
    uint i = local % n, j = local / n;
    vec2 f = vec2(float(i), float(j)) / (steps > 0.0 ? steps : float(n - 1u));
    vec2 entrance = mix(box.xy, box.zw, f);
    vertices[out_] = traceGhost(ghost, w, entrance, light, v * kWavelengths); // the one call: llvmpipe would pay for two
}
