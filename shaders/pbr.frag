#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared.h"
#include "brdf.h"
// glTF metallic-roughness shading: punctual lights (KHR_lights_punctual units, range window and spot cone as
// the extension specifies, optional IES profile), the sun's shadow map, and split-sum image-based ambient.
layout(set = 0, binding = 0) uniform Frame { FrameConstants frame; };
layout(set = 0, binding = 1) readonly buffer Materials { GpuMaterial materials[]; };
layout(set = 0, binding = 2) readonly buffer Lights { GpuLight lights[]; };
// The same tables as uniform buffers (their first FL_UNIFORM_MATERIALS and FL_UNIFORM_LIGHTS entries), read
// where the scene's fit (kUniformTables, set by engine/render/renderer.cpp): llvmpipe reads a storage buffer
// lane by lane, a uniform buffer with one load (the material index is uniform) or a gather.
layout(std140, set = 0, binding = 9) uniform MaterialsUniform { GpuMaterial materialsU[FL_UNIFORM_MATERIALS]; };
layout(std140, set = 0, binding = 10) uniform LightsUniform { GpuLight lightsU[FL_UNIFORM_LIGHTS]; };
layout(constant_id = 0) const bool kUniformTables = false;
// What the pipeline's draws need (engine/render/renderer.cpp builds one pipeline per set in use): bit s of
// kTextureSlots set where the draw's material has an image in slot s (0 base colour, 1 metallic-roughness,
// 2 normal, 3 occlusion, 4 emissive), else the slot's fallback; kIesProfiles where a light of the scene has
// an IES profile. llvmpipe runs both sides of every branch under a mask, so a texture read skipped at run time
// still cost its sample: the outdoor scene's pass 71 -> 48 ms with both (docs/PERFORMANCE.md).
layout(constant_id = 1) const uint kTextureSlots = 31u;
layout(constant_id = 2) const bool kIesProfiles = true;
#define MATERIAL(mi, member) (kUniformTables ? materialsU[mi].member : materials[mi].member)
#define LIGHT(i, member) (kUniformTables ? lightsU[i].member : lights[i].member)
// Member by member: the two blocks' structs are distinct SPIR-V types, which one variable cannot hold.
GpuLight lightAt(int i) {
    GpuLight l;
    l.positionType = LIGHT(i, positionType);
    l.directionRange = LIGHT(i, directionRange);
    l.intensity = LIGHT(i, intensity);
    l.cone = LIGHT(i, cone);
    l.axisXWorld = LIGHT(i, axisXWorld);
    return l;
}
layout(set = 0, binding = 3) uniform sampler2DShadow shadowMap;
layout(set = 0, binding = 4) uniform sampler2D dfgLut;
layout(set = 0, binding = 5) uniform sampler2D prefiltered;
layout(set = 0, binding = 6) uniform Irradiance { vec4 sh[9]; } irradiance;
layout(set = 0, binding = 7) uniform sampler2DArray iesProfiles;
layout(set = 1, binding = 0) uniform texture2D images[FL_MAX_TEXTURES];
layout(set = 1, binding = 1) uniform sampler samplers[FL_MAX_SAMPLERS];
layout(push_constant) uniform Push { ScenePush push; };

layout(location = 0) in vec3 inPositionWorld;
layout(location = 1) in vec3 inNormalWorld;
layout(location = 2) in vec4 inTangentWorld;
layout(location = 3) in vec4 inUvSlots01; // the slots' texture coordinates (pbr.vert)
layout(location = 4) in vec4 inUvSlots23;
layout(location = 5) in vec2 inUvSlot4;
layout(location = 0) out vec4 outColor;

// The material stays in its buffer (read in place): a local copy with an indexed array would live in
// scratch memory on some drivers (llvmpipe), which made this shader several times slower.
vec4 sampleSlot(float image, float samplerIndex, int slot, vec4 fallback) {
    if ((kTextureSlots & (1u << uint(slot))) == 0u || image < 0.0)
        return fallback;
    vec2 t = slot == 0 ? inUvSlots01.xy : slot == 1 ? inUvSlots01.zw : slot == 2 ? inUvSlots23.xy
           : slot == 3 ? inUvSlots23.zw : inUvSlot4;
    return texture(sampler2D(images[int(image)], samplers[int(samplerIndex)]), t);
}

vec2 equirectUv(vec3 d) {
    return vec2(atan(d.x, -d.z) / (2.0 * kPi) + 0.5, acos(clamp(d.y, -1.0, 1.0)) / kPi);
}

