// Tone-mapping curves (FL_TONEMAP_*), shared by the tone-mapping pass and the reference comparison.
#ifndef FLARELAB_TONEMAP_CURVES_H
#define FLARELAB_TONEMAP_CURVES_H

// Khronos PBR Neutral tone mapper (Khronos 3D Formats WG, 2024 reference).
vec3 pbrNeutral(vec3 color) {
    const float startCompression = 0.8 - 0.04;
    const float desaturation = 0.15;
    float x = min(color.r, min(color.g, color.b));
    float offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
    color -= offset;
    float peak = max(color.r, max(color.g, color.b));
    if (peak < startCompression)
        return color;
    const float d = 1.0 - startCompression;
    float newPeak = 1.0 - d * d / (peak + d - startCompression);
    color *= newPeak / peak;
    float g = 1.0 - 1.0 / (desaturation * (peak - newPeak) + 1.0);
    return mix(color, vec3(newPeak), g);
}

// Narkowicz 2015 fit of the ACES RRT+ODT.
vec3 acesFit(vec3 x) {
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

// Pre-exposed HDR (negative values clamped to 0) to linear display values in [0, 1].
vec3 toneMap(vec3 color, int mapper) {
    color = max(color, vec3(0.0));
    if (mapper == FL_TONEMAP_PBR_NEUTRAL)
        color = pbrNeutral(color);
    else if (mapper == FL_TONEMAP_ACES_FIT)
        color = acesFit(color);
    return clamp(color, 0.0, 1.0);
}
#endif
