// Debug views: data written unencoded (render/renderer.h DebugView).
// DEBUG_VIEW: 0 none, 1 normals (n/2 + 1/2), 2 tangents (t/2 + 1/2, dimmed
// where the frame is left-handed), 3 uv (fract(s), fract(t), checker), 4 rates.
#ifndef DEBUG_VIEW
#define DEBUG_VIEW 0
#endif

#if DEBUG_VIEW == 4
layout(std430, binding = 0) readonly buffer TriangleValues {
    float values[];
} u_triangles;
uniform bool u_hasTriangleValues;
uniform float u_rateMin, u_rateMax;

// Blue - cyan - green - yellow - red.
vec3 heatRamp(float x) {
    x = clamp(x, 0.0, 1.0);
    const vec3 c0 = vec3(0.05, 0.1, 0.6), c1 = vec3(0.0, 0.7, 0.9), c2 = vec3(0.1, 0.8, 0.2),
               c3 = vec3(0.95, 0.85, 0.1), c4 = vec3(0.85, 0.1, 0.05);
    float t = x * 4.0;
    if (t < 1.0) return mix(c0, c1, t);
    if (t < 2.0) return mix(c1, c2, t - 1.0);
    if (t < 3.0) return mix(c2, c3, t - 2.0);
    return mix(c3, c4, t - 3.0);
}
#endif

vec3 debugColor(vec3 n, vec3 t, float w, vec2 uv) {
#if DEBUG_VIEW == 1
    return n * 0.5 + 0.5;
#elif DEBUG_VIEW == 2
    return (t * 0.5 + 0.5) * (w < 0.0 ? 0.5 : 1.0);
#elif DEBUG_VIEW == 3
    vec2 f = fract(uv);
    vec2 c = floor(uv * 8.0);
    float checker = mod(c.x + c.y, 2.0);
    return vec3(f, 0.25 + 0.5 * checker);
#elif DEBUG_VIEW == 4
    float v = u_hasTriangleValues ? u_triangles.values[gl_PrimitiveID] : 0.0;
    return heatRamp((v - u_rateMin) / max(u_rateMax - u_rateMin, 1e-6));
#else
    return vec3(0.0);
#endif
}