// Irradiance from 9 spherical-harmonic coefficients (Ramamoorthi and Hanrahan 2001), already convolved.
vec3 shIrradiance(vec3 n) {
    return irradiance.sh[0].rgb + irradiance.sh[1].rgb * n.y + irradiance.sh[2].rgb * n.z +
           irradiance.sh[3].rgb * n.x + irradiance.sh[4].rgb * (n.x * n.y) + irradiance.sh[5].rgb * (n.y * n.z) +
           irradiance.sh[6].rgb * (3.0 * n.z * n.z - 1.0) + irradiance.sh[7].rgb * (n.x * n.z) +
           irradiance.sh[8].rgb * (n.x * n.x - n.y * n.y);
}

float sunShadow(vec3 p, vec3 n, vec3 l) {
    vec4 clip = frame.shadowClipFromWorld * vec4(p + n * 0.02, 1.0);
    vec3 ndc = clip.xyz / clip.w;
    vec2 uv = ndc.xy * 0.5 + 0.5;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0))) || ndc.z < 0.0 || ndc.z > 1.0)
        return 1.0;
    float bias = 0.0015 * tan(acos(clamp(dot(n, l), 0.05, 1.0)));
    vec2 texel = 1.0 / vec2(textureSize(shadowMap, 0));
    float lit = 0.0;
    for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x)
            lit += texture(shadowMap, vec3(uv + vec2(x, y) * texel, ndc.z - min(bias, 0.01)));
    return lit / 9.0;
}

float iesCandelaScale(GpuLight light, vec3 toLight) {
    if (!kIesProfiles || light.intensity.w < 0.0)
        return 1.0;
    // Type C: vertical angle 0 along the light's direction (nadir), horizontal angle from its +X axis.
    vec3 fromLight = -toLight;
    vec3 axis = light.directionRange.xyz;
    float verticalDeg = degrees(acos(clamp(dot(fromLight, axis), -1.0, 1.0)));
    vec3 x = light.axisXWorld.xyz;
    vec3 y = cross(x, axis); // the node's +Y: horizontal 90 degrees (engine/scene/ies.h)
    float horizontalDeg = degrees(atan(dot(fromLight, y), dot(fromLight, x)));
    if (horizontalDeg < 0.0)
        horizontalDeg += 360.0;
    vec3 size = vec3(textureSize(iesProfiles, 0));
    vec2 uv = (vec2(verticalDeg / 180.0, horizontalDeg / 360.0) * (size.xy - 1.0) + 0.5) / size.xy;
    return texture(iesProfiles, vec3(uv, light.intensity.w)).r;
}

