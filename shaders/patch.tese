#version 450 core
// Hardware-tessellation backend, evaluation stage (subdisp's): the limit
// surface point of OpenSubdiv's Bezier form, the UV of the face-varying
// patch, and the displaced surface of core/displace.h,
//   S = P + s (h(st) - m) n,
//   dS/du = Du + s h_u n + s (h - m) n_u   (the same for v),
// its normal N_S = normalize(dS/du x dS/dv) and the tangent frame from the
// UV Jacobian, [T B] = [dS/du dS/dv] J^-1, handedness sign((N x T) . B).
// Writes the Surface block that surface.vert writes, so surface.frag
// shades both backends alike. The height is the map's bilinear texture
// (the CPU path filters with Catmull-Rom), its gradient central
// differences one texel apart.
#include "patch_common.glsl"
int OsdPrimitiveIdBase() { return 0; }  // (not called here)
#define OSD_PATCH_BASIS_GLSL
#include "osd:patch_basis"

layout(quads) in;
layout(OSD_SPACING) in;

patch in vec4 tessOuterLo, tessOuterHi;
in block {
    OsdPerPatchVertexBezier v;
    OSD_USER_VARYING_DECLARE
} inpt[];

out Surface {
    vec3 position;
    vec3 normal;
    vec4 tangent;
    vec2 uv;
    vec2 uvScale;
    float offset;
} te_out;

layout(binding = 4) uniform sampler2D u_heightMap;
layout(binding = 9) uniform isamplerBuffer u_fvarIndices;
layout(binding = 10) uniform isamplerBuffer u_fvarParams;
layout(binding = 11) uniform samplerBuffer u_fvarValues;
uniform int u_fvarType = 0;    // OSD_PATCH_DESCRIPTOR_*
uniform int u_fvarStride = 0;  // points per UV patch, 0 = no UVs
uniform bool u_displace = false;
uniform float u_heightScale = 0.0, u_heightMid = 0.0;
uniform vec2 u_heightTexel = vec2(1.0);

float heightAt(vec2 st) { return textureLod(u_heightMap, st, 0.0).r; }

void main() {
    OsdPerPatchVertexBezier cv[16];
    for (int i = 0; i < 16; ++i) cv[i] = inpt[i].v;
    vec2 UV = OsdGetTessParameterization(gl_TessCoord.xy, tessOuterLo, tessOuterHi);
    ivec3 patchParam = inpt[0].v.patchParam;
    vec3 P = vec3(0), Du = vec3(0), Dv = vec3(0), n = vec3(0), nu = vec3(0), nv = vec3(0);
    OsdEvalPatchBezier(patchParam, UV, cv, P, Du, Dv, n, nu, nv);
    // OpenSubdiv 3.5's OsdEvalPatchBezier scales the second derivatives by
    // the patch's face level L where the chain rule needs L^2 (its first
    // derivatives are L times the patch's own), so on a patch of level L > 1
    // its normal derivatives are 1/L of the true ones. That is in its
    // regular branch, recognised here by its own test; where the normal
    // degenerates, its n_u is a ratio in which the factor cancels.
    {
        float L = float(OsdGetPatchFaceLevel(patchParam));
        if (length(cross(Du, Dv)) > (length(Du) + length(Dv)) * 0.00001) {
            nu *= L;
            nv *= L;
        }
    }

    // UV and its derivatives, in the parameter OpenSubdiv's derivatives use
    // (the patch's local one times its face level).
    vec2 st = UV, stU = vec2(1, 0), stV = vec2(0, 1);
    if (u_fvarStride > 0) {
        int patchIndex = inpt[0].patchIndex;
        ivec2 fp = texelFetch(u_fvarParams, patchIndex).xy;
        OsdPatchParam param = OsdPatchParamInit(fp.x, fp.y, 0.0);
        float wP[20], wDs[20], wDt[20], wDss[20], wDst[20], wDtt[20];
        int count = OsdEvaluatePatchBasisNormalized(u_fvarType, param, UV.x, UV.y, wP, wDs, wDt, wDss, wDst, wDtt);
        st = vec2(0);
        stU = vec2(0);
        stV = vec2(0);
        for (int i = 0; i < count; ++i) {
            vec2 value = texelFetch(u_fvarValues, texelFetch(u_fvarIndices, patchIndex * u_fvarStride + i).x).xy;
            st += wP[i] * value;
            stU += wDs[i] * value;
            stV += wDt[i] * value;
        }
        float level = float(OsdGetPatchFaceLevel(patchParam));
        stU *= level;
        stV *= level;
    }

    vec3 Pd = P, Su = Du, Sv = Dv;
    float off = 0.0;
    if (u_displace) {
        float h = heightAt(st);
        vec2 dx = vec2(u_heightTexel.x, 0.0), dy = vec2(0.0, u_heightTexel.y);
        float hs = (heightAt(st + dx) - heightAt(st - dx)) / (2.0 * u_heightTexel.x);
        float ht = (heightAt(st + dy) - heightAt(st - dy)) / (2.0 * u_heightTexel.y);
        off = u_heightScale * (h - u_heightMid);
        Pd = P + off * n;
        float hu = hs * stU.x + ht * stU.y, hv = hs * stV.x + ht * stV.y;
        Su = Du + u_heightScale * hu * n + off * nu;
        Sv = Dv + u_heightScale * hv * n + off * nv;
    }
    vec3 Ns = cross(Su, Sv);
    float sc = max(length(Su), length(Sv));
    float ln = length(Ns);
    vec3 N = ln > 1e-12 * sc * sc ? Ns / ln : n;

    float det = stU.x * stV.y - stV.x * stU.y;
    float scaleJ = max(max(abs(stU.x), abs(stU.y)), max(abs(stV.x), abs(stV.y)));
    vec3 T = Su;
    float w = 1.0;
    vec2 uvScale = vec2(1.0);
    if (abs(det) > 1e-12 * scaleJ * scaleJ && scaleJ > 0.0) {
        vec3 Ts = (Su * stV.y - Sv * stU.y) / det;  // dS/ds
        vec3 Bt = (-Su * stV.x + Sv * stU.x) / det; // dS/dt
        uvScale = vec2(length(Ts), length(Bt));
        T = Ts;
        w = dot(cross(N, Ts), Bt) < 0.0 ? -1.0 : 1.0;
    }
    T -= N * dot(N, T);
    T = dot(T, T) > 0.0 ? normalize(T) : normalize(abs(N.x) < 0.9 ? cross(N, vec3(1, 0, 0)) : cross(N, vec3(0, 1, 0)));

    te_out.position = Pd;
    te_out.normal = N;
    te_out.tangent = vec4(T, w);
    te_out.uv = st;
    te_out.uvScale = uvScale;
    te_out.offset = off;
    gl_Position = u_projection * u_modelView * vec4(Pd, 1.0);
}
