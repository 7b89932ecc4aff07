#include "core/displace.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>

#include <glm/geometric.hpp>

#include "core/simd_dispatch.h"

namespace subdisp {

double Displacement::minOffset() const {
    if (!active()) return 0.0;
    return std::min(scale * (map->minValue() - midlevel), scale * (map->maxValue() - midlevel));
}
double Displacement::maxOffset() const {
    if (!active()) return 0.0;
    return std::max(scale * (map->minValue() - midlevel), scale * (map->maxValue() - midlevel));
}
double Displacement::maxAbsOffset() const { return std::max(std::abs(minOffset()), std::abs(maxOffset())); }

glm::dvec4 tangentFrame(const glm::dvec3& dSdu, const glm::dvec3& dSdv, const glm::dvec2& stDu,
                        const glm::dvec2& stDv, const glm::dvec3& N, glm::dvec2* uvScale) {
    double det = stDu.x * stDv.y - stDv.x * stDu.y;
    double scaleJ = std::max({std::abs(stDu.x), std::abs(stDu.y), std::abs(stDv.x), std::abs(stDv.y)});
    glm::dvec3 T, B;
    double w = 1.0;
    bool ok = std::abs(det) > 1e-12 * scaleJ * scaleJ && scaleJ > 0;
    if (uvScale) *uvScale = {1.0, 1.0};
    if (ok) {
        const double invDet = 1.0 / det;  // one division, not six (the batch kernel does the same)
        T = (dSdu * stDv.y - dSdv * stDu.y) * invDet;
        B = (-dSdu * stDv.x + dSdv * stDu.x) * invDet;
        if (uvScale) {
            // A zero or overflowing length keeps 1 (as the batch kernel).
            const double sx = std::sqrt(glm::dot(T, T)), sy = std::sqrt(glm::dot(B, B));
            *uvScale = {sx > 0 && std::isfinite(sx) ? sx : 1.0, sy > 0 && std::isfinite(sy) ? sy : 1.0};
        }
        glm::dvec3 Tp = T - N * glm::dot(N, T);
        // Squared lengths (|Tp| <= 1e-12 |T|): the batch kernel's tests.
        const double lp2 = glm::dot(Tp, Tp);
        if (lp2 <= 1e-24 * glm::dot(T, T) || !std::isfinite(lp2)) ok = false;
        else {
            T = Tp;
            w = glm::dot(glm::cross(N, T), B) < 0.0 ? -1.0 : 1.0;
        }
    }
    if (!ok) {
        T = dSdu - N * glm::dot(N, dSdu);
        if (!(glm::dot(T, T) > 0.0)) T = dSdv - N * glm::dot(N, dSdv);  // |T| > 1e-300, squared
        w = 1.0;
    }
    // The common case without the fallback's cross product and square root.
    const double l = std::sqrt(glm::dot(T, T));
    if (l > 0 && std::isfinite(l)) {
        glm::dvec3 r = T * (1.0 / l);
        if (std::isfinite(r.x + r.y + r.z)) return {r, w};
    }
    // Last resort: any unit vector perpendicular to N.
    glm::dvec3 a = std::abs(N.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    return {glm::normalize(glm::cross(a, N)), w};
}

void evalSurface(const FaceEvaluator& ev, double u, double v, const Displacement& disp, SurfacePoint& out,
                 bool frame, SurfaceDerivs* derivs) {
    LimitSample s;
    // Second derivatives always: the displaced normal needs them, and the
    // degenerate-normal fallback must be the same wherever a point is
    // evaluated (positions of shared points must agree bit for bit).
    ev.evaluate(u, v, s, true);
    const Bfr::Parameterization param = ev.parameterization();
    glm::dvec3 n = limitNormal(s, param, u, v);
    out.baseP = s.P;
    out.baseN = n;
    out.uv = s.uv;
    glm::dvec3 dSdu = s.Du, dSdv = s.Dv;
    if (disp.active()) {
        HeightSample hs = disp.map->sampleGrad(s.uv.x, s.uv.y);
        double off = disp.scale * (hs.h - disp.midlevel);
        out.offset = off;
        out.P = s.P + off * n;
        if (frame) {
            double hu = hs.dhds * s.uvDu.x + hs.dhdt * s.uvDu.y;
            double hv = hs.dhds * s.uvDv.x + hs.dhdt * s.uvDv.y;
            glm::dvec3 Nr = glm::cross(s.Du, s.Dv);
            double len = glm::length(Nr);
            glm::dvec3 nu(0), nv(0);
            if (len > 0 && std::isfinite(len)) {
                glm::dvec3 Nu = glm::cross(s.Duu, s.Dv) + glm::cross(s.Du, s.Duv);
                glm::dvec3 Nv = glm::cross(s.Duv, s.Dv) + glm::cross(s.Du, s.Dvv);
                const double invLen = 1.0 / len;
                nu = (Nu - n * glm::dot(n, Nu)) * invLen;
                nv = (Nv - n * glm::dot(n, Nv)) * invLen;
            }
            dSdu = s.Du + disp.scale * hu * n + off * nu;
            dSdv = s.Dv + disp.scale * hv * n + off * nv;
        }
    } else {
        out.offset = 0;
        out.P = s.P;
    }
    if (!frame) {
        out.N = n;
        out.uvScale = {1.0, 1.0};
        return;
    }
    glm::dvec3 Ns = glm::cross(dSdu, dSdv);
    // |Ns| > 1e-12 max(|dS/du|, |dS/dv|)^2, in squares (as the batch kernel).
    const double sc2 = std::max(glm::dot(dSdu, dSdu), glm::dot(dSdv, dSdv));
    const double ln2 = glm::dot(Ns, Ns);
    // Degenerate displaced frame: keep the limit normal (which has its own
    // fallback), so the result is always a unit vector.
    out.N = (ln2 > 1e-24 * sc2 * sc2 && std::isfinite(ln2)) ? Ns * (1.0 / std::sqrt(ln2)) : n;
    out.T = tangentFrame(dSdu, dSdv, s.uvDu, s.uvDv, out.N, &out.uvScale);
    if (derivs) {
        derivs->dSdu = dSdu;
        derivs->dSdv = dSdv;
    }
}

namespace {
// glm's cross, dot and length on structure-of-arrays lanes, the same
// operations in the same order (so results equal glm's, up to the fused
// multiply-adds of the AVX2 and AVX-512 copies).
struct V3 {
    double x, y, z;
};
inline V3 load(const double (*a)[LimitBatch::kMax], int k) { return {a[0][k], a[1][k], a[2][k]}; }
inline void store(double (*a)[LimitBatch::kMax], int k, V3 v) {
    a[0][k] = v.x;
    a[1][k] = v.y;
    a[2][k] = v.z;
}
inline V3 cross(V3 a, V3 b) { return {a.y * b.z - b.y * a.z, a.z * b.x - b.z * a.x, a.x * b.y - b.x * a.y}; }
inline double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline double length(V3 a) { return std::sqrt(dot(a, a)); }
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(V3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline V3 operator-(V3 a) { return {-a.x, -a.y, -a.z}; }
inline V3 select(bool c, V3 a, V3 b) { return {c ? a.x : b.x, c ? a.y : b.y, c ? a.z : b.z}; }
// std::isfinite, in a form the vectoriser takes (false for NaN and inf).
inline bool finite(double x) { return std::abs(x) <= std::numeric_limits<double>::max(); }
inline double maxOf(double a, double b) { return a < b ? b : a; }  // std::max
// Conditions as 0/1 doubles, one comparison at a time: the form in which
// GCC if-converts and vectorises a loop over doubles (bools combined with
// & or && keep it scalar).
inline double unless(double flag, bool c) { return c ? flag : 1.0; }
inline double only(double flag, bool c) { return c ? flag : 0.0; }

// The common case of evalSurface for points [0, n) of a batch, branch-free
// (conditions as 0/1 doubles, selects) so that the loop vectorises;
// slow[k] = 1 where a fallback is needed.
template <bool ACTIVE>
SUBDISP_ALWAYS_INLINE void surfaceKernel(const LimitBatch& __restrict s, int n, const double* __restrict h,
                                         const double* __restrict hs, const double* __restrict ht, double scale,
                                         double mid, SurfaceBatch& __restrict out, double* __restrict slow) {
    double dS[7][LimitBatch::kMax];  // dS/du, dS/dv and 1 / det J of each point
    for (int k = 0; k < n; ++k) {
        const V3 Du = load(s.Du, k), Dv = load(s.Dv, k), P = load(s.P, k);
        // limitNormal(), regular case.
        // Tests on squared lengths (as the scalar code): 3 square roots per
        // point instead of 9.
        const V3 Nr = cross(Du, Dv);
        const double s2 = maxOf(dot(Du, Du), dot(Dv, Dv));
        const double len2 = dot(Nr, Nr);
        const double len = std::sqrt(len2);
        double bad = 0;
        bad = unless(bad, finite(len2));
        bad = unless(bad, len2 > 1e-24 * s2 * s2);
        bad = unless(bad, len2 > 0);
        const double invLen = 1.0 / len;
        const V3 nrm = Nr * invLen;
        V3 dSdu = Du, dSdv = Dv, Pd = P;
        double off = 0;
        if (ACTIVE) {
            off = scale * (h[k] - mid);
            Pd = P + off * nrm;
            const double hu = hs[k] * s.uvDu[0][k] + ht[k] * s.uvDu[1][k];
            const double hv = hs[k] * s.uvDv[0][k] + ht[k] * s.uvDv[1][k];
            const V3 Duu = load(s.Duu, k), Duv = load(s.Duv, k), Dvv = load(s.Dvv, k);
            const V3 Nu = cross(Duu, Dv) + cross(Du, Duv);
            const V3 Nv = cross(Duv, Dv) + cross(Du, Dvv);
            const V3 nu = (Nu - nrm * dot(nrm, Nu)) * invLen;
            const V3 nv = (Nv - nrm * dot(nrm, Nv)) * invLen;
            dSdu = Du + scale * hu * nrm + off * nu;
            dSdv = Dv + scale * hv * nrm + off * nv;
        }
        const V3 Ns = cross(dSdu, dSdv);
        const double sc2 = maxOf(dot(dSdu, dSdu), dot(dSdv, dSdv));
        const double ln2 = dot(Ns, Ns);
        double useNs = 1;
        useNs = only(useNs, ln2 > 1e-24 * sc2 * sc2);
        useNs = only(useNs, finite(ln2));
        const V3 N = select(useNs != 0, Ns * (1.0 / std::sqrt(ln2)), nrm);
        // tangentFrame(), without its last resort.
        const double ax = s.uvDu[0][k], ay = s.uvDu[1][k], bx = s.uvDv[0][k], by = s.uvDv[1][k];
        const double det = ax * by - bx * ay;
        const double scaleJ = maxOf(maxOf(maxOf(std::abs(ax), std::abs(ay)), std::abs(bx)), std::abs(by));
        bad = unless(bad, finite(scaleJ));
        const double invDet = 1.0 / det;
        const V3 T0 = (dSdu * by - dSdv * ay) * invDet;
        const V3 B0 = (-dSdu * bx + dSdv * ax) * invDet;
        const V3 Tp = T0 - N * dot(N, T0);
        const double lp2 = dot(Tp, Tp);
        double ok = 1;
        ok = only(ok, std::abs(det) > 1e-12 * scaleJ * scaleJ);
        ok = only(ok, scaleJ > 0);
        ok = only(ok, !(lp2 <= 1e-24 * dot(T0, T0)));
        ok = only(ok, finite(lp2));
        double w = dot(cross(N, Tp), B0) < 0.0 ? -1.0 : 1.0;
        w = ok != 0 ? w : 1.0;
        const V3 Tf = dSdu - N * dot(N, dSdu);
        const double lf2 = dot(Tf, Tf);
        bad = ok != 0 ? bad : unless(bad, lf2 > 0.0);
        const V3 T = select(ok != 0, Tp, Tf);
        const double l = length(T);
        const V3 r = T * (1.0 / l);
        bad = unless(bad, l > 0);
        bad = unless(bad, finite(l));
        bad = unless(bad, finite(r.x + r.y + r.z));
        slow[k] = bad;
        store(out.P, k, Pd);
        store(out.N, k, N);
        store(out.T, k, r);
        out.T[3][k] = w;
        out.uv[0][k] = s.uv[0][k];
        out.uv[1][k] = s.uv[1][k];
        out.offset[k] = off;
        for (int c = 0; c < 3; ++c) {
            dS[c][k] = (&dSdu.x)[c];
            dS[3 + c][k] = (&dSdv.x)[c];
        }
        dS[6][k] = invDet;
    }
    // The UV scale (|T0|, |B0| above) where the Jacobian is regular, else 1,
    // in a loop of its own: in the one above, GCC turns the shared
    // comparisons into a chain of booleans it does not vectorise.
    for (int k = 0; k < n; ++k) {
        const V3 dSdu = load(dS, k), dSdv = {dS[3][k], dS[4][k], dS[5][k]};
        const double ax = s.uvDu[0][k], ay = s.uvDu[1][k], bx = s.uvDv[0][k], by = s.uvDv[1][k];
        const double det = ax * by - bx * ay;
        const double scaleJ = maxOf(maxOf(maxOf(std::abs(ax), std::abs(ay)), std::abs(bx)), std::abs(by));
        const double invDet = dS[6][k];
        double sx = length((dSdu * by - dSdv * ay) * invDet), sy = length((-dSdu * bx + dSdv * ax) * invDet);
        sx = sx > 0 ? sx : 1.0;  // false for NaN too
        sy = sy > 0 ? sy : 1.0;
        sx = finite(sx) ? sx : 1.0;
        sy = finite(sy) ? sy : 1.0;
        const bool regular = std::abs(det) > 1e-12 * scaleJ * scaleJ;
        sx = regular ? sx : 1.0;
        sy = regular ? sy : 1.0;
        out.uvScale[0][k] = scaleJ > 0 ? sx : 1.0;
        out.uvScale[1][k] = scaleJ > 0 ? sy : 1.0;
    }
}
SUBDISP_BATCH_KERNEL void surfaceKernelDisplaced(const LimitBatch& __restrict s, int n, const double* __restrict h,
                                                 const double* __restrict hs, const double* __restrict ht, double scale,
                                                 double mid, SurfaceBatch& __restrict out, double* __restrict slow) {
    surfaceKernel<true>(s, n, h, hs, ht, scale, mid, out, slow);
}
SUBDISP_BATCH_KERNEL void surfaceKernelLimit(const LimitBatch& __restrict s, int n, SurfaceBatch& __restrict out,
                                             double* __restrict slow) {
    surfaceKernel<false>(s, n, nullptr, nullptr, nullptr, 0.0, 0.0, out, slow);
}
}  // namespace

void evalSurfaceBatch(const FaceEvaluator& ev, const double* u, const double* v, int n, const Displacement& disp,
                      SurfaceBatch& out) {
    constexpr int K = SurfaceBatch::kMax;
    assert(n <= K);
    LimitBatch& s = out.limit;
    ev.evaluateBatch(u, v, n, s);
    double h[K], hs[K], ht[K];
    double slow[K];
    if (disp.active()) {
        disp.map->sampleGradBatch(s.uv[0], s.uv[1], n, h, hs, ht);
        surfaceKernelDisplaced(s, n, h, hs, ht, disp.scale, disp.midlevel, out, slow);
    } else {
        surfaceKernelLimit(s, n, out, slow);
    }
    for (int k = 0; k < n; ++k) {
        if (slow[k] == 0) continue;
        SurfacePoint sp;
        evalSurface(ev, u[k], v[k], disp, sp, true);
        for (int c = 0; c < 3; ++c) {
            out.P[c][k] = sp.P[c];
            out.N[c][k] = sp.N[c];
        }
        for (int c = 0; c < 4; ++c) out.T[c][k] = sp.T[c];
        out.uv[0][k] = sp.uv.x;
        out.uv[1][k] = sp.uv.y;
        out.uvScale[0][k] = sp.uvScale.x;
        out.uvScale[1][k] = sp.uvScale.y;
        out.offset[k] = sp.offset;
    }
}

namespace {
// regularLimitNormal() and the displaced position for points [0, n);
// slow[k] = 1 where the normal is not regular.
template <bool ACTIVE>
SUBDISP_ALWAYS_INLINE void positionKernel(const PositionBatch& __restrict s, int n, const double* __restrict h,
                                          double scale, double mid, PositionSurfaceBatch& __restrict out,
                                          double* __restrict slow) {
    for (int k = 0; k < n; ++k) {
        const V3 Du = load(s.Du, k), Dv = load(s.Dv, k), P = load(s.P, k);
        const V3 Nr = cross(Du, Dv);
        const double len2 = dot(Nr, Nr);
        const double s2 = maxOf(dot(Du, Du), dot(Dv, Dv));
        double bad = 0;
        bad = unless(bad, finite(len2));
        bad = unless(bad, len2 > 1e-24 * s2 * s2);
        bad = unless(bad, len2 > 0);
        const V3 nrm = Nr * (1.0 / std::sqrt(len2));
        const V3 Pd = ACTIVE ? P + (scale * (h[k] - mid)) * nrm : P;
        slow[k] = bad;
        store(out.P, k, Pd);
        store(out.baseN, k, nrm);
    }
}
SUBDISP_BATCH_KERNEL void positionKernelDisplaced(const PositionBatch& __restrict s, int n, const double* __restrict h,
                                                  double scale, double mid, PositionSurfaceBatch& __restrict out,
                                                  double* __restrict slow) {
    positionKernel<true>(s, n, h, scale, mid, out, slow);
}
SUBDISP_BATCH_KERNEL void positionKernelLimit(const PositionBatch& __restrict s, int n,
                                              PositionSurfaceBatch& __restrict out, double* __restrict slow) {
    positionKernel<false>(s, n, nullptr, 0.0, 0.0, out, slow);
}
}  // namespace

void evalSurfacePositionBatch(const FaceEvaluator& ev, const double* u, const double* v, int n,
                              const Displacement& disp, PositionSurfaceBatch& out) {
    constexpr int K = PositionSurfaceBatch::kMax;
    assert(n <= K);
    PositionBatch& s = out.limit;
    ev.evaluatePositionBatch(u, v, n, s);
    double slow[K];
    if (disp.active()) {
        double h[K];
        disp.map->sampleBatch(s.uv[0], s.uv[1], n, h);
        positionKernelDisplaced(s, n, h, disp.scale, disp.midlevel, out, slow);
    } else {
        positionKernelLimit(s, n, out, slow);
    }
    for (int k = 0; k < n; ++k) {
        if (slow[k] == 0) continue;
        glm::dvec3 bn;
        const glm::dvec3 P = evalSurfacePosition(ev, u[k], v[k], disp, &bn);
        for (int c = 0; c < 3; ++c) {
            out.P[c][k] = P[c];
            out.baseN[c][k] = bn[c];
        }
    }
}

glm::dvec3 evalSurfacePosition(const FaceEvaluator& ev, double u, double v, const Displacement& disp,
                               glm::dvec3* baseNormal) {
    LimitSample s;
    ev.evaluatePositionUV(u, v, s.P, s.Du, s.Dv, s.uv);
    if (!disp.active() && !baseNormal) return s.P;
    glm::dvec3 n;
    if (!regularLimitNormal(s.Du, s.Dv, n)) {
        ev.evaluate(u, v, s, true);  // degenerate: the fallback needs second derivatives
        n = limitNormal(s, ev.parameterization(), u, v);
    }
    if (baseNormal) *baseNormal = n;
    if (!disp.active()) return s.P;
    return s.P + disp.scale * (disp.map->sample(s.uv.x, s.uv.y) - disp.midlevel) * n;
}

}  // namespace subdisp
