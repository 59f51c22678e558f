#version 460
// Area pass (its own dispatch after the trace, so no vertex is read while it is written): the irradiance
// scale entrance area * cos(sun) / sensor area of each triangle the raster pass draws, from the exact
// triangle areas, clamped where a triangle collapses (FlareLensHeader.entrance.y). Mixed orientations of the
// quads around a vertex mark a fold (a caustic): counted per ghost and in total (FlareStats::folds).
#extension GL_GOOGLE_include_directive : require
#include "flare_common.h"

layout(local_size_x = FL_FLARE_GROUP) in;

bool valid(uint v) { return vertices[v].sensor.w > 0.5; }

void main() {
    uint v = globalInvocation();
    if (v >= counters.counts.y) return;
    FlareItem it = items[flareItemOfVertex(v)];
    uint n = it.ids.z, first = it.ids.w;
    int i = int((v - first) % n), j = int((v - first) / n);
    vec2 cell = (it.box.zw - it.box.xy) / float(n - 1u);
    float entranceArea = abs(cell.x * cell.y) * frame.lightDirection.w;
    bool positive = false, negative = false;
    for (int dj = -1; dj <= 0; ++dj)
        for (int di = -1; di <= 0; ++di) {
            int qi = i + di, qj = j + dj;
            if (qi < 0 || qj < 0 || qi + 1 >= int(n) || qj + 1 >= int(n)) continue;
            uint q00 = first + uint(qj) * n + uint(qi);
            uint q10 = q00 + 1u, q01 = q00 + n, q11 = q00 + n + 1u;
            if (!valid(q00) || !valid(q10) || !valid(q01) || !valid(q11)) continue;
            float a = signedQuadArea(vertices[q00].sensor.xy, vertices[q10].sensor.xy, vertices[q01].sensor.xy,
                                     vertices[q11].sensor.xy);
            positive = positive || a > 0.0;
            negative = negative || a < 0.0;
        }
    bool fold = positive && negative;
    if (fold) {
        atomicAdd(plans[it.ids.x].grid.w, 1u);
        atomicAdd(counters.misc.y, 1u);
    }
    // The two triangles this vertex owns (the raster pass's split of the quad).
    float tri[2] = float[2](0.0, 0.0);
    if (i + 1 < int(n) && j + 1 < int(n)) {
        uint q00 = v, q10 = v + 1u, q01 = v + n, q11 = v + n + 1u;
        float triEntrance = 0.5 * entranceArea, floorArea = triEntrance / header.entrance.y;
        vec2 p00 = vertices[q00].sensor.xy, p10 = vertices[q10].sensor.xy, p01 = vertices[q01].sensor.xy,
             p11 = vertices[q11].sensor.xy;
        vec2 e1 = p10 - p00, e2 = p01 - p00, e3 = p11 - p10, e4 = p01 - p10;
        float a0 = 0.5 * abs(e1.x * e2.y - e1.y * e2.x), a1 = 0.5 * abs(e3.x * e4.y - e3.y * e4.x);
        if (valid(q00) && valid(q10) && valid(q01)) tri[0] = triEntrance / max(a0, floorArea);
        if (valid(q10) && valid(q11) && valid(q01)) tri[1] = triEntrance / max(a1, floorArea);
    }
    areas[v].value = vec4(tri[0], tri[1], 0.0, fold ? 1.0 : 0.0);
}
