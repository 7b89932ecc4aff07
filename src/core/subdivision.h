// Subdivision: the OpenSubdiv view of a ControlMesh. Builds a
// Far::TopologyRefiner (creases, corners, holes, boundary interpolation and
// one face-varying channel for UVs) and a thread-safe
// Bfr::RefinerSurfaceFactory, and evaluates per-face limit surfaces of
// positions and UVs with first and second derivatives, in double precision
// (meshes far from the origin keep their digits).
//
// Parameterization: (u, v) is Bfr's per-face parameterization: the unit
// square for quads, the unit triangle for triangles (Loop and Catmark
// triangles), and quad sub-faces of edge length 0.5 for Catmark n-gons.
// Derivatives are with respect to those (u, v).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>
#include <opensubdiv/bfr/surfaceFactoryCache.h>
#include <opensubdiv/far/topologyRefiner.h>

#include "core/mesh.h"
#include "core/result.h"

namespace subdisp {

namespace Bfr = OpenSubdiv::Bfr;
namespace Far = OpenSubdiv::Far;

// Builds a fresh refiner (base level only) from a mesh. Used by Subdivision
// and by code that needs to refine independently (Far cross-checks).
// `warnings` receives OpenSubdiv's topology warnings and ours (crease edges
// that are not mesh edges, non-manifold edges/vertices, ...).
// Faces that OpenSubdiv 3.5.0's Bfr cannot build a surface for without
// reading uninitialised memory (a valence-2 interior corner with a boundary
// and a crease around it); Subdivision::create() rejects meshes
// that have any.
std::vector<int> bfrUnsafeFaces(const Far::TopologyLevel& level);

Result<std::unique_ptr<Far::TopologyRefiner>> createRefiner(const ControlMesh& mesh,
                                                            std::vector<std::string>* warnings = nullptr);

struct TopologySummary {
    int nonManifoldEdges = 0, nonManifoldVertices = 0;
    int boundaryEdges = 0, holes = 0, facesWithoutLimit = 0;
    int extraordinaryVertices = 0, maxValence = 0, maxFaceSize = 0;
    int uvSeamEdges = 0;
};

// Where the faces of a refined cage (see Subdivision::refined) lie in the
// user's control mesh: refined face f is the image of a sub-domain of base
// face baseFace[f], given by the base-face (u,v) of its corners (4 for
// quads, mapped bilinearly -- exact, the sub-domains are parallelograms in
// Bfr's parameter space -- or 3 for triangles, mapped affinely).
struct PatchMap {
    int level = 0;
    std::vector<int32_t> baseFace;
    std::vector<glm::dvec2> corners;  // 4 per refined face (triangles repeat the last)
    std::vector<uint8_t> numCorners;
};

class Subdivision {
public:
    // Bfr's approximation level near extraordinary vertices: below it Bfr's
    // patches approximate the limit surface (docs/benchmarks.md, "What
    // exact means"). kApproxLevelSmooth is the tessellator's; the accuracy
    // benchmark measures every method (Far's exact limit masks included)
    // against a surface at kApproxLevelExact, the most Bfr allows (a level
    // above Bfr's sharp level, 6, raises that too: create()).
    static constexpr int kApproxLevelSmooth = 4;
    static constexpr int kApproxLevelExact = 10;
    static constexpr int kApproxLevelMax = 10;
    // A valence or face size past this is warned about (create()): its
    // patches are slow to set up.
    static constexpr int kSlowValence = 512;
    static Result<std::unique_ptr<Subdivision>> create(const ControlMesh& mesh,
                                                       std::vector<std::string>* warnings = nullptr,
                                                       int approxLevelSmooth = kApproxLevelSmooth);
    // The same limit surface over a cage refined `level` times (Far uniform
    // refinement: positions, UVs, crease and corner sharpness decayed per
    // level, holes). Its faces are smaller patches, so per-face rates adapt
    // at a finer granularity. baseFaceOf/toBaseParam map results back. The
    // approximation level is base's unless one is given (>= 0).
    static Result<std::unique_ptr<Subdivision>> refined(const Subdivision& base, int level,
                                                        int approxLevelSmooth = -1);
    int approxLevelSmooth() const { return approxLevel_; }

    int patchLevel() const { return patchMap_.level; }
    // Whether FaceEvaluator may use subdisp's own regular-patch kernels
    // (default true). Off: every point goes through Bfr's general path --
    // the "before" of the benchmarks.
    void setFastEvaluation(bool on) { fastEvaluation_ = on; }
    bool fastEvaluation() const { return fastEvaluation_; }
    // Whether regular patches whose Bfr points are not the plain bicubic
    // (boundaries, sharp creases) get fitted points and the fast kernels
    // (default) or stay on Bfr's general path (the "before" of a benchmark).
    void setFitRegularPatches(bool on) { fitRegular_ = on; }
    bool fitRegularPatches() const { return fitRegular_; }
    int baseFaceOf(int f) const { return patchMap_.level ? patchMap_.baseFace[f] : f; }
    glm::dvec2 toBaseParam(int f, glm::dvec2 uv) const;
    int numBaseFaces() const { return patchMap_.level ? baseFaces_ : numFaces(); }
    Subdivision(const Subdivision&) = delete;
    Subdivision& operator=(const Subdivision&) = delete;

