#include "core/subdivision.h"
#include "core/io_mesh.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <shared_mutex>

#include <glm/geometric.hpp>
#include <opensubdiv/far/error.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#include <opensubdiv/sdc/options.h>

namespace subdisp {
namespace {

namespace Sdc = OpenSubdiv::Sdc;

// Far reports through global callbacks; route them to the caller of the
// current createRefiner() on this thread.
thread_local std::vector<std::string>* tlFarMessages = nullptr;
thread_local std::string* tlFarError = nullptr;

void farErrorCallback(Far::ErrorType, const char* msg) {
    if (tlFarError && tlFarError->empty()) *tlFarError = msg;
}
void farWarningCallback(const char* msg) {
    if (tlFarMessages) tlFarMessages->push_back(msg);
}

Sdc::SchemeType sdcScheme(Scheme s) {
    switch (s) {
        case Scheme::Loop: return Sdc::SCHEME_LOOP;
        case Scheme::Bilinear: return Sdc::SCHEME_BILINEAR;
        default: return Sdc::SCHEME_CATMARK;
    }
}

Sdc::Options sdcOptions(const ControlMesh& m) {
    Sdc::Options o;
    switch (m.boundary) {
        case BoundaryInterp::None: o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_NONE); break;
        case BoundaryInterp::EdgeOnly: o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY); break;
        case BoundaryInterp::EdgeAndCorner:
            o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
            break;
    }
    o.SetFVarLinearInterpolation(static_cast<Sdc::Options::FVarLinearInterpolation>(static_cast<int>(m.fvarInterp)));
    if (m.smoothTriangles) o.SetTriangleSubdivision(Sdc::Options::TRI_SUB_SMOOTH);
    return o;
}

using ThreadSafeCache =
    Bfr::SurfaceFactoryCacheThreaded<std::shared_mutex, std::shared_lock<std::shared_mutex>,
                                     std::unique_lock<std::shared_mutex>>;
using Factory = Bfr::RefinerSurfaceFactory<ThreadSafeCache>;

}  // namespace

Result<std::unique_ptr<Far::TopologyRefiner>> createRefiner(const ControlMesh& m, std::vector<std::string>* warnings) {
    Status valid = validate(m);
    if (!valid) return valid.error();

    std::vector<int32_t> creasePairs;
    std::vector<float> creaseWeights;
    for (const Crease& c : m.creases) {
        creasePairs.push_back(c.v0);
        creasePairs.push_back(c.v1);
        creaseWeights.push_back(c.sharpness);
    }
    std::vector<int32_t> cornerVerts;
    std::vector<float> cornerWeights;
    for (const Corner& c : m.corners) {
        cornerVerts.push_back(c.v);
        cornerWeights.push_back(c.sharpness);
    }
    Far::TopologyDescriptor desc;
    desc.numVertices = m.numVertices();
    desc.numFaces = m.numFaces();
    desc.numVertsPerFace = m.faceSizes.data();
    desc.vertIndicesPerFace = m.faceVerts.data();
    desc.numCreases = static_cast<int>(m.creases.size());
    desc.creaseVertexIndexPairs = creasePairs.data();
    desc.creaseWeights = creaseWeights.data();
    desc.numCorners = static_cast<int>(m.corners.size());
    desc.cornerVertexIndices = cornerVerts.data();
    desc.cornerWeights = cornerWeights.data();
    desc.numHoles = static_cast<int>(m.holes.size());
    desc.holeIndices = m.holes.data();
    Far::TopologyDescriptor::FVarChannel uvChannel;
    if (m.hasUVs()) {
        uvChannel.numValues = static_cast<int>(m.uvs.size());
        uvChannel.valueIndices = m.faceUVs.data();
        desc.numFVarChannels = 1;
        desc.fvarChannels = &uvChannel;
    }

    using RF = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    std::vector<std::string> farWarnings;
    std::string farError;
    tlFarMessages = &farWarnings;
    tlFarError = &farError;
    Far::SetErrorCallback(farErrorCallback);
    Far::SetWarningCallback(farWarningCallback);
    std::unique_ptr<Far::TopologyRefiner> refiner(
        RF::Create(desc, RF::Options(sdcScheme(m.scheme), sdcOptions(m))));
    tlFarMessages = nullptr;
    tlFarError = nullptr;
    if (!refiner) {
        if (farError.empty()) farError = "topology rejected";
        return makeError(m.sourcePath, "OpenSubdiv cannot build the topology: " + farError);
    }
    if (warnings) {
        for (const std::string& w : farWarnings) warnings->push_back(makeError(m.sourcePath, "OpenSubdiv: " + w).message);
        const Far::TopologyLevel& L = refiner->GetLevel(0);
        int missing = 0;
        for (const Crease& c : m.creases)
            if (L.FindEdge(c.v0, c.v1) == OpenSubdiv::Far::INDEX_INVALID) {
                if (missing < 3)
                    warnings->push_back(makeError(m.sourcePath, "crease " + std::to_string(c.v0) + "-" +
                                                                    std::to_string(c.v1) +
                                                                    " is not an edge of the mesh; ignored")
                                            .message);
                ++missing;
            }
        if (missing > 3)
            warnings->push_back(makeError(m.sourcePath, std::to_string(missing) + " crease tags name no mesh edge").message);
    }
    return refiner;
}

