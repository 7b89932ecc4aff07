#version 450 core
// The surface pass. Variants (prepended #defines, render/renderer.cpp):
//   MODE_PARALLAX      trace the height field (parallax.glsl) on the base surface
//   PARALLAX_KIND      0 offset-limited, 1 steep, 2 occlusion
//   ENV_TYPE           0 none, 1 sphere, 2 cube, 3 equirect (envmap.glsl)
//   DEBUG_VIEW         0 shaded, else a debug view (debug_views.glsl)
// Displaced, normal-map and flat modes share the plain variant; they differ
// in which maps are bound (u_has*, u_useNormalMap).
#include "common.glsl"
#include "material.glsl"
#include "shading_blinn_phong.glsl"
#include "envmap.glsl"
#ifdef MODE_PARALLAX
#include "parallax.glsl"
#endif
#include "debug_views.glsl"

in Surface {
    vec3 position;
    vec3 normal;
    vec4 tangent;
    vec2 uv;
    vec2 uvScale;
    float offset;
} fs_in;

uniform vec3 u_eye;          // relative to the mesh origin
uniform mat4 u_viewProj;
uniform bool u_useNormalMap;

layout(location = 0) out vec4 o_color;
layout(location = 1) out float o_coverage;

void main() {
    vec3 Nf = normalize(fs_in.normal);  // the surface's own (front) normal
    vec3 V = normalize(u_eye - fs_in.position);
    vec3 T = fs_in.tangent.xyz - Nf * dot(Nf, fs_in.tangent.xyz);
    T = dot(T, T) > 1e-12 ? normalize(T) : normalize(abs(Nf.x) < 0.9 ? cross(Nf, vec3(1, 0, 0)) : cross(Nf, vec3(0, 1, 0)));
    float w = fs_in.tangent.w < 0.0 ? -1.0 : 1.0;
    vec3 B = w * cross(Nf, T);  // the front frame (T, B, Nf)
    // Two-sided: open meshes show their inside. Seen from behind, the frame
    // keeps T and B where they lie on the surface and turns its normal
    // around (a reflection, not a rotation about T): the maps then describe
    // the same surface from its other side, where a bump is a dent, the
    // mapped normal is the front one reversed, and the height field is
    // negated (g_heightSign).
    float side = gl_FrontFacing ? 1.0 : -1.0;
    vec3 N = side * Nf;

    g_uvDx = dFdx(fs_in.uv);
    g_uvDy = dFdy(fs_in.uv);
    vec2 uv = fs_in.uv;
    vec3 position = fs_in.position;
    vec3 n = N;
    float shadow = 1.0;

#ifdef MODE_PARALLAX
    g_heightSign = side;
    vec2 dx = g_uvDx, dy = g_uvDy;
    vec2 uvScale = max(fs_in.uvScale, vec2(1e-12));
    vec3 Vt = vec3(dot(V, T), dot(V, B), dot(V, N));
#if PARALLAX_KIND == 0
    ParallaxHit hit = parallaxOffsetLimited(fs_in.uv, Vt, uvScale, dx, dy);
#else
    ParallaxHit hit = parallaxMarch(fs_in.uv, Vt, uvScale, dx, dy, PARALLAX_KIND == 2);
#endif
    uv = hit.uv;
    position = fs_in.position + T * hit.lateral.x + B * hit.lateral.y + N * hit.z;
    vec3 nt = heightNormal(uv, uvScale, dx, dy);
    n = normalize(T * nt.x + B * nt.y + N * nt.z);
#if PARALLAX_KIND == 2
    if (u_parallaxShadows) {
        vec3 Lt = vec3(dot(u_lightDir, T), dot(u_lightDir, B), dot(u_lightDir, N));
        shadow = parallaxShadow(fs_in.uv, hit, Lt, uvScale, dx, dy);
    }
#endif
    // The traced point's depth, so depth output and occlusion match it.
    vec4 clip = u_viewProj * vec4(position, 1.0);
    gl_FragDepth = clamp(0.5 + 0.5 * clip.z / clip.w, 0.0, 1.0);
#endif

    if (u_useNormalMap) {
        // On top of the surface's own normal, on its front side (nf):
        // re-orthogonalise the frame to it; seen from behind, the mapped
        // normal is then turned around.
        vec3 nf = side * n;
        vec3 Tn = T - nf * dot(nf, T);
        Tn = dot(Tn, Tn) > 1e-12 ? normalize(Tn) : T;
        n = side * applyNormalMap(uv, Tn, w * cross(nf, Tn), nf);
    }

    o_coverage = 1.0;
#if DEBUG_VIEW != 0
    o_color = vec4(debugColor(n, T, w, uv), 1.0);
#else
    ShadeInputs s;
    s.n = n;
    s.v = V;
    s.position = position;
    s.albedo = materialAlbedo(uv);
    materialSpecular(uv, s.exponent, s.ks);
    s.aoAmbient = materialAo(uv);
    s.aoDiffuse = u_aoDiffuse ? s.aoAmbient : 1.0;
    s.shadow = shadow;
    vec3 I = shadeBlinnPhong(s);
#if ENV_TYPE != 0
    vec3 r = 2.0 * dot(n, V) * n - V;
    I = mix(I, envLookup(r), u_reflectivity);
#endif
    o_color = outputColor(I);
#endif
}