    const ControlMesh& mesh() const { return mesh_; }
    const Far::TopologyRefiner& refiner() const { return *refiner_; }
    const Far::TopologyLevel& base() const { return refiner_->GetLevel(0); }
    const Bfr::SurfaceFactory& factory() const { return *factory_; }
    bool hasUVs() const { return mesh_.hasUVs(); }
    int numFaces() const { return base().GetNumFaces(); }
    int numEdges() const { return base().GetNumEdges(); }
    int numVertices() const { return base().GetNumVertices(); }
    bool faceHasLimit(int f) const { return hasLimit_[f] != 0; }
    const TopologySummary& summary() const { return summary_; }

    // Whether the UV values of edge e's two ends are the same on all of its
    // faces (false on a UV seam). Always true without UVs.
    bool edgeUVContinuous(int e) const { return uvSeam_.empty() || !uvSeam_[e]; }

    // 3 doubles per control vertex; 2 doubles per UV value.
    const double* controlPoints() const { return &mesh_.positions[0].x; }
    const double* uvValues() const { return mesh_.uvs.empty() ? nullptr : &mesh_.uvs[0].x; }

private:
    Subdivision() = default;
    ControlMesh mesh_;
    std::unique_ptr<Far::TopologyRefiner> refiner_;
    std::unique_ptr<Bfr::SurfaceFactory> factory_;
    std::vector<uint8_t> hasLimit_, uvSeam_;
    TopologySummary summary_;
    PatchMap patchMap_;
    int baseFaces_ = 0;
    int approxLevel_ = kApproxLevelSmooth;
    bool fastEvaluation_ = true;
    bool fitRegular_ = true;
};

// Everything one evaluation gives: position and derivatives, UV and its
// first derivatives (zero without UVs).
struct LimitSample {
    glm::dvec3 P, Du, Dv, Duu, Duv, Dvv;
    glm::dvec2 uv, uvDu, uvDv;
};

// Structure-of-arrays results of FaceEvaluator::evaluateBatch for up to
// kMax points: [component][point], so loops over points vectorise.
struct LimitBatch {
    static constexpr int kMax = 64;
    double P[3][kMax], Du[3][kMax], Dv[3][kMax], Duu[3][kMax], Duv[3][kMax], Dvv[3][kMax];
    double uv[2][kMax], uvDu[2][kMax], uvDv[2][kMax];
};

// The same for positions only (FaceEvaluator::evaluatePositionBatch): what
// a point of the displaced surface needs, without second derivatives and
// UV derivatives.
struct PositionBatch {
    static constexpr int kMax = LimitBatch::kMax;
    double P[3][kMax], Du[3][kMax], Dv[3][kMax], uv[2][kMax];
};

// A face's patch points (DIM values per point): inline for up to 16 points
// of 3 values (a regular patch), on the heap beyond, so that binding a
// regular face allocates nothing and a Tessellator's tear-down frees nothing
// per face.
class PatchPoints {
public:
    void resize(size_t n) {
        n_ = n;
        if (n > kInline) heap_.resize(n);
    }
    size_t size() const { return n_; }
    double* data() { return n_ > kInline ? heap_.data() : inline_; }
    const double* data() const { return n_ > kInline ? heap_.data() : inline_; }
    double* begin() { return data(); }
    double* end() { return data() + n_; }
    const double* begin() const { return data(); }
    const double* end() const { return data() + n_; }
    double& operator[](size_t i) { return data()[i]; }
    double operator[](size_t i) const { return data()[i]; }

private:
    static constexpr size_t kInline = 16 * 3;
    double inline_[kInline];
    std::vector<double> heap_;
    size_t n_ = 0;
};

// Evaluates one face at a time. Holds the face's Surfaces and patch points;
// bind() reuses its buffers, so evaluating many faces allocates only when a
// face needs more patch points than any before. One per thread.
class FaceEvaluator {
public:
    explicit FaceEvaluator(const Subdivision& sd) : sd_(&sd) {}
    // Not copyable: copies are never needed, and copying a bound one (its
    // Bfr::Surface members, OpenSubdiv 3.5.0) ended in a double free when
    // tried.
    FaceEvaluator(const FaceEvaluator&) = delete;
    FaceEvaluator& operator=(const FaceEvaluator&) = delete;
    // False when the face has no limit surface (hole, or boundary face with
    // boundary interpolation "none").
    bool bind(int face);
    int face() const { return face_; }
    Bfr::Parameterization parameterization() const { return pos_.GetParameterization(); }
    // (u, v) must lie in the face's parameter domain.
    void evaluate(double u, double v, LimitSample& out, bool secondDerivatives = true) const;
    // evaluate(u[k], v[k], ., true) for k < n <= LimitBatch::kMax, to
    // rounding (the B-spline kernels in power form in v in every copy, fused
    // multiply-adds in the AVX2 and AVX-512 ones), into out[.][k]. The
    // regular-patch kernels evaluate each point in full, in loops over the
    // points that the compiler vectorises (in any order of the points: no
    // state is kept between calls).
    void evaluateBatch(const double* u, const double* v, int n, LimitBatch& out) const;
    // Position, first derivatives and the UV value only (no UV derivatives,
    // no second derivatives): what a position on the displaced surface needs.
    void evaluatePositionUV(double u, double v, glm::dvec3& P, glm::dvec3& Du, glm::dvec3& Dv, glm::dvec2& uv) const;
    // evaluatePositionUV(u[k], v[k], ...) for k < n <= PositionBatch::kMax,
    // to rounding, for points in any order (each point in full, Horner's
    // rule in v then in u; no row cache), in loops the compiler vectorises.
    void evaluatePositionBatch(const double* u, const double* v, int n, PositionBatch& out) const;
    // Control-point bounds of the bound face (the limit surface lies inside).
    void controlBounds(glm::dvec3& lo, glm::dvec3& hi) const;
    // Bounds of the UV patch points (the limit UVs of the face lie inside);
    // false without UVs.
    bool uvBounds(glm::dvec2& lo, glm::dvec2& hi) const;
    bool isRegular() const { return pos_.IsRegular(); }
    // Whether the bound face's positions are evaluated by subdisp's own
    // bicubic B-spline code (regular faces) instead of Bfr's general path.
    // Chosen in bind() only after the two agree at test points.
    bool fastPositions() const { return posKind_ == 1; }
    // The paths chosen for positions and UVs (see posKind_ below), for tests.
    int positionKernel() const { return posKind_; }
    int uvKernel() const { return uvKind_; }
    // Whether the kernel's points were fitted from Bfr's surface (a regular
    // patch at a boundary or sharp crease; see chooseKind), for tests.
    bool positionsFitted() const { return posFitted_; }
    bool uvsFitted() const { return uvFitted_; }

private:
    const Subdivision* sd_;
    int face_ = -1;
    Bfr::Surface<double> pos_, uv_;
    PatchPoints posPatch_, uvPatch_;
    bool haveUV_ = false;
    // Fast paths: 0 = Bfr, 1 = bicubic B-spline on 16 points (Far's
    // row-major order, face corners at points 5, 6, 10, 9), 2 = bilinear on 4,
    // 3 = a B-spline patch whose points form an affine grid (UVs only): affine.
    int posKind_ = 0, uvKind_ = 0;
    bool posFitted_ = false, uvFitted_ = false;
    // Row cache of the scalar B-spline code (evaluate()): the four v-curves
    // (value, d/dv, d2/dv2) of the last v evaluated, so points of equal v
    // pay the v-pass once. The batch kernels neither read nor write it: they
    // evaluate every point in full, and their results (power form in v,
    // fused multiply-adds) differ from the scalar code's in the last bits.
    mutable double rowV_ = -1.0, rowUV_ = -1.0;
    mutable double rowP_[3][4][3], rowT_[3][4][2];
    // The B-spline kernels' points in power form in u (powerInU; the scalar
    // code) and in u and v (powerInV; the batch kernels), set by bind() for
    // kind 1.
    double posPow_[16 * 3], uvPow_[16 * 2];
    double posPowV_[4][4][3], uvPowV_[4][4][2];
};

// Unit normal of the limit surface at a sample. Regular when
// |Du x Dv|^2 > 1e-24 max(|Du|^2,|Dv|^2)^2 (|Du x Dv| > 1e-12 max(|Du|,|Dv|)^2
// in squares: no square roots for the test), and then exactly
// (Du x Dv) * (1/|Du x Dv|). Where Du x Dv degenerates
// (poles, collapsed edges, smooth corners) it uses the first non-degenerate
// term of the Taylor expansion of the normal toward the face's interior
// (second derivatives), then any unit vector perpendicular to a non-zero
// tangent; never NaN.
glm::dvec3 limitNormal(const LimitSample& s, const Bfr::Parameterization& param, double u, double v);
// limitNormal()'s regular case alone, from first derivatives: true and the
// normal when the test above holds (for callers without second derivatives).
bool regularLimitNormal(const glm::dvec3& Du, const glm::dvec3& Dv, glm::dvec3& n);

}  // namespace subdisp
