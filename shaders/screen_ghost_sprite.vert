#version 460
#extension GL_GOOGLE_include_directive : require
// Additive sprites of the flare family (instance = sprite): screen-space ghosts (the aperture texture),
// halos (a ring) and starbursts (the filtered diffraction texture). The light's visibility (occlusion-query
// samples of its probe, screen_ghost_visibility.vert) scales the sprite; a hidden light's sprites collapse.
#include "screen_ghost_shared.h"
layout(set = 0, binding = 0, std430) readonly buffer Sprites { GpuFlareSprite sprites[]; };
layout(set = 0, binding = 1, std430) readonly buffer Sources { GpuFlareSource sources[]; };
layout(set = 0, binding = 2, std430) readonly buffer Visibility { uint samples[]; };
layout(location = 0) out vec2 outCorner;
layout(location = 1) flat out vec4 outColor;
layout(location = 2) flat out vec4 outParams;
layout(location = 3) flat out vec4 outFarField;
void main() {
    GpuFlareSprite s = sprites[gl_InstanceIndex];
    int source = int(s.color.w);
    float visible = sources[source].irradiance.w > 0.5
                        ? 1.0 : min(1.0, float(samples[source]) / float(FL_VIS_PROBE_PX * FL_VIS_PROBE_PX));
    vec2 corner = vec2((gl_VertexIndex == 1 || gl_VertexIndex == 2 || gl_VertexIndex == 4) ? 1.0 : -1.0,
                       (gl_VertexIndex == 2 || gl_VertexIndex == 4 || gl_VertexIndex == 5) ? 1.0 : -1.0);
    outCorner = corner;
    outColor = vec4(s.color.rgb * visible, 0.0);
    outParams = s.params;
    outFarField = s.farField;
    gl_Position = visible > 0.0 ? vec4(s.centerHalfSize.xy + corner * s.centerHalfSize.zw, 0.0, 1.0)
                                : vec4(4.0, 4.0, 0.0, 1.0);
}
