#version 460
// Plan pass, part 2 (one invocation, serial and so deterministic): culling, vertex allocation, the
// compacted item list, the indirect dispatch of the fine trace and area passes, and the indirect draws.
// Culling keeps the promise the threshold makes: the ghosts culled are the dimmest ones whose peaks
// (estimated in display units) sum to at most the threshold, so no pixel changes by more than that.
#extension GL_GOOGLE_include_directive : require
#include "flare_common.h"

layout(local_size_x = 1) in;

uint lowerGrid(uint n) {
    uint best = 0u;
    for (uint k = 0u; k < FL_FLARE_GRID_SIZES; ++k) {
        uint s = header.gridN[k / 4u][k % 4u];
        if (s != 0u && s < n && s > best) best = s;
    }
    return best;
}

// Grids by need at the cuts: the plan pass predicted the share `loss` of ghost g's energy its grid `base` would
// misplace at the cuts (FlareGhostPlan.dispersion.z), which falls with the square of the cell: on grid n it is
// loss ((base - 1) / (n - 1))^2.
float cutLossOn(float loss, uint base, uint n) {
    float s = float(base - 1u) / float(max(n, 2u) - 1u);
    return loss * s * s;
}
// The grid doubled while that share exceeds frame.cutLossBudget and the light it stands for exceeds
// frame.cutFrameBudget of the drawn flare's (a faint ghost's misplaced light does not show), up to
// frame.cutGridMax (0: never raised).
uint raisedAtCuts(float loss, uint base, float share) {
    uint n = base;
    while (2u * n <= frame.cutGridMax) {
        float l = cutLossOn(loss, base, n);
        if (!(l > frame.cutLossBudget && l * share > frame.cutFrameBudget)) break;
        n *= 2u;
    }
    return n;
}

// Whether the ghost is asked for this frame (the sun is up; all ghosts or this one alone), and whether the
// culling drops it (its peak below the cut, or no energy at all).
bool askedFor(uint g) { return frame.sunActive != 0u && (frame.soloGhost == kNone || frame.soloGhost == g); }
bool culledAt(uint g, bool cullOn, float cut) { return cullOn && (plans[g].stats.w < cut || plans[g].stats.x <= 0.0); }

// Workgroups over `vertices` invocations (globalInvocation's 2D layout past 65535 groups).
uvec4 dispatchOver(uint vertices) {
    uint groups = (vertices + FL_FLARE_GROUP - 1u) / FL_FLARE_GROUP;
    uint gx = min(groups, 65535u);
    uint gy = gx == 0u ? 0u : (groups + gx - 1u) / gx;
    return uvec4(gx, gy, 1u, 0u);
}

void main() {
    uint ghostCount = header.counts.y, K = header.counts.z;
    bool cullOn = frame.cullingOn != 0u;
    float threshold = frame.cullThreshold;
    // Largest cut level c with sum(peak < c) <= threshold, by bisection.
    float cut = 0.0, culledSum = 0.0;
    if (cullOn) {
        float top = 0.0;
        for (uint g = 0u; g < ghostCount; ++g) top = max(top, plans[g].stats.w);
        float lo = 0.0, hi = top * 1.0001 + 1e-30;
        for (int it = 0; it < 48; ++it) {
            float mid = 0.5 * (lo + hi), s = 0.0;
            for (uint g = 0u; g < ghostCount; ++g)
                if (plans[g].stats.w < mid) s += plans[g].stats.w;
            if (s <= threshold) lo = mid; else hi = mid;
        }
        cut = lo;
    }
    // The flare's energy over the ghosts drawn, for the grids by need at the cuts (raisedAtCuts).
    float drawnEnergy = 0.0;
    for (uint g = 0u; g < ghostCount; ++g)
        if (askedFor(g) && !culledAt(g, cullOn, cut)) drawnEnergy += plans[g].stats.x;
    uint capacity = frame.vertexCapacity;
    uint vertexCount = 0u, itemCount = 0u, drawn = 0u, culled = 0u, lowered = 0u, levels = 0u;
    uint onePathVertices = 0u;
    // The one-path ghosts first (their vertices a range of their own for the spectral trace), then the others.
    for (uint round = 0u; round < 2u; ++round) {
        if (round == 1u) onePathVertices = vertexCount;
        for (uint g = 0u; g < ghostCount; ++g) {
            uint paths = plans[g].paths.x; // K, or 1: the middle wavelength's grid carries them all
            if ((paths < K) != (round == 0u)) continue;
            bool keep = askedFor(g);
            if (keep && culledAt(g, cullOn, cut)) {
                keep = false;
                culledSum += plans[g].stats.w;
                culled++;
            }
            uint baseGrid = plans[g].grid.x, n = baseGrid;
            float baseLoss = plans[g].dispersion.z;
            if (keep) n = raisedAtCuts(baseLoss, baseGrid, drawnEnergy > 0.0 ? plans[g].stats.x / drawnEnergy : 0.0);
            // vertexCount <= capacity throughout, so the room left cannot wrap; n <= 256 (FlareRenderer::init)
            // keeps n * n * paths within 32 bits.
            while (keep && n * n * paths > capacity - vertexCount) {
                n = n > baseGrid ? baseGrid : lowerGrid(n); // a raised grid goes back first
                plans[g].misc.z = 1u;
                if (n == 0u) keep = false;
            }
            if (n > 0u) plans[g].dispersion.z = cutLossOn(baseLoss, baseGrid, n); // the prediction for the grid drawn
            if (plans[g].misc.z != 0u) lowered++;
            uint drawVertices = keep ? 6u * (n - 1u) * (n - 1u) : 0u;
            plans[g].grid = uvec4(n, vertexCount, keep ? 1u : 0u, 0u);
            plans[g].misc.x = drawVertices;
            // VkDrawIndirectCommand (non-indexed: the raster pass pulls each triangle's corners), 5-uint stride.
            draws[g * 5u + 0u] = drawVertices;
            draws[g * 5u + 1u] = keep ? K : 0u;
            draws[g * 5u + 2u] = 0u;
            draws[g * 5u + 3u] = 0u;
            draws[g * 5u + 4u] = 0u;
            if (!keep) continue;
            for (uint w = 0u; w < paths; ++w) {
                items[itemCount].ids = uvec4(g, paths == K ? w : K / 2u, n, vertexCount);
                items[itemCount].box = plans[g].box;
                // The blocks whose first vertex is this item's (flareItemOfVertex).
                for (uint b = (vertexCount + FL_FLARE_BLOCK_VERTICES - 1u) / FL_FLARE_BLOCK_VERTICES;
                     b * FL_FLARE_BLOCK_VERTICES < vertexCount + n * n; ++b)
                    blockItems[b] = itemCount;
                itemCount++;
                vertexCount += n * n;
            }
            drawn++;
            levels |= 1u << plans[g].misc.w;
        }
    }
    counters.counts = uvec4(itemCount, vertexCount, drawn, culled);
    counters.dispatch = dispatchOver(vertexCount);
    // The fine trace: an invocation per two vertices (flare_trace.comp).
    counters.dispatchOnePath = dispatchOver((onePathVertices + 1u) / 2u);
    counters.dispatchRest = dispatchOver((vertexCount - onePathVertices + 1u) / 2u);
    counters.ranges = uvec4(onePathVertices, 0u, 0u, 0u);
    counters.misc = uvec4(lowered, 0u, levels, 0u);
    counters.cull = vec4(cut, culledSum, 0.0, 0.0);
}
