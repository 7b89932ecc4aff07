// Environment lookups; the formulas are core/envmap_math.h's, which tests
// compare with rendered pixels. ENV_TYPE: 0 none, 1 sphere, 2 cube, 3 equirect.
//
// Storage (render/textures.h Environment): 2D arrays of layers (1, or 6 cube
// faces +X -X +Y -Y +Z -Z), Image orientation (v up), at full, 1/4 and 1/16
// resolution. Filtering is done here with texelFetch at level 0 of each:
// llvmpipe's filtered / cube / per-pixel-mip lookups return wrong texels
// where face, layer, level or coordinates jump inside a SIMD block.
#ifndef ENV_TYPE
#define ENV_TYPE 0
#endif

uniform float u_envIntensity = 1.0;

// Cube face of r: largest |component|, ties X over Y over Z
// (core/envmap_math.h cubeFaceLookup).
int cubeFace(vec3 r) {
    vec3 a = abs(r);
    if (a.x >= a.y && a.x >= a.z && a.x > 0.0) return r.x > 0.0 ? 0 : 1;
    if (a.y >= a.z && a.y > 0.0) return r.y > 0.0 ? 2 : 3;
    return r.z >= 0.0 ? 4 : 5;
}

// (u, v) of r projected on `face`: the other two components over the major
// one, remapped to [0, 1]; signs as OpenGL's table with v = 1 - t. Not
// clamped, so it also serves for derivatives next to an edge.
vec2 cubeProject(vec3 r, int face) {
    float ma;
    vec2 sc;
    if (face == 0) { ma = r.x; sc = vec2(-r.z, r.y); }
    else if (face == 1) { ma = -r.x; sc = vec2(r.z, r.y); }
    else if (face == 2) { ma = r.y; sc = vec2(r.x, -r.z); }
    else if (face == 3) { ma = -r.y; sc = vec2(r.x, r.z); }
    else if (face == 4) { ma = r.z; sc = vec2(r.x, r.y); }
    else { ma = -r.z; sc = vec2(-r.x, r.y); }
    return (sc / max(ma, 1e-30) + 1.0) * 0.5;
}

// Sphere map in polar coordinates: theta from +Z, rho = sin(theta/2),
// phi = atan2(y, x); phi = 0 where x = y = 0 (both poles), so no NaN.
vec2 sphereMapUV(vec3 r) {
    float len = length(r);
    if (!(len > 0.0)) return vec2(0.5);
    float cz = clamp(r.z / len, -1.0, 1.0);
    float rho = sqrt(max(0.0, (1.0 - cz) * 0.5));
    float rxy = length(r.xy);
    vec2 cs = rxy > 1e-30 ? r.xy / rxy : vec2(1.0, 0.0);
    return 0.5 + 0.5 * rho * cs;
}

// Latitude-longitude: u = 0.5 + atan(x, -z)/2pi, v = 0.5 + asin(y)/pi.
vec2 equirectUV(vec3 r) {
    float len = length(r);
    if (!(len > 0.0)) return vec2(0.5);
    vec3 d = r / len;
    float u = (d.x == 0.0 && d.z == 0.0) ? 0.5 : 0.5 + atan(d.x, -d.z) / (2.0 * PI);
    return vec2(u, 0.5 + asin(clamp(d.y, -1.0, 1.0)) / PI);
}

#if ENV_TYPE != 0
layout(binding = 5) uniform sampler2DArray u_env0;  // full resolution
layout(binding = 6) uniform sampler2DArray u_env1;  // 1/4
layout(binding = 7) uniform sampler2DArray u_env2;  // 1/16

// Bilinear from one stored level; u repeats for equirect maps, else clamps.
vec3 envBilinear(sampler2DArray t, vec2 uv, int layer) {
    ivec2 size = textureSize(t, 0).xy;
    vec2 p = uv * vec2(size) - 0.5;
    vec2 fl = floor(p);
    vec2 f = p - fl;
    ivec2 i0 = ivec2(fl), i1 = i0 + 1;
#if ENV_TYPE == 3
    i0.x -= size.x * int(floor(float(i0.x) / float(size.x)));
    i1.x -= size.x * int(floor(float(i1.x) / float(size.x)));
#else
    i0.x = clamp(i0.x, 0, size.x - 1);
    i1.x = clamp(i1.x, 0, size.x - 1);
#endif
    i0.y = clamp(i0.y, 0, size.y - 1);
    i1.y = clamp(i1.y, 0, size.y - 1);
    vec3 a = texelFetch(t, ivec3(i0.x, i0.y, layer), 0).rgb;
    vec3 b = texelFetch(t, ivec3(i1.x, i0.y, layer), 0).rgb;
    vec3 c = texelFetch(t, ivec3(i0.x, i1.y, layer), 0).rgb;
    vec3 d = texelFetch(t, ivec3(i1.x, i1.y, layer), 0).rgb;
    return mix(mix(a, b, f.x), mix(c, d, f.x), f.y);
}

// The footprint (dx, dy: uv change per pixel) picks the blend between the
// stored levels: log2 of the footprint in full-resolution texels, 0..4.
vec3 envSample(vec2 uv, int layer, vec2 dx, vec2 dy) {
    vec2 size = vec2(textureSize(u_env0, 0).xy);
    float rho = max(length(dx * size), length(dy * size));
    float lod = clamp(log2(max(rho, 1e-8)), 0.0, 4.0);
    vec3 c0 = envBilinear(u_env0, uv, layer);
    vec3 c1 = envBilinear(u_env1, uv, layer);
    vec3 c2 = envBilinear(u_env2, uv, layer);
    return lod < 2.0 ? mix(c0, c1, lod * 0.5) : mix(c1, c2, lod * 0.5 - 1.0);
}
#endif

// Radiance arriving from direction r (times the environment intensity).
// Call in uniform control flow: footprints come from screen derivatives.
vec3 envLookup(vec3 r) {
#if ENV_TYPE == 1
    vec2 uv = sphereMapUV(r);
    return u_envIntensity * envSample(uv, 0, dFdx(uv), dFdy(uv));
#elif ENV_TYPE == 2
    int face = cubeFace(r);
    vec2 uv = cubeProject(r, face);
    // Footprint from the direction's screen derivatives, on this face.
    vec2 dx = cubeProject(r + dFdx(r), face) - uv;
    vec2 dy = cubeProject(r + dFdy(r), face) - uv;
    return u_envIntensity * envSample(clamp(uv, 0.0, 1.0), face, dx, dy);
#elif ENV_TYPE == 3
    // The u seam: take the derivative of whichever of u and fract(u + 1/2)
    // is continuous here (Tarini's trick), so the seam is not blurred.
    vec2 uv = equirectUV(r);
    vec2 uvShift = vec2(fract(uv.x + 0.5), uv.y);
    vec2 dx = dFdx(uv), dy = dFdy(uv);
    vec2 dxs = dFdx(uvShift), dys = dFdy(uvShift);
    if (abs(dxs.x) + abs(dys.x) < abs(dx.x) + abs(dy.x)) {
        dx.x = dxs.x;
        dy.x = dys.x;
    }
    return u_envIntensity * envSample(uv, 0, dx, dy);
#else
    return vec3(0.0);
#endif
}
