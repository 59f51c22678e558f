#version 460
// Trace pass: one invocation per grid vertex. Mode 0 (pilot): every ghost at its middle wavelength on a G x G
// grid over the full entrance box. Modes 2 and 4 (the estimating round, FlareFrame.estimateGrid over each ghost's
// pilot box), in the coarse grids' layout (ghost, wavelength; coarseBase): mode 2 (the kSpectral pipeline) the
// middle wavelength at every vertex, carrying every wavelength's throughput, which it writes as the other
// wavelengths' vertices wherever they are not traced themselves (their geometry the middle one's); mode 4 the
// other wavelengths at the even vertices (every other one each way: what the plan measures the dispersion on)
// and, with the sun's disc (FlareFrame.sunRadiusRad > 0), the middle wavelength again with the light turned away
// from the axis at the same vertices (turnedBase). Mode 1 (fine): the compacted items of the plan pass, each on
// its own box and grid, found by binary search on their first vertex, in two dispatches: the one-path ghosts'
// (kSpectral, writing every wavelength's throughput to spectral[]) and the others'.
#extension GL_GOOGLE_include_directive : require
#include "flare_common.h"

layout(local_size_x = FL_FLARE_GROUP) in;
layout(push_constant) uniform Push { FlarePush push; };

// The other wavelengths' vertices at a vertex of the middle wavelength's estimating grid that they do not trace
// themselves (not an even vertex): the middle one's geometry with each wavelength's own throughput.
void writeOtherWavelengths(uint ghost, uint local, uint i, uint j, FlareVertex middle,
                           float throughput[FL_FLARE_MAX_WAVELENGTHS]) {
    if ((i % 2u) == 0u && (j % 2u) == 0u) return; // traced by mode 4
    for (uint k = 0u; k < kWavelengths; ++k) {
        if (k == kWavelengths / 2u) continue;
        FlareVertex v = middle;
        v.stopB.z = middle.sensor.w > 0.5 ? throughput[k] : 0.0;
        vertices[coarseBase(ghost, k) + local] = v;
    }
}

void main() {
    uint v = globalInvocation();
    uint mode = push.args.x;
    uint ghost, w, n, first;
    uint out_ = v; // where the vertex is written
    vec4 box;
    vec3 light = frame.lightDirection.xyz;
    float steps = 0.0; // > 0: the grid's steps across its box (the even vertices': half their estimating grid's)
    uint K = header.counts.z;
    if (mode != 1u) { // the coarse grids: 0 over the full entrance box, 2 and 4 over each ghost's pilot box
        n = mode == 0u ? frame.pilotGrid : frame.estimateGrid;
        uint perItem = n * n;
        uint side = FL_FLARE_TURNED_SIDE(n);
        if (mode == 0u || mode == 2u) {
            // The pilot traces the middle wavelength alone (one item a ghost), written where the coarse grids'
            // layout keeps it: it only finds where the bundle passes, and dispersion moves that by a fraction of
            // a coarse cell, which the pilot box's margin covers. Mode 2 traces it again over the pilot box.
            ghost = v / perItem;
            if (ghost >= header.counts.y) return;
            w = K / 2u;
            first = ghost * perItem;
            out_ = coarseBase(ghost, w) + (v - first);
        } else {
            // Mode 4: the other wavelengths' even vertices (a grid of `side`, twice the spacing), then the turned
            // light's at the same vertices.
            uint others = K - 1u, u = v;
            if (u < header.counts.y * others * side * side) {
                ghost = u / (others * side * side);
                uint r = u % (others * side * side), e = r % (side * side), wi = r / (side * side);
                w = wi < K / 2u ? wi : wi + 1u;
                uint i = 2u * (e % side), j = 2u * (e / side);
                out_ = coarseBase(ghost, w) + j * n + i;
            } else {
                u -= header.counts.y * others * side * side;
                ghost = u / (side * side);
                if (frame.sunRadiusRad <= 0.0 || ghost >= header.counts.y) return;
                w = K / 2u;
                out_ = turnedBase(ghost) + u % (side * side);
                light = flareTurnedLight();
            }
            first = v - u % (side * side);
            steps = 0.5 * float(n - 1u);
            n = side;
        }
        box = mode == 0u ? frame.fullBox : plans[ghost].box;
        if (!(box.x < box.z && box.y < box.w)) { // the pilot found nothing: no ray to trace
            FlareVertex none = FlareVertex(vec4(0.0), vec4(0.0), vec4(0.0));
            vertices[out_] = none;
            if (kSpectral && mode == 2u) {
                float zero[FL_FLARE_MAX_WAVELENGTHS];
                for (uint k = 0u; k < kWavelengths; ++k) zero[k] = 0.0;
                uint local = v - first;
                writeOtherWavelengths(ghost, local, local % n, local / n, none, zero);
            }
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
    }
    uint local = v - first;
    uint i = local % n, j = local / n;
    vec2 f = vec2(float(i), float(j)) / (steps > 0.0 ? steps : float(n - 1u));
    vec2 entrance = mix(box.xy, box.zw, f);
    float throughput[FL_FLARE_MAX_WAVELENGTHS];
    FlareVertex traced = traceGhost(ghost, w, entrance, light, throughput); // the one call: llvmpipe would pay for two
    vertices[out_] = traced;
    if (kSpectral) {
        if (mode == 2u) {
            writeOtherWavelengths(ghost, local, i, j, traced, throughput);
        } else {
            for (uint k = 0u; k < kWavelengths; ++k) spectral[v * kWavelengths + k] = throughput[k];
        }
    }
}