void main() {
    const uint mi = push.indices.y;
    const vec4 baseColorFactor = MATERIAL(mi, baseColorFactor);
    const vec4 params = MATERIAL(mi, params);
    const vec4 params2 = MATERIAL(mi, params2);
    const vec4 textures = MATERIAL(mi, textures);
    const vec4 samplerIds = MATERIAL(mi, samplers);
    vec4 base = baseColorFactor * sampleSlot(textures.x, samplerIds.x, 0, vec4(1.0));
    if (int(params2.x) == FL_ALPHA_MASK && base.a < params.w)
        discard;
    vec4 mr = sampleSlot(textures.y, samplerIds.y, 1, vec4(1.0));
    float roughness = clamp(params.y * mr.g, 0.0, 1.0);
    float metallic = clamp(params.x * mr.b, 0.0, 1.0);

    vec3 n = normalize(inNormalWorld);
    if (!gl_FrontFacing && params2.w > 0.5)
        n = -n;
    if ((kTextureSlots & 4u) != 0u && textures.z >= 0.0 && dot(inTangentWorld.xyz, inTangentWorld.xyz) > 0.0) {
        vec3 t = normalize(inTangentWorld.xyz - n * dot(n, inTangentWorld.xyz));
        vec3 b = cross(n, t) * (inTangentWorld.w < 0.0 ? -1.0 : 1.0);
        vec3 tn = sampleSlot(textures.z, samplerIds.z, 2, vec4(0.5, 0.5, 1.0, 1.0)).xyz * 2.0 - 1.0;
        tn.xy *= params2.y;
        n = normalize(mat3(t, b, n) * tn);
    }
    vec3 v = normalize(frame.cameraPositionWorld.xyz - inPositionWorld);
    float NdotV = clamp(abs(dot(n, v)), 1e-4, 1.0);

    // Multiple-scattering energy compensation (Kulla-Conty / Fdez-Aguera): 1 + f0 (1/E - 1).
    vec4 dfg = texture(dfgLut, vec2(NdotV, roughness));
    vec3 f0 = mix(vec3(params.z), base.rgb, metallic);
    vec3 energyCompensation = frame.ambient.z > 0.5 ? vec3(1.0) + f0 * (1.0 / max(dfg.z, 1e-3) - 1.0) : vec3(1.0);

    vec3 directDiffuse = vec3(0.0), directSpecular = vec3(0.0);
    int lightCount = int(frame.lighting.x);
    // The shadow-casting light's visibility, once, before the loop (frame.lighting.w: its index + 1). Inside
    // the loop llvmpipe ran the nine shadow taps for every light.
    int shadowLight = int(frame.lighting.w) - 1;
    float sunVisibility = 1.0;
    if (shadowLight >= 0)
        sunVisibility = sunShadow(inPositionWorld, normalize(inNormalWorld), -LIGHT(shadowLight, directionRange).xyz);
    for (int i = 0; i < lightCount; ++i) {
        GpuLight light = lightAt(i);
        int type = int(light.positionType.w);
        vec3 l;
        float attenuation = 1.0;
        if (type == FL_LIGHT_DIRECTIONAL) {
            l = -light.directionRange.xyz;
        } else {
            vec3 toLight = light.positionType.xyz - inPositionWorld;
            float d = length(toLight);
            l = toLight / max(d, 1e-6);
            float range = light.directionRange.w;
            if (int(frame.lighting.y) == FL_FALLOFF_CLAMPED) {
                float e = frame.lighting.z;
                attenuation = 1.0 / ((d + e) * (d + e));
            } else {
                // 1 / d^2, guarded at 1 cm as a light of finite size would be (Filament).
                attenuation = 1.0 / max(d * d, 1e-4);
            }
            if (range > 0.0) {
                float r = d / range;
                attenuation *= clamp(1.0 - r * r * r * r, 0.0, 1.0);
            }
            if (type == FL_LIGHT_SPOT) {
                float cd = dot(light.directionRange.xyz, -l);
                float s = clamp(cd * light.cone.x + light.cone.y, 0.0, 1.0);
                attenuation *= s * s;
            }
            attenuation *= iesCandelaScale(light, l);
        }
        float NdotL = dot(n, l);
        if (NdotL <= 0.0 || attenuation <= 0.0)
            continue;
        if (i == shadowLight)
            attenuation *= sunVisibility;
        BrdfTerms terms = evaluateBrdf(base.rgb, metallic, roughness, params.z, n, v, l, energyCompensation);
        vec3 irradianceLight = light.intensity.rgb * attenuation * NdotL;
        directDiffuse += terms.diffuse * irradianceLight;
        directSpecular += terms.specular * irradianceLight;
    }

    vec3 ambientTerm = vec3(0.0);
    if (frame.ambient.w > 0.5) {
        // Split sum (Karis 2013): prefiltered radiance times (f0 A + f90 B); diffuse keeps 1 - (f0d A + B).
        vec3 r = reflect(-v, n);
        float lod = roughness * (frame.ambient.y - 1.0);
        vec3 radiance = textureLod(prefiltered, equirectUv(r), lod).rgb * frame.ambient.x;
        vec3 irr = max(shIrradiance(n), vec3(0.0)) * frame.ambient.x;
        vec3 specDielectric = vec3(params.z) * dfg.x + dfg.y;
        vec3 specMetal = base.rgb * dfg.x + dfg.y;
        vec3 dielectric = (vec3(1.0) - specDielectric) * base.rgb / kPi * irr + specDielectric * radiance;
        vec3 metal = specMetal * radiance;
        ambientTerm = mix(dielectric, metal, metallic) * mix(vec3(1.0), energyCompensation, 1.0);
        float ao = sampleSlot(textures.w, samplerIds.w, 3, vec4(1.0)).r;
        ambientTerm *= mix(1.0, ao, params2.z);
    }
    vec3 emission = MATERIAL(mi, emissive).rgb * sampleSlot(MATERIAL(mi, textures2).x, MATERIAL(mi, samplers2).x, 4, vec4(1.0)).rgb * frame.display.x;

    int layer = int(frame.display.z);
    vec3 color = directDiffuse + directSpecular + ambientTerm + emission;
    if (layer == FL_LAYER_DIRECT_DIFFUSE) color = directDiffuse;
    if (layer == FL_LAYER_DIRECT_SPECULAR) color = directSpecular;
    if (layer == FL_LAYER_EMISSION) color = emission;
    if (layer == FL_LAYER_AMBIENT) color = ambientTerm;
    float alpha = int(params2.x) == FL_ALPHA_BLEND ? base.a : 1.0;
    outColor = vec4(min(color, vec3(60000.0)), alpha);
}
