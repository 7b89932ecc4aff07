// Material maps and parameters (render/textures.h MaterialParams). Maps are
// optional: u_has* says whether a texture is bound on that unit.
layout(binding = 0) uniform sampler2D u_albedoMap;    // linear RGB (decoded on upload)
layout(binding = 1) uniform sampler2D u_specularMap;  // roughness | exponent/max | gloss
layout(binding = 2) uniform sampler2D u_normalMap;    // tangent space, c = n/2 + 1/2
layout(binding = 3) uniform sampler2D u_aoMap;

uniform bool u_hasAlbedo, u_hasSpecular, u_hasNormal, u_hasAo;
uniform vec3 u_baseColor;
uniform float u_ka, u_kd, u_ks, u_shininess, u_shininessMax, u_reflectivity;
uniform int u_specularKind;  // 0 roughness, 1 exponent, 2 gloss
uniform bool u_specularScalesKs;
uniform bool u_normalYUp;
uniform float u_normalStrength, u_aoStrength;
uniform bool u_aoDiffuse;

// Map lookups use these gradients (set by main from the UNMODIFIED uv), so
// parallax-shifted lookups are filtered like their neighbours and no mip
// seam appears where the traced uv jumps.
vec2 g_uvDx = vec2(0.0), g_uvDy = vec2(0.0);

vec4 sampleMap(sampler2D map, vec2 uv) {
    return textureGrad(map, uv, g_uvDx, g_uvDy);
}

vec3 materialAlbedo(vec2 uv) {
    return u_hasAlbedo ? u_baseColor * sampleMap(u_albedoMap, uv).rgb : u_baseColor;
}

float roughnessToExponent(float r) {
    r = clamp(r, 0.0, 1.0);
    float r4 = r * r * r * r;
    float s = r4 > 0.0 ? 2.0 / r4 - 2.0 : u_shininessMax;
    return clamp(s, 1.0, max(1.0, u_shininessMax));
}

// Blinn-Phong exponent s(u,v) and the specular factor ks(u,v).
void materialSpecular(vec2 uv, out float exponent, out float ks) {
    ks = u_ks;
    if (!u_hasSpecular) {
        exponent = u_shininess;
        return;
    }
    float m = sampleMap(u_specularMap, uv).r;
    float rough = u_specularKind == 2 ? 1.0 - m : m;
    exponent = u_specularKind == 1 ? clamp(m * u_shininessMax, 1.0, max(1.0, u_shininessMax)) : roughnessToExponent(rough);
    if (u_specularScalesKs && u_specularKind != 1) ks *= 1.0 - clamp(rough, 0.0, 1.0);
}

// mix(1, ao, strength): the ambient factor.
float materialAo(vec2 uv) {
    return u_hasAo ? mix(1.0, sampleMap(u_aoMap, uv).r, u_aoStrength) : 1.0;
}

// Decoded tangent-space normal n = 2c - 1 (green flipped for -Y maps),
// tilt scaled by the strength.
vec3 normalMapTangent(vec2 uv) {
    vec3 n = 2.0 * sampleMap(u_normalMap, uv).rgb - 1.0;
    if (!u_normalYUp) n.y = -n.y;
    n.xy *= u_normalStrength;
    float len = length(n);
    return len > 1e-6 ? n / len : vec3(0.0, 0.0, 1.0);
}

// The normal map on top of the frame (T, B, N): N' = T x + B y + N z.
vec3 applyNormalMap(vec2 uv, vec3 T, vec3 B, vec3 N) {
    vec3 t = normalMapTangent(uv);
    return normalize(T * t.x + B * t.y + N * t.z);
}
