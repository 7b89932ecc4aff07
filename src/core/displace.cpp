#include "core/displace.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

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
                        const glm::dvec2& stDv, const glm::dvec3& N) {
    double det = stDu.x * stDv.y - stDv.x * stDu.y;
    double scaleJ = std::max({std::abs(stDu.x), std::abs(stDu.y), std::abs(stDv.x), std::abs(stDv.y)});
    glm::dvec3 T, B;
    double w = 1.0;
    bool ok = std::abs(det) > 1e-12 * scaleJ * scaleJ && scaleJ > 0;
    if (ok) {
        T = (dSdu * stDv.y - dSdv * stDu.y) / det;
        B = (-dSdu * stDv.x + dSdv * stDu.x) / det;
        glm::dvec3 Tp = T - N * glm::dot(N, T);
        const double lp = glm::length(Tp);
        if (lp <= 1e-12 * glm::length(T) || !std::isfinite(lp)) ok = false;
        else {
            T = Tp;
            w = glm::dot(glm::cross(N, T), B) < 0.0 ? -1.0 : 1.0;
        }
    }
    if (!ok) {
        T = dSdu - N * glm::dot(N, dSdu);
        if (!(glm::length(T) > 1e-300)) T = dSdv - N * glm::dot(N, dSdv);
        w = 1.0;
    }
    // The common case without the fallback's cross product and square root.
    const double l = glm::length(T);
    if (l > 0 && std::isfinite(l)) {
        glm::dvec3 r = T / l;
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
                nu = (Nu - n * glm::dot(n, Nu)) / len;
                nv = (Nv - n * glm::dot(n, Nv)) / len;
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
        return;
    }
    glm::dvec3 Ns = glm::cross(dSdu, dSdv);
    double sc = std::max(glm::length(dSdu), glm::length(dSdv));
    double ln = glm::length(Ns);
    // Degenerate displaced frame: keep the limit normal (which has its own
    // fallback), so the result is always a unit vector.
    out.N = (ln > 1e-12 * sc * sc && std::isfinite(ln)) ? Ns / ln : n;
    out.T = tangentFrame(dSdu, dSdv, s.uvDu, s.uvDv, out.N);
    if (derivs) {
        derivs->dSdu = dSdu;
        derivs->dSdv = dSdv;
    }
}

glm::dvec3 evalSurfacePosition(const FaceEvaluator& ev, double u, double v, const Displacement& disp,
                               glm::dvec3* baseNormal) {
    LimitSample s;
    ev.evaluatePositionUV(u, v, s.P, s.Du, s.Dv, s.uv);
    if (!disp.active() && !baseNormal) return s.P;
    glm::dvec3 N = glm::cross(s.Du, s.Dv);
    double sc = std::max(glm::length(s.Du), glm::length(s.Dv));
    double len = glm::length(N);
    glm::dvec3 n;
    if (std::isfinite(len) && len > 1e-12 * sc * sc && len > 0) {
        n = N / len;  // the same value limitNormal() returns in this case
    } else {
        ev.evaluate(u, v, s, true);  // degenerate: the fallback needs second derivatives
        n = limitNormal(s, ev.parameterization(), u, v);
    }
    if (baseNormal) *baseNormal = n;
    if (!disp.active()) return s.P;
    return s.P + disp.scale * (disp.map->sample(s.uv.x, s.uv.y) - disp.midlevel) * n;
}

}  // namespace subdisp
