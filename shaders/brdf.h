// The glTF 2.0 metallic-roughness BRDF (specification, appendix B), GLSL only.
#ifndef FLARELAB_BRDF_H
#define FLARELAB_BRDF_H

const float kPi = 3.14159265358979;

// Height-correlated Smith visibility V = G / (4 NdotL NdotV) (appendix B.3.2).
float visibilitySmithGgxCorrelated(float NdotL, float NdotV, float alpha) {
    float a2 = alpha * alpha;
    float ggxV = NdotL * sqrt(NdotV * NdotV * (1.0 - a2) + a2);
    float ggxL = NdotV * sqrt(NdotL * NdotL * (1.0 - a2) + a2);
    float denom = ggxV + ggxL;
    return denom > 0.0 ? 0.5 / denom : 0.0;
}

// Trowbridge-Reitz / GGX distribution (appendix B.3.2).
float distributionGgx(float NdotH, float alpha) {
    float a2 = alpha * alpha;
    float f = NdotH * NdotH * (a2 - 1.0) + 1.0;
    return a2 / (kPi * f * f);
}

// Schlick's Fresnel with f90 = 1 for metals and dielectrics alike (untinted at grazing angles).
vec3 fresnelSchlick(vec3 f0, float VdotH) {
    float m = clamp(1.0 - VdotH, 0.0, 1.0);
    float m5 = m * m * m * m * m;
    return f0 + (vec3(1.0) - f0) * m5;
}

struct BrdfTerms {
    vec3 diffuse;   // times NdotL times irradiance gives outgoing radiance
    vec3 specular;
};

// f = mix(dielectric, metal, metallic) with dielectric = mix(lambert, specular, F(f0d)) and
// metal = specular * F(baseColor): the diffuse loses exactly what the dielectric Fresnel reflects.
BrdfTerms evaluateBrdf(vec3 baseColor, float metallic, float roughness, float f0Dielectric, vec3 n, vec3 v,
                       vec3 l, vec3 energyCompensation) {
    vec3 h = normalize(v + l);
    float NdotL = clamp(dot(n, l), 0.0, 1.0);
    float NdotV = clamp(abs(dot(n, v)), 1e-4, 1.0);
    float NdotH = clamp(dot(n, h), 0.0, 1.0);
    float VdotH = clamp(dot(v, h), 0.0, 1.0);
    float alpha = max(roughness * roughness, 1e-3);
    float dv = distributionGgx(NdotH, alpha) * visibilitySmithGgxCorrelated(NdotL, NdotV, alpha);
    vec3 fDielectric = fresnelSchlick(vec3(f0Dielectric), VdotH);
    vec3 fMetal = fresnelSchlick(baseColor, VdotH);
    BrdfTerms t;
    t.diffuse = (1.0 - metallic) * (vec3(1.0) - fDielectric) * baseColor / kPi;
    t.specular = mix(fDielectric, fMetal, metallic) * dv * energyCompensation;
    return t;
}

#endif