Result<std::unique_ptr<Subdivision>> Subdivision::create(const ControlMesh& mesh, std::vector<std::string>* warnings) {
    auto refiner = createRefiner(mesh, warnings);
    if (!refiner) return refiner.error();
    std::unique_ptr<Subdivision> sd(new Subdivision());
    sd->mesh_ = mesh;
    sd->refiner_ = std::move(refiner.value());
    Bfr::SurfaceFactory::Options fo;
    fo.SetDefaultFVarID(0);
    // Bfr represents faces around extraordinary vertices by regular patches
    // down to this level and Gregory patches below it. The default (2) moves
    // limit positions at refined vertices by up to 1.7e-3 of the diagonal on
    // the cube; 4 makes them agree with Far's exact limit masks to 1e-15 and
    // normals to 2e-3 (tests/test_subdivision.cpp), for a few more patch points.
    fo.SetApproxLevelSmooth(kApproxLevelSmooth);
    sd->factory_ = std::make_unique<Factory>(*sd->refiner_, fo);

    const Far::TopologyLevel& L = sd->base();
    TopologySummary& S = sd->summary_;
    sd->hasLimit_.resize(L.GetNumFaces());
    for (int f = 0; f < L.GetNumFaces(); ++f) {
        sd->hasLimit_[f] = sd->factory_->FaceHasLimitSurface(f) ? 1 : 0;
        if (L.IsFaceHole(f)) ++S.holes;
        if (!sd->hasLimit_[f]) ++S.facesWithoutLimit;
        S.maxFaceSize = std::max(S.maxFaceSize, L.GetFaceVertices(f).size());
    }
    for (int e = 0; e < L.GetNumEdges(); ++e) {
        if (L.IsEdgeNonManifold(e)) ++S.nonManifoldEdges;
        if (L.IsEdgeBoundary(e)) ++S.boundaryEdges;
    }
    for (int v = 0; v < L.GetNumVertices(); ++v) {
        if (L.IsVertexNonManifold(v)) ++S.nonManifoldVertices;
        int val = L.GetVertexEdges(v).size();
        S.maxValence = std::max(S.maxValence, val);
        if (!L.IsVertexValenceRegular(v)) ++S.extraordinaryVertices;
    }
    if (mesh.hasUVs()) {
        // An edge is a seam when its faces disagree on the UV values at its
        // ends (compared by value index, as the limit UV depends only on them).
        sd->uvSeam_.assign(L.GetNumEdges(), 0);
        for (int e = 0; e < L.GetNumEdges(); ++e) {
            auto faces = L.GetEdgeFaces(e);
            auto local = L.GetEdgeFaceLocalIndices(e);
            auto ev = L.GetEdgeVertices(e);
            int ref0 = -1, ref1 = -1;
            for (int k = 0; k < faces.size(); ++k) {
                auto fv = L.GetFaceVertices(faces[k]);
                auto fuv = L.GetFaceFVarValues(faces[k], 0);
                int i = local[k], j = (i + 1) % fv.size();
                int a = fuv[i], b = fuv[j];
                if (fv[i] != ev[0]) std::swap(a, b);
                if (k == 0) { ref0 = a; ref1 = b; }
                else if (a != ref0 || b != ref1) sd->uvSeam_[e] = 1;
            }
            if (sd->uvSeam_[e]) ++S.uvSeamEdges;
        }
    }
    if (warnings) {
        const std::string& p = mesh.sourcePath;
        if (S.nonManifoldEdges)
            warnings->push_back(makeError(p, std::to_string(S.nonManifoldEdges) +
                                                 " non-manifold edges (kept; OpenSubdiv treats them as sharp)").message);
        if (S.nonManifoldVertices)
            warnings->push_back(makeError(p, std::to_string(S.nonManifoldVertices) +
                                                 " non-manifold vertices (kept; treated as sharp)").message);
        int noLimit = S.facesWithoutLimit - S.holes;
        if (noLimit > 0)
            warnings->push_back(makeError(p, std::to_string(noLimit) +
                                                 " boundary faces have no limit surface (boundary interpolation 'none')").message);
    }
    return sd;
}

