// Parallax mapping on the undisplaced surface: the same height field as
// displacement (core/displace.h),
//   z(s,t) = u_heightScale * (h(s,t) - u_heightMid)   object units along +N,
// so the traced surface lies in the slab [zBot, zTop] above AND below the
// rasterised base surface. Everything here is in the tangent frame of the
// fragment (x along T, y along B = w N x T, z along N, object units); the
// base surface is approximated by that tangent plane and the UV scale
// (object units per unit of s, t) by the interpolated vertex value.
//
// A ray toward the fragment from the eye, V the unit direction toward the
// eye (V.z > 0), is at height z above the plane at lateral position
// V.xy / V.z * z: positive heights are seen displaced toward the viewer.
//
// PARALLAX_KIND: 0 offset-limited, 1 steep, 2 occlusion (POM).

layout(binding = 4) uniform sampler2D u_heightMap;  // R32F, exact texels
uniform float u_heightScale, u_heightMid;
uniform float u_heightMin, u_heightMax;             // texel range
uniform vec2 u_heightTexel;                         // 1 / size
uniform int u_minSteps, u_maxSteps, u_refineSteps;
uniform bool u_parallaxShadows;

struct ParallaxHit {
    vec2 uv;       // texture coordinate of the hit
    vec2 lateral;  // tangent-plane offset of the hit from the base point
    float z;       // height of the hit above the base point
};

// +1 on the front side of the surface; -1 seen from behind, where the frame's
// z axis is the reversed normal and the same field lies at -z (surface.frag).
float g_heightSign = 1.0;

float zAt(vec2 uv, vec2 dx, vec2 dy) {
    return g_heightSign * u_heightScale * (textureGrad(u_heightMap, uv, dx, dy).r - u_heightMid);
}

void heightSlab(out float zTop, out float zBot) {
    float sc = g_heightSign * u_heightScale;
    float a = sc * (u_heightMin - u_heightMid), b = sc * (u_heightMax - u_heightMid);
    zTop = max(a, b);
    zBot = min(a, b);
}

// Offset-limited parallax (Welsh 2004): one lookup, offset V.xy * z (not
// V.xy / V.z * z), so the offset never exceeds the height at grazing angles.
ParallaxHit parallaxOffsetLimited(vec2 uv0, vec3 V, vec2 uvScale, vec2 dx, vec2 dy) {
    float z = zAt(uv0, dx, dy);
    vec2 lateral = V.xy * z;
    return ParallaxHit(uv0 + lateral / uvScale, lateral, z);
}

// Steep parallax (linear search from zTop down, first sample under the
// surface) and, with refine, parallax occlusion mapping: secant (regula
// falsi) refinement between the last sample above and the first below.
// The step count grows from u_minSteps head-on to u_maxSteps at grazing view.
ParallaxHit parallaxMarch(vec2 uv0, vec3 V, vec2 uvScale, vec2 dx, vec2 dy, bool refine) {
    float zTop, zBot;
    heightSlab(zTop, zBot);
    vec2 slope = V.xy / max(V.z, 0.05);  // lateral per unit of z
    if (zTop - zBot <= 1e-9 * max(1.0, abs(zTop))) {
        vec2 lat = slope * zTop;
        return ParallaxHit(uv0 + lat / uvScale, lat, zTop);
    }
    int n = int(mix(float(u_maxSteps), float(u_minSteps), clamp(V.z, 0.0, 1.0)) + 0.5);
    n = max(n, 1);
    float dz = (zTop - zBot) / float(n);
    float za = zTop;                                    // ray height, above the surface
    float da = za - zAt(uv0 + slope * za / uvScale, dx, dy);  // >= 0 above
    if (da <= 0.0) {
        vec2 lat = slope * za;
        return ParallaxHit(uv0 + lat / uvScale, lat, za);
    }
    float zb = zBot, db = 0.0;
    bool hit = false;
    for (int i = 1; i <= n; ++i) {
        float z = zTop - float(i) * dz;
        float d = z - zAt(uv0 + slope * z / uvScale, dx, dy);
        if (d <= 0.0) {
            zb = z;
            db = d;
            hit = true;
            break;
        }
        za = z;
        da = d;
    }
    float zh = zb;
    if (hit && refine) {
        for (int k = 0; k < u_refineSteps; ++k) {
            float denom = da - db;
            if (!(denom > 1e-12)) break;
            float zm = za + (zb - za) * da / denom;
            float dm = zm - zAt(uv0 + slope * zm / uvScale, dx, dy);
            if (dm > 0.0) {
                za = zm;
                da = dm;
            } else {
                zb = zm;
                db = dm;
            }
            zh = zm;
        }
    }
    vec2 lat = slope * zh;
    return ParallaxHit(uv0 + lat / uvScale, lat, zh);
}

// Self-shadowing toward the light L (tangent frame): march from the hit up
// to zTop; the light is blocked where the height field rises above the ray.
// Returns the visibility in [0, 1] (a narrow soft edge against aliasing).
float parallaxShadow(vec2 uv0, ParallaxHit hit, vec3 L, vec2 uvScale, vec2 dx, vec2 dy) {
    if (L.z <= 0.0) return 1.0;  // n.l <= 0 already darkens it
    float zTop, zBot;
    heightSlab(zTop, zBot);
    float range = zTop - zBot;
    if (range <= 0.0 || hit.z >= zTop) return 1.0;
    vec2 slope = L.xy / max(L.z, 0.05);
    int n = max(int(mix(float(u_maxSteps), float(u_minSteps), clamp(L.z, 0.0, 1.0)) * 0.5 + 0.5), 4);
    float dz = (zTop - hit.z) / float(n);
    float blocked = 0.0;
    for (int i = 1; i <= n; ++i) {
        float z = hit.z + float(i) * dz;
        vec2 lat = hit.lateral + slope * (z - hit.z);
        float above = zAt(uv0 + lat / uvScale, dx, dy) - z;
        blocked = max(blocked, above * (1.0 - float(i - 1) / float(n)));
    }
    return 1.0 - clamp(blocked / (0.03 * range), 0.0, 1.0);
}

// Tangent-frame normal of the height field at uv: central differences over
// one texel or the pixel footprint, whichever is larger (the filtered slope).
vec3 heightNormal(vec2 uv, vec2 uvScale, vec2 dx, vec2 dy) {
    vec2 e = max(u_heightTexel, vec2(max(abs(dx.x), abs(dy.x)), max(abs(dx.y), abs(dy.y))));
    float zr = zAt(uv + vec2(e.x, 0.0), dx, dy), zl = zAt(uv - vec2(e.x, 0.0), dx, dy);
    float zu = zAt(uv + vec2(0.0, e.y), dx, dy), zd = zAt(uv - vec2(0.0, e.y), dx, dy);
    float dzdx = (zr - zl) / (2.0 * e.x * uvScale.x);
    float dzdy = (zu - zd) / (2.0 * e.y * uvScale.y);
    return normalize(vec3(-dzdx, -dzdy, 1.0));
}
