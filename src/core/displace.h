// Displacement of the limit surface by a height map, and the frames of the
// displaced surface:
//
//   S(u,v) = P(u,v) + scale * (h(st(u,v)) - midlevel) * n(u,v)
//
// with P the limit position, n its unit normal, st the limit UV, and h the
// bilinear height function of HeightMap (level 0). This one function is "the
// exact displaced surface" for tessellation, error measurement and the
// reference; everything else is an approximation of it.
//
// Normal of S, analytic:  dS/du = Du + s h_u n + s (h - m) n_u  (same for v),
//   h_u = dh/ds ds/du + dh/dt dt/du,  n_u = (N_u - n (n . N_u)) / |N|,
//   N = Du x Dv,  N_u = Duu x Dv + Du x Duv.
//   N_S = normalize(dS/du x dS/dv), falling back to n where it degenerates.
//
// Tangent frame (texture-mapping formulas): with the UV Jacobian
// J = [ds/du ds/dv; dt/du dt/dv], [T B] = [dS/du dS/dv] J^-1, i.e.
//   T = ( dS/du dt/dv - dS/dv dt/du) / det J,
//   B = (-dS/du ds/dv + dS/dv ds/du) / det J,
// then T is made orthogonal to the shading normal N_S and normalised, and the
// handedness w = sign((N_S x T) . B). |det J| ~ 0 (zero-area UVs, or no UVs):
// T = normalize(dS/du) projected, w = +1. Mirrored UVs give w = -1. Never NaN.
//
// UV scale: (|dS/ds|, |dS/dt|) = (|T|, |B|) before the projection, the
// object-space length of one unit of texture coordinate along s and t (what
// turns a parallax offset in object units into a UV offset; the GPU
// backend's evaluation shader uses the same formula, with the fallback for
// a degenerate Jacobian only). (1, 1) where det J ~ 0 or a length is zero
// or not finite.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "core/subdivision.h"
#include "core/texture.h"

namespace subdisp {

struct Displacement {
    const HeightMap* map = nullptr;  // not owned; null = no displacement
    double scale = 0.0;              // object units per unit of height
    double midlevel = 0.0;           // height value that means "no offset"
    bool active() const { return map != nullptr && !map->empty() && scale != 0.0; }
    // Offset range s*(h-m) over all heights of the map.
    double minOffset() const;
    double maxOffset() const;
    double maxAbsOffset() const;
};

struct SurfacePoint {
    glm::dvec3 P{0};      // displaced position
    glm::dvec3 N{0, 0, 1};  // unit shading normal of the displaced surface
    glm::dvec4 T{1, 0, 0, 1};  // unit tangent (xyz) + handedness (w = +-1)
    glm::dvec2 uv{0};
    glm::dvec2 uvScale{1, 1};  // (|dS/ds|, |dS/dt|), see above ((1, 1) when frame = false)
    glm::dvec3 baseP{0}, baseN{0, 0, 1};  // undisplaced limit position/normal
    double offset = 0;   // s * (h - m)
};

// Derivative-level quantities, for callers that need more than the point.
struct SurfaceDerivs {
    glm::dvec3 dSdu{0}, dSdv{0};
};

// Evaluates the exact displaced surface at (u, v) of the face bound to `ev`.
// `frame` = false skips the normal/tangent work (positions only; N = baseN).
void evalSurface(const FaceEvaluator& ev, double u, double v, const Displacement& disp, SurfacePoint& out,
                 bool frame = true, SurfaceDerivs* derivs = nullptr);

// evalSurface(ev, u[k], v[k], disp, ., true) for k < n <= kMax, to rounding
// (the AVX2 and AVX-512 copies fuse multiply-adds; simd_dispatch.h), in
// structure-of-arrays form: the common case (regular normal, regular
// tangent frame) runs in loops over points that vectorise; a point that
// needs one of the fallbacks is recomputed by evalSurface itself.
struct SurfaceBatch {
    static constexpr int kMax = LimitBatch::kMax;
    double P[3][kMax], N[3][kMax], T[4][kMax], uv[2][kMax], uvScale[2][kMax], offset[kMax];
    LimitBatch limit;  // scratch: the limit samples of the points
};
static_assert(SurfaceBatch::kMax <= HeightMap::kBatch);
void evalSurfaceBatch(const FaceEvaluator& ev, const double* u, const double* v, int n, const Displacement& disp,
                      SurfaceBatch& out);

// Position only: cheaper (first derivatives only). `baseNormal` (may be
// null) receives the unit normal of the undisplaced limit surface there.
glm::dvec3 evalSurfacePosition(const FaceEvaluator& ev, double u, double v, const Displacement& disp,
                               glm::dvec3* baseNormal = nullptr);

// evalSurfacePosition(ev, u[k], v[k], disp, &baseN) for k < n <= kMax, to
// rounding, for points in any order (the error measurement's samples): the
// regular normal in a loop that vectorises, a degenerate one (poles,
// collapsed edges) by evalSurfacePosition itself.
struct PositionSurfaceBatch {
    static constexpr int kMax = PositionBatch::kMax;
    double P[3][kMax], baseN[3][kMax];
    PositionBatch limit;  // scratch: the limit samples of the points
};
static_assert(PositionSurfaceBatch::kMax <= HeightMap::kBatch);
void evalSurfacePositionBatch(const FaceEvaluator& ev, const double* u, const double* v, int n,
                              const Displacement& disp, PositionSurfaceBatch& out);

// Tangent frame from surface derivatives and the UV Jacobian (see above);
// `uvScale` (may be null) receives the UV scale.
glm::dvec4 tangentFrame(const glm::dvec3& dSdu, const glm::dvec3& dSdv, const glm::dvec2& stDu,
                        const glm::dvec2& stDv, const glm::dvec3& N, glm::dvec2* uvScale = nullptr);

}  // namespace subdisp