bool FaceEvaluator::bind(int face) {
    face_ = face;
    if (!sd_->faceHasLimit(face)) return false;
    haveUV_ = sd_->hasUVs();
    bool ok = haveUV_ ? sd_->factory().InitSurfaces(face, &pos_, &uv_) : sd_->factory().InitVertexSurface(face, &pos_);
    if (!ok || !pos_.IsValid()) return false;
    posPatch_.resize(static_cast<size_t>(pos_.GetNumPatchPoints()) * 3);
    pos_.PreparePatchPoints(sd_->controlPoints(), 3, posPatch_.data(), 3);
    if (haveUV_) {
        if (!uv_.IsValid()) return false;
        uvPatch_.resize(static_cast<size_t>(uv_.GetNumPatchPoints()) * 2);
        uv_.PreparePatchPoints(sd_->uvValues(), 2, uvPatch_.data(), 2);
    }
    return true;
}

void FaceEvaluator::evaluate(double u, double v, LimitSample& s, bool second) const {
    const double uv[2] = {u, v};
    if (second) {
        pos_.Evaluate(uv, posPatch_.data(), 3, &s.P.x, &s.Du.x, &s.Dv.x, &s.Duu.x, &s.Duv.x, &s.Dvv.x);
    } else {
        pos_.Evaluate(uv, posPatch_.data(), 3, &s.P.x, &s.Du.x, &s.Dv.x);
        s.Duu = s.Duv = s.Dvv = glm::dvec3(0);
    }
    if (haveUV_) {
        uv_.Evaluate(uv, uvPatch_.data(), 2, &s.uv.x, &s.uvDu.x, &s.uvDv.x);
    } else {
        s.uv = s.uvDu = s.uvDv = glm::dvec2(0);
    }
}

void FaceEvaluator::controlBounds(glm::dvec3& lo, glm::dvec3& hi) const {
    pos_.BoundControlPoints(posPatch_.data(), 3, &lo.x, &hi.x);
}

bool FaceEvaluator::uvBounds(glm::dvec2& lo, glm::dvec2& hi) const {
    if (!haveUV_) return false;
    lo = glm::dvec2(1e300);
    hi = glm::dvec2(-1e300);
    for (size_t i = 0; i + 1 < uvPatch_.size(); i += 2) {
        lo = glm::min(lo, glm::dvec2(uvPatch_[i], uvPatch_[i + 1]));
        hi = glm::max(hi, glm::dvec2(uvPatch_[i], uvPatch_[i + 1]));
    }
    return true;
}

glm::dvec3 limitNormal(const LimitSample& s, const Bfr::Parameterization& param, double u, double v) {
    glm::dvec3 N = glm::cross(s.Du, s.Dv);
    // The regular test uses first derivatives only, so that callers holding
    // only first derivatives (evalSurfacePosition) decide the same way.
    double scale1 = std::max(glm::length(s.Du), glm::length(s.Dv));
    double len = glm::length(N);
    if (std::isfinite(len) && len > 1e-12 * scale1 * scale1 && len > 0) return N / len;
    double scale = std::max({scale1, glm::length(s.Duu), glm::length(s.Duv), glm::length(s.Dvv)});
    // Taylor expansion of N(u + t dx, v + t dy) toward the interior:
    // N = Du x Dv + t (A x Dv + Du x B) + t^2 (A x B), A = Duu dx + Duv dy,
    // B = Duv dx + Dvv dy.
    glm::dvec2 c;
    if (param.GetType() == Bfr::Parameterization::TRI) c = {1.0 / 3.0, 1.0 / 3.0};
    else if (param.GetType() == Bfr::Parameterization::QUAD_SUBFACES) c = glm::floor(glm::dvec2(u, v)) + 0.25;
    else c = {0.5, 0.5};
    glm::dvec2 d = c - glm::dvec2(u, v);
    double dl = glm::length(d);
    d = dl > 1e-9 ? d / dl : glm::dvec2(std::sqrt(0.5));
    glm::dvec3 A = s.Duu * d.x + s.Duv * d.y, B = s.Duv * d.x + s.Dvv * d.y;
    glm::dvec3 N1 = glm::cross(A, s.Dv) + glm::cross(s.Du, B);
    double l1 = glm::length(N1);
    if (std::isfinite(l1) && l1 > 1e-12 * scale * scale && l1 > 0) return N1 / l1;
    glm::dvec3 N2 = glm::cross(A, B);
    double l2 = glm::length(N2);
    if (std::isfinite(l2) && l2 > 1e-12 * scale * scale && l2 > 0) return N2 / l2;
    // Any unit vector perpendicular to a non-zero tangent, else +Z.
    glm::dvec3 t = glm::length(s.Du) > 0 ? s.Du : s.Dv;
    if (glm::length(t) > 0 && std::isfinite(glm::length(t))) {
        glm::dvec3 a = std::abs(t.x) < 0.9 * glm::length(t) ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
        return glm::normalize(glm::cross(t, a));
    }
    return {0, 0, 1};
}

}  // namespace subdisp
