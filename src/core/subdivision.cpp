#include "core/subdivision.h"
#include "core/io_mesh.h"
#include "core/primvar.h"
#include "core/simd_dispatch.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <mutex>
#include <shared_mutex>

#include <glm/geometric.hpp>
#include <opensubdiv/far/error.h>
#include <opensubdiv/far/primvarRefiner.h>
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

std::vector<int> bfrUnsafeFaces(const Far::TopologyLevel& L) {
    // OpenSubdiv 3.5.0's Bfr::IrregularPatchBuilder mishandles the
    // self-overlapping neighbourhood of a face with a valence-2 interior
    // corner when the face also has a boundary edge and a crease around it
    // (upstream PR 1301). The test is what valgrind separates on the
    // regression shapes: of catmark_val2_interior's 19 faces with a valence-2
    // corner only faces 48 and 49 read uninitialised memory -- the two with a
    // boundary edge of their own and creases in their corner rings (faces 18
    // and 19 have creases but the boundary only in the ring; faces 37..47 a
    // boundary edge but no crease). Making those creases infinitely sharp
    // still fails; removing them does not.
    std::vector<int> out;
    for (int f = 0; f < L.GetNumFaces(); ++f) {
        auto fv = L.GetFaceVertices(f);
        bool val2 = false, boundary = false, sharp = false;
        for (int v : fv) val2 |= !L.IsVertexBoundary(v) && L.GetVertexEdges(v).size() == 2;
        // The same corner inside a non-manifold vertex (fuzz_obj): the face's
        // two edges at a corner both border one other face, a valence-2 fan.
        auto fe = L.GetFaceEdges(f);
        const int n = fe.size();
        for (int i = 0; i < n && !val2; ++i) {
            const int a = fe[(i + n - 1) % n], b = fe[i];  // the edges at corner i
            auto fa = L.GetEdgeFaces(a), fb = L.GetEdgeFaces(b);
            if (fa.size() != 2 || fb.size() != 2 || L.IsEdgeNonManifold(a) || L.IsEdgeNonManifold(b)) continue;
            const int ga = fa[0] == f ? fa[1] : fa[0], gb = fb[0] == f ? fb[1] : fb[0];
            val2 = ga == gb && ga != f;
        }
        for (int e : fe) boundary |= L.IsEdgeBoundary(e);
        if (!val2 || !boundary) continue;
        for (int v : fv)
            for (int g : L.GetVertexFaces(v))
                for (int e : L.GetFaceEdges(g))  // Far makes boundary edges sharp too
                    sharp |= !L.IsEdgeBoundary(e) && !L.IsEdgeNonManifold(e) && L.GetEdgeSharpness(e) > 0.0f;
        if (boundary && sharp) out.push_back(f);
    }
    return out;
}

Result<std::unique_ptr<Subdivision>> Subdivision::create(const ControlMesh& input, std::vector<std::string>* warnings,
                                                         int approxLevelSmooth) {
    if (approxLevelSmooth < 0 || approxLevelSmooth > kApproxLevelMax)
        return makeError(input.sourcePath, "approximation level " + std::to_string(approxLevelSmooth) +
                                               " is out of range (0.." + std::to_string(kApproxLevelMax) + ")");
    std::unique_ptr<Subdivision> sd(new Subdivision());
    sd->approxLevel_ = approxLevelSmooth;
    sd->mesh_ = input;
    splitSharedUVs(sd->mesh_);
    const ControlMesh& mesh = sd->mesh_;
    auto refiner = createRefiner(mesh, warnings);
    if (!refiner) return refiner.error();
    sd->refiner_ = std::move(refiner.value());
    Bfr::SurfaceFactory::Options fo;
    fo.SetDefaultFVarID(0);
    // Bfr represents faces around extraordinary vertices by regular patches
    // down to this level and Gregory patches below it. The default (2) moves
    // limit positions at refined vertices by up to 1.7e-3 of the diagonal on
    // the cube; 4 makes them agree with Far's exact limit masks to 1e-15 and
    // normals to 2e-3 (tests/test_subdivision.cpp), for a few more patch points.
    fo.SetApproxLevelSmooth(approxLevelSmooth);
    // Bfr refines irregular faces to the sharp level first and uses the
    // smooth level only below it (Far's primary and secondary levels), so a
    // smooth level above the sharp one (6 by default) acts as 6: it raises
    // both.
    fo.SetApproxLevelSharp(std::max(fo.GetApproxLevelSharp(), approxLevelSmooth));
    sd->factory_ = std::make_unique<Factory>(*sd->refiner_, fo);

    const Far::TopologyLevel& L = sd->base();
    std::vector<int> unsafe = bfrUnsafeFaces(L);
    if (!unsafe.empty()) {
        std::string list;
        for (size_t i = 0; i < unsafe.size() && i < 8; ++i) list += (i ? ", " : "") + std::to_string(unsafe[i]);
        if (unsafe.size() > 8) list += ", ... (" + std::to_string(unsafe.size()) + " faces)";
        return makeError(mesh.sourcePath,
                         "faces " + list +
                             ": a valence-2 interior vertex next to a boundary and a crease, which "
                             "OpenSubdiv 3.5.0's Bfr cannot evaluate (it reads uninitialised memory; fixed upstream "
                             "in OpenSubdiv PR 1301); remove the creases around them");
    }
    TopologySummary& S = sd->summary_;
    // Holes as the mesh tags them: Far also reports the faces that boundary
    // interpolation 'none' leaves without a limit as holes.
    std::vector<uint8_t> tagged(L.GetNumFaces(), 0);
    for (int32_t h : mesh.holes)
        if (h >= 0 && h < L.GetNumFaces()) tagged[h] = 1;
    sd->hasLimit_.resize(L.GetNumFaces());
    for (int f = 0; f < L.GetNumFaces(); ++f) {
        sd->hasLimit_[f] = sd->factory_->FaceHasLimitSurface(f) ? 1 : 0;
        if (tagged[f]) ++S.holes;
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
        // OpenSubdiv's irregular patches around a vertex of valence n (or in
        // an n-gon) cost O(n^2) per face to set up, so O(n^3) in all: here
        // 500 faces around a vertex take 1 s, 1,000 take 6 s, 2,000 a minute.
        // Said before the wait rather than refused (such poles are valid).
        if (S.maxValence > kSlowValence || S.maxFaceSize > kSlowValence)
            warnings->push_back(makeError(p, (S.maxValence >= S.maxFaceSize
                                                  ? "a vertex with " + std::to_string(S.maxValence) + " edges"
                                                  : "a face of " + std::to_string(S.maxFaceSize) + " sides") +
                                                 ": OpenSubdiv's patches there take time growing with the cube of "
                                                 "that (about 6 s at 1,000 here, a minute at 2,000)").message);
        int noLimit = S.facesWithoutLimit - S.holes;
        if (noLimit > 0)
            warnings->push_back(makeError(p, std::to_string(noLimit) +
                                                 " boundary faces have no limit surface (boundary interpolation 'none')").message);
    }
    return sd;
}

glm::dvec2 Subdivision::toBaseParam(int f, glm::dvec2 uv) const {
    if (!patchMap_.level) return uv;
    const glm::dvec2* c = &patchMap_.corners[4 * static_cast<size_t>(f)];
    if (patchMap_.numCorners[f] == 3) return c[0] + uv.x * (c[1] - c[0]) + uv.y * (c[2] - c[0]);
    return (1 - uv.x) * (1 - uv.y) * c[0] + uv.x * (1 - uv.y) * c[1] + uv.x * uv.y * c[2] + (1 - uv.x) * uv.y * c[3];
}

namespace {

using PrimD = Primvar<3>;

// Local parameter of a corner / edge midpoint / centre of a refined quad or
// triangle face (level >= 1), in that face's own Bfr parameterization.
glm::dvec2 localCorner(int n, int i) {
    static const glm::dvec2 quad[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    static const glm::dvec2 tri[3] = {{0, 0}, {1, 0}, {0, 1}};
    return n == 3 ? tri[i % 3] : quad[i % 4];
}

}  // namespace

Result<std::unique_ptr<Subdivision>> Subdivision::refined(const Subdivision& base, int level, int approxLevelSmooth) {
    if (level <= 0) return makeError(base.mesh().sourcePath, "refined(): level must be >= 1");
    const ControlMesh& bm = base.mesh();
    auto rr = createRefiner(bm);
    if (!rr) return rr.error();
    Far::TopologyRefiner& R = *rr.value();
    Far::TopologyRefiner::UniformOptions uo(level);
    uo.fullTopologyInLastLevel = true;
    R.RefineUniform(uo);

    // Positions and UVs through every level, in double.
    std::vector<PrimD> pos(R.GetNumVerticesTotal());
    for (int i = 0; i < bm.numVertices(); ++i)
        for (int k = 0; k < 3; ++k) pos[i].v[k] = bm.positions[i][k];
    std::vector<PrimD> uv;
    if (bm.hasUVs()) {
        uv.resize(R.GetNumFVarValuesTotal(0));
        for (size_t i = 0; i < bm.uvs.size(); ++i) { uv[i].v[0] = bm.uvs[i].x; uv[i].v[1] = bm.uvs[i].y; }
    }
    const PrimD* src = interpolateLevels(R, pos.data());
    const PrimD* usrc = uv.empty() ? nullptr : interpolateFaceVaryingLevels(R, uv.data());

    // Where each face of every level lies in its base face.
    const Far::TopologyLevel& L0 = R.GetLevel(0);
    std::vector<int32_t> faceBase(L0.GetNumFaces());
    std::vector<glm::dvec2> faceCorners(4 * static_cast<size_t>(L0.GetNumFaces()));
    std::vector<uint8_t> faceN(L0.GetNumFaces());
    for (int f = 0; f < L0.GetNumFaces(); ++f) faceBase[f] = f;
    for (int l = 1; l <= level; ++l) {
        const Far::TopologyLevel& P = R.GetLevel(l - 1);
        const Far::TopologyLevel& C = R.GetLevel(l);
        // What each child vertex is the child of: 0 vertex, 1 edge, 2 face.
        std::vector<int8_t> kind(C.GetNumVertices(), -1);
        std::vector<int32_t> parent(C.GetNumVertices(), -1);
        for (int v = 0; v < P.GetNumVertices(); ++v) {
            int c = P.GetVertexChildVertex(v);
            if (c >= 0) { kind[c] = 0; parent[c] = v; }
        }
        for (int e = 0; e < P.GetNumEdges(); ++e) {
            int c = P.GetEdgeChildVertex(e);
            if (c >= 0) { kind[c] = 1; parent[c] = e; }
        }
        // Loop refinement splits triangles without a face vertex (Vtr has no
        // face-child table to ask then).
        if (R.GetSchemeType() != Sdc::SCHEME_LOOP)
            for (int f = 0; f < P.GetNumFaces(); ++f) {
                int c = P.GetFaceChildVertex(f);
                if (c >= 0) { kind[c] = 2; parent[c] = f; }
            }
        std::vector<int32_t> cBase(C.GetNumFaces());
        std::vector<glm::dvec2> cCorners(4 * static_cast<size_t>(C.GetNumFaces()));
        std::vector<uint8_t> cN(C.GetNumFaces());
        for (int pf = 0; pf < P.GetNumFaces(); ++pf) {
            auto pverts = P.GetFaceVertices(pf);
            auto pedges = P.GetFaceEdges(pf);
            const int pn = pverts.size();
            Bfr::Parameterization bp = base.factory().GetFaceParameterization(faceBase[pf]);
            const bool qpolyBase = l == 1 && bp.GetType() == Bfr::Parameterization::QUAD_SUBFACES;
            for (int cf : P.GetFaceChildFaces(pf)) {
                auto cverts = C.GetFaceVertices(cf);
                const int cn = cverts.size();
                cBase[cf] = faceBase[pf];
                cN[cf] = static_cast<uint8_t>(cn);
                // Tile of a child of a base n-gon: the corner it touches.
                int tile = -1;
                if (qpolyBase)
                    for (int j = 0; j < cn; ++j)
                        if (kind[cverts[j]] == 0)
                            for (int i = 0; i < pn; ++i)
                                if (pverts[i] == parent[cverts[j]]) tile = i;
                for (int j = 0; j < 4; ++j) {
                    int cv = cverts[std::min(j, cn - 1)];
                    glm::dvec2 local(0.5);  // face centre unless found below
                    int idx = -1;
                    if (kind[cv] == 0) {
                        for (int i = 0; i < pn; ++i)
                            if (pverts[i] == parent[cv]) idx = i;
                    } else if (kind[cv] == 1) {
                        for (int i = 0; i < pn; ++i)
                            if (pedges[i] == parent[cv]) idx = i;
                    }
                    glm::dvec2 basePt;
                    if (l == 1) {
                        double c2[2];
                        if (qpolyBase) {
                            bp.GetVertexCoord(tile, c2);
                            glm::dvec2 o(c2[0], c2[1]);
                            if (kind[cv] == 0) basePt = o;
                            else if (kind[cv] == 1) basePt = o + (idx == tile ? glm::dvec2(0.5, 0) : glm::dvec2(0, 0.5));
                            else basePt = o + glm::dvec2(0.5);
                        } else if (kind[cv] == 0) {
                            bp.GetVertexCoord(idx, c2);
                            basePt = {c2[0], c2[1]};
                        } else if (kind[cv] == 1) {
                            bp.GetEdgeCoord(idx, 0.5, c2);
                            basePt = {c2[0], c2[1]};
                        } else {
                            bp.GetCenterCoord(c2);
                            basePt = {c2[0], c2[1]};
                        }
                    } else {
                        if (kind[cv] == 0) local = localCorner(pn, idx);
                        else if (kind[cv] == 1) local = 0.5 * (localCorner(pn, idx) + localCorner(pn, idx + 1));
                        const glm::dvec2* pc = &faceCorners[4 * static_cast<size_t>(pf)];
                        basePt = faceN[pf] == 3
                                     ? pc[0] + local.x * (pc[1] - pc[0]) + local.y * (pc[2] - pc[0])
                                     : (1 - local.x) * (1 - local.y) * pc[0] + local.x * (1 - local.y) * pc[1] +
                                           local.x * local.y * pc[2] + (1 - local.x) * local.y * pc[3];
                    }
                    cCorners[4 * static_cast<size_t>(cf) + j] = basePt;
                }
            }
        }
        faceBase = std::move(cBase);
        faceCorners = std::move(cCorners);
        faceN = std::move(cN);
    }

    // The refined cage as a ControlMesh.
    const Far::TopologyLevel& Lk = R.GetLevel(level);
    ControlMesh m;
    m.scheme = bm.scheme;
    m.boundary = bm.boundary;
    m.fvarInterp = bm.fvarInterp;
    m.smoothTriangles = bm.smoothTriangles;
    m.sourcePath = bm.sourcePath;
    for (int v = 0; v < Lk.GetNumVertices(); ++v) m.positions.push_back({src[v].v[0], src[v].v[1], src[v].v[2]});
    for (int f = 0; f < Lk.GetNumFaces(); ++f) {
        auto fv = Lk.GetFaceVertices(f);
        m.faceSizes.push_back(fv.size());
        for (int v : fv) m.faceVerts.push_back(v);
        int bf = faceBase[f];
        m.faceLines.push_back(bf < static_cast<int>(bm.faceLines.size()) ? bm.faceLines[bf] : 0);
        if (Lk.IsFaceHole(f)) m.holes.push_back(f);
        if (usrc)
            for (int u : Lk.GetFaceFVarValues(f, 0)) m.faceUVs.push_back(u);
    }
    if (usrc)
        for (int i = 0; i < Lk.GetNumFVarValues(0); ++i) m.uvs.push_back({usrc[i].v[0], usrc[i].v[1]});
    for (int e = 0; e < Lk.GetNumEdges(); ++e) {
        float sh = Lk.GetEdgeSharpness(e);
        if (sh > 0) {
            auto ev = Lk.GetEdgeVertices(e);
            m.creases.push_back({ev[0], ev[1], sh});
        }
    }
    for (int v = 0; v < Lk.GetNumVertices(); ++v) {
        float sh = Lk.GetVertexSharpness(v);
        if (sh > 0) m.corners.push_back({v, sh});
    }
    auto sd = create(m, nullptr, approxLevelSmooth >= 0 ? approxLevelSmooth : base.approxLevelSmooth());
    if (!sd) return sd.error();
    sd.value()->patchMap_.level = level;
    sd.value()->patchMap_.baseFace = std::move(faceBase);
    sd.value()->patchMap_.corners = std::move(faceCorners);
    sd.value()->patchMap_.numCorners = std::move(faceN);
    sd.value()->baseFaces_ = base.numFaces();
    return sd;
}

namespace {

// Uniform cubic B-spline basis and its first two derivatives at t.
SUBDISP_ALWAYS_INLINE void bsplineBasis(double t, double b[4], double d[4], double dd[4]) {
    constexpr double k6 = 1.0 / 6.0;
    const double s = 1.0 - t, t2 = t * t, t3 = t2 * t;
    b[0] = s * s * s * k6;
    b[1] = (3.0 * t3 - 6.0 * t2 + 4.0) * k6;
    b[2] = (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) * k6;
    b[3] = t3 * k6;
    d[0] = -0.5 * s * s;
    d[1] = 1.5 * t2 - 2.0 * t;
    d[2] = -1.5 * t2 + t + 0.5;
    d[3] = 0.5 * t2;
    dd[0] = s;
    dd[1] = 3.0 * t - 2.0;
    dd[2] = -3.0 * t + 1.0;
    dd[3] = t;
}

// The v-pass of the bicubic evaluation: rows[0..2][j] = sum_i {B, B', B''}(v)_i cp[i][j]
// (cp: B-spline points, or their power coefficients in u, powerInU()).
template <int DIM>
SUBDISP_ALWAYS_INLINE void bsplineRows(const double* cp, double v, double rows[3][4][DIM]) {
    double bv[4], dv[4], ddv[4];
    bsplineBasis(v, bv, dv, ddv);
    // Flat over (j, c), so the 4*DIM independent sums vectorise; each sum
    // still runs over i in order.
    constexpr int N = 4 * DIM;
    double r0[N], r1[N], r2[N];
    for (int jc = 0; jc < N; ++jc) r0[jc] = r1[jc] = r2[jc] = 0.0;
    for (int i = 0; i < 4; ++i)
        for (int jc = 0; jc < N; ++jc) {
            const double p = cp[N * i + jc];
            r0[jc] += bv[i] * p;
            r1[jc] += dv[i] * p;
            r2[jc] += ddv[i] * p;
        }
    for (int jc = 0; jc < N; ++jc) {
        rows[0][jc / DIM][jc % DIM] = r0[jc];
        rows[1][jc / DIM][jc % DIM] = r1[jc];
        rows[2][jc / DIM][jc % DIM] = r2[jc];
    }
}

// A bicubic patch's 16 B-spline points (row-major, row = v index) as
// power coefficients in u, row by row: row i is sum_k a[i][k] u^k. The
// v-pass (linear) then gives the rows' power coefficients, and the u-pass is
// Horner's rule: about half the operations of the B-spline basis in u and
// no basis to compute per point.
template <int DIM>
void powerInU(const double* cp, double* a) {
    constexpr double k6 = 1.0 / 6.0;
    for (int i = 0; i < 4; ++i)
        for (int c = 0; c < DIM; ++c) {
            const double c0 = cp[(4 * i) * DIM + c], c1 = cp[(4 * i + 1) * DIM + c];
            const double c2 = cp[(4 * i + 2) * DIM + c], c3 = cp[(4 * i + 3) * DIM + c];
            a[(4 * i) * DIM + c] = (c0 + 4.0 * c1 + c2) * k6;
            a[(4 * i + 1) * DIM + c] = (c2 - c0) * 0.5;
            a[(4 * i + 2) * DIM + c] = (c0 - 2.0 * c1 + c2) * 0.5;
            a[(4 * i + 3) * DIM + c] = (3.0 * (c1 - c2) + c3 - c0) * k6;
        }
}

// The u-pass of one point, component c, on rows in power form: value, d/du,
// d/dv and (SECOND) d2/du2, d2/dudv, d2/dv2, by Horner's rule: the scalar
// code's. (The batch kernels, powerBatch below, run the same u-pass on
// coefficients got by Horner's rule in v instead of a v-pass.)
template <int DIM, bool SECOND>
SUBDISP_ALWAYS_INLINE void uPass(const double rows[3][4][DIM], double u, int c, double s[6]) {
    const double a0 = rows[0][0][c], a1 = rows[0][1][c], a2 = rows[0][2][c], a3 = rows[0][3][c];
    const double b0 = rows[1][0][c], b1 = rows[1][1][c], b2 = rows[1][2][c], b3 = rows[1][3][c];
    s[0] = ((a3 * u + a2) * u + a1) * u + a0;
    s[1] = ((3.0 * a3) * u + 2.0 * a2) * u + a1;
    s[2] = ((b3 * u + b2) * u + b1) * u + b0;
    if (SECOND) {
        const double c0 = rows[2][0][c], c1 = rows[2][1][c], c2 = rows[2][2][c], c3 = rows[2][3][c];
        s[3] = (6.0 * a3) * u + 2.0 * a2;
        s[4] = ((3.0 * b3) * u + 2.0 * b2) * u + b1;
        s[5] = ((c3 * u + c2) * u + c1) * u + c0;
    }
}

// The u-pass, from those rows.
template <int DIM>
inline void bsplineColumns(const double rows[3][4][DIM], double u, double* P, double* Du, double* Dv, double* Duu,
                           double* Duv, double* Dvv) {
    for (int c = 0; c < DIM; ++c) {
        double q[6];
        uPass<DIM, true>(rows, u, c, q);
        P[c] = q[0];
        Du[c] = q[1];
        Dv[c] = q[2];
        if (Duu) {
            Duu[c] = q[3];
            Duv[c] = q[4];
            Dvv[c] = q[5];
        }
    }
}

template <int DIM>
SUBDISP_ALWAYS_INLINE void evalBilinear(const double* cp, double u, double v, double* P, double* Du, double* Dv) {
    for (int c = 0; c < DIM; ++c) {
        double p0 = cp[c], p1 = cp[DIM + c], p2 = cp[2 * DIM + c], p3 = cp[3 * DIM + c];
        P[c] = (1 - u) * (1 - v) * p0 + u * (1 - v) * p1 + u * v * p2 + (1 - u) * v * p3;
        Du[c] = (1 - v) * (p1 - p0) + v * (p2 - p3);
        Dv[c] = (1 - u) * (p3 - p0) + u * (p2 - p1);
    }
}

// A regular patch whose 16 points are an affine grid (UVs laid out as a
// regular grid, the common case) is the affine function through points 5,
// 6 and 9 (the face's corners (0,0), (1,0), (0,1)): cubic B-splines
// reproduce linear functions, so uv = p5 + u (p6 - p5) + v (p9 - p5).
template <int DIM>
SUBDISP_ALWAYS_INLINE void evalAffine(const double* cp, double u, double v, double* P, double* Du, double* Dv) {
    for (int c = 0; c < DIM; ++c) {
        const double a = cp[5 * DIM + c], bu = cp[6 * DIM + c] - a, bv = cp[9 * DIM + c] - a;
        P[c] = a + u * bu + v * bv;
        Du[c] = bu;
        Dv[c] = bv;
    }
}

// A patch in power form in u (powerInU) put in power form in v as well:
// b[m][k][c] is the coefficient of v^m u^k. The rows' B-spline-to-power
// transform, applied along v. bind() keeps it beside the power form in u
// (which the scalar code's row cache uses), so the batch kernels start from it.
//
// The batch kernels, compiled for SSE2, AVX2 and AVX-512 (simd_dispatch.h),
// evaluate each point of [0, n) in full, in one loop over the points that
// vectorises, whatever their order: Horner's rule in v for the four
// u-coefficients (and their v-derivatives), then in u. Sharing one v-pass among the points of a row of equal v, as the scalar
// code's row cache does, was slower: a tessellation's rows are short (a
// face's u = 0 and u = 1 edges are runs of one point, and at a rate of 9 an
// interior row is 8), each run cost a call and a setup, and the u-pass over
// a run of fewer than 8 points ran in scalar code (paired: a whole
// tessellation of the default scene takes 0.927x the time per point, and
// 0.979x that again with the power form in v, which needs about 40% fewer
// operations than the basis in v; docs/performance.md).
template <int DIM>
SUBDISP_ALWAYS_INLINE void powerInV(const double* __restrict a, double b[4][4][DIM]) {
    constexpr double k6 = 1.0 / 6.0;
    for (int k = 0; k < 4; ++k)
        for (int c = 0; c < DIM; ++c) {
            const double c0 = a[k * DIM + c], c1 = a[(4 + k) * DIM + c];
            const double c2 = a[(8 + k) * DIM + c], c3 = a[(12 + k) * DIM + c];
            b[0][k][c] = (c0 + 4.0 * c1 + c2) * k6;
            b[1][k][c] = (c2 - c0) * 0.5;
            b[2][k][c] = (c0 - 2.0 * c1 + c2) * 0.5;
            b[3][k][c] = (3.0 * (c1 - c2) + c3 - c0) * k6;
        }
}
// The points [0, n) of a patch of DIM-vectors in power form in u and v (b,
// powerInV), ORDER 0: the value P; 1: also Du and Dv; 2: also Duu, Duv and Dvv.
using BatchRows = double (*__restrict)[LimitBatch::kMax];
static_assert(PositionBatch::kMax == LimitBatch::kMax);
template <int DIM, int ORDER>
SUBDISP_ALWAYS_INLINE void powerBatch(const double (*__restrict b)[4][DIM], const double* __restrict u,
                                      const double* __restrict v, int n, BatchRows P, BatchRows Du, BatchRows Dv,
                                      BatchRows Duu, BatchRows Duv, BatchRows Dvv) {
    for (int k = 0; k < n; ++k) {
        const double t = u[k], w = v[k];
#pragma GCC unroll 4
        for (int c = 0; c < DIM; ++c) {
            double q0[4], q1[4], q2[4];  // the u-coefficients and their first two v-derivatives
            for (int j = 0; j < 4; ++j) {
                const double b0 = b[0][j][c], b1 = b[1][j][c], b2 = b[2][j][c], b3 = b[3][j][c];
                q0[j] = ((b3 * w + b2) * w + b1) * w + b0;
                if constexpr (ORDER >= 1) q1[j] = ((3.0 * b3) * w + 2.0 * b2) * w + b1;
                if constexpr (ORDER >= 2) q2[j] = (6.0 * b3) * w + 2.0 * b2;
            }
            P[c][k] = ((q0[3] * t + q0[2]) * t + q0[1]) * t + q0[0];
            if constexpr (ORDER >= 1) {
                Du[c][k] = ((3.0 * q0[3]) * t + 2.0 * q0[2]) * t + q0[1];
                Dv[c][k] = ((q1[3] * t + q1[2]) * t + q1[1]) * t + q1[0];
            }
            if constexpr (ORDER >= 2) {
                Duu[c][k] = (6.0 * q0[3]) * t + 2.0 * q0[2];
                Duv[c][k] = ((3.0 * q1[3]) * t + 2.0 * q1[2]) * t + q1[1];
                Dvv[c][k] = ((q2[3] * t + q2[2]) * t + q2[1]) * t + q2[0];
            }
        }
    }
}
SUBDISP_BATCH_KERNEL void positionsPowerSecond(const double (*__restrict B)[4][3], const double* __restrict u,
                                               const double* __restrict v, int n, LimitBatch& __restrict o) {
    powerBatch<3, 2>(B, u, v, n, o.P, o.Du, o.Dv, o.Duu, o.Duv, o.Dvv);
}
SUBDISP_BATCH_KERNEL void uvPowerDerivs(const double (*__restrict B)[4][2], const double* __restrict u,
                                        const double* __restrict v, int n, LimitBatch& __restrict o) {
    powerBatch<2, 1>(B, u, v, n, o.uv, o.uvDu, o.uvDv, nullptr, nullptr, nullptr);
}
// For evaluatePositionBatch (the error measurement's points): P, Du, Dv and
// the UV value.
SUBDISP_BATCH_KERNEL void positionsPower(const double (*__restrict B)[4][3], const double* __restrict u,
                                         const double* __restrict v, int n, PositionBatch& __restrict o) {
    powerBatch<3, 1>(B, u, v, n, o.P, o.Du, o.Dv, nullptr, nullptr, nullptr);
}
SUBDISP_BATCH_KERNEL void uvValuesPower(const double (*__restrict B)[4][2], const double* __restrict u,
                                        const double* __restrict v, int n, PositionBatch& __restrict o) {
    powerBatch<2, 0>(B, u, v, n, o.uv, nullptr, nullptr, nullptr, nullptr, nullptr);
}
// evalAffine<2> and evalBilinear<2> per point: the UV and (DERIVS, into a
// LimitBatch) its derivatives.
template <bool DERIVS, class Batch, class Eval>
SUBDISP_ALWAYS_INLINE void uvPerPoint(Eval&& eval, const double* __restrict u, const double* __restrict v, int n,
                                      Batch& __restrict o) {
    for (int k = 0; k < n; ++k) {
        double P[2], Du[2], Dv[2];
        eval(u[k], v[k], P, Du, Dv);
        for (int c = 0; c < 2; ++c) {
            o.uv[c][k] = P[c];
            if constexpr (DERIVS) {
                o.uvDu[c][k] = Du[c];
                o.uvDv[c][k] = Dv[c];
            }
        }
    }
}
SUBDISP_BATCH_KERNEL void uvAffine(const double* cp, const double* __restrict u, const double* __restrict v, int n,
                                   LimitBatch& __restrict o) {
    uvPerPoint<true>([cp](double a, double b, double* P, double* Du, double* Dv) { evalAffine<2>(cp, a, b, P, Du, Dv); },
                     u, v, n, o);
}
SUBDISP_BATCH_KERNEL void uvBilinear(const double* cp, const double* __restrict u, const double* __restrict v, int n,
                                     LimitBatch& __restrict o) {
    uvPerPoint<true>([cp](double a, double b, double* P, double* Du, double* Dv) { evalBilinear<2>(cp, a, b, P, Du, Dv); },
                     u, v, n, o);
}

// Tensor-product evaluation of a bicubic patch of DIM-vectors given as
// powerInU() of its B-spline points: rows in v first (4 curves and their
// v-derivatives), then across u.
template <int DIM>
inline void evalPower(const double* a, double u, double v, double* P, double* Du, double* Dv, double* Duu,
                      double* Duv, double* Dvv) {
    double rows[3][4][DIM];
    bsplineRows<DIM>(a, v, rows);
    bsplineColumns<DIM>(rows, u, P, Du, Dv, Duu, Duv, Dvv);
}
// The same from the 16 B-spline points.
template <int DIM>
inline void evalBSpline(const double* cp, double u, double v, double* P, double* Du, double* Dv, double* Duu,
                        double* Duv, double* Dvv) {
    double a[16 * DIM];
    powerInU<DIM>(cp, a);
    evalPower<DIM>(a, u, v, P, Du, Dv, Duu, Duv, Dvv);
}


template <int DIM>
bool affineGrid(const PatchPoints& cp, double tol) {
    for (int c = 0; c < DIM; ++c) {
        const double a = cp[5 * DIM + c], bu = cp[6 * DIM + c] - a, bv = cp[9 * DIM + c] - a;
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j)
                if (std::abs(cp[(4 * i + j) * DIM + c] - (a + (j - 1) * bu + (i - 1) * bv)) > tol) return false;
    }
    return true;
}

// Bfr's surface on its own patch points at one test point: position and
// first derivatives, the reference agreesWithBfr compares a fast kernel with
// (evaluated once per surface, however many kernels are tried on it).
template <int DIM>
struct BfrReference {
    static constexpr double kTest[2] = {0.2, 0.7};
    double P[DIM], Du[DIM], Dv[DIM];
    BfrReference(const Bfr::Surface<double>& s, const PatchPoints& patch) {
        s.Evaluate(kTest, patch.data(), DIM, P, Du, Dv);
    }
};
// Whether the fast kernel `kind` on the points `fast` reproduces the
// reference (position and first derivatives to `tol`, derivatives scaled as
// the unit parameter domain makes them). What this catches is a kernel that
// is not the surface Bfr evaluates: the difference is then a non-zero
// polynomial, and agreement in DIM x 3 values at one generic point does not
// happen by chance (tests compare every kernel with Bfr on whole grids:
// Subdivision.FastKernelsAgreeWithBfr).
template <int DIM>
bool agreesWithBfr(const BfrReference<DIM>& ref, const double* fast, int kind, double tol) {
    const double* t = BfrReference<DIM>::kTest;
    double q[DIM], qu[DIM], qv[DIM];
    if (kind == 1) evalBSpline<DIM>(fast, t[0], t[1], q, qu, qv, nullptr, nullptr, nullptr);
    else if (kind == 3) evalAffine<DIM>(fast, t[0], t[1], q, qu, qv);
    else evalBilinear<DIM>(fast, t[0], t[1], q, qu, qv);
    for (int c = 0; c < DIM; ++c)
        if (std::abs(ref.P[c] - q[c]) > tol || std::abs(ref.Du[c] - qu[c]) > 8 * tol ||
            std::abs(ref.Dv[c] - qv[c]) > 8 * tol)
            return false;
    return true;
}

// The inverse of M[i][k] = B_k(i/3), the cubic B-spline basis at the four
// sample parameters 0, 1/3, 2/3, 1 (Gauss-Jordan with partial pivoting, once).
const std::array<std::array<double, 4>, 4>& bsplineSampleInverse() {
    static const std::array<std::array<double, 4>, 4> inv = [] {
        double a[4][8];
        for (int i = 0; i < 4; ++i) {
            double b[4], d[4], dd[4];
            bsplineBasis(i / 3.0, b, d, dd);
            for (int k = 0; k < 4; ++k) a[i][k] = b[k], a[i][4 + k] = i == k;
        }
        for (int c = 0; c < 4; ++c) {
            int p = c;
            for (int r = c + 1; r < 4; ++r)
                if (std::abs(a[r][c]) > std::abs(a[p][c])) p = r;
            for (int k = 0; k < 8; ++k) std::swap(a[c][k], a[p][k]);
            const double piv = a[c][c];
            for (int k = 0; k < 8; ++k) a[c][k] /= piv;
            for (int r = 0; r < 4; ++r)
                if (r != c) {
                    const double f = a[r][c];
                    for (int k = 0; k < 8; ++k) a[r][k] -= f * a[c][k];
                }
        }
        std::array<std::array<double, 4>, 4> out{};
        for (int i = 0; i < 4; ++i)
            for (int k = 0; k < 4; ++k) out[i][k] = a[i][4 + k];
        return out;
    }();
    return inv;
}

// The 16 plain B-spline points q (Far's row-major order: row = v index) of a
// regular Bfr surface whose own patch points are not the plain bicubic: a
// regular patch at a boundary or an infinitely sharp crease, where Bfr folds
// the missing (phantom) points into its basis. The surface is still one
// bicubic polynomial over the face, so its values S at the 4 x 4 samples
// (i/3, j/3) determine it: S = M Q M^T, Q = M^-1 S M^-T.
template <int DIM>
void fitBSpline(const Bfr::Surface<double>& s, const PatchPoints& patch, double* q) {
    const auto& inv = bsplineSampleInverse();
    double S[4][4][DIM];  // [v sample][u sample]
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
            const double uv[2] = {i / 3.0, j / 3.0};
            s.Evaluate(uv, patch.data(), DIM, S[j][i]);
        }
    double T[4][4][DIM] = {};  // M^-1 S (over the v samples)
    for (int r = 0; r < 4; ++r)
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i)
                for (int c = 0; c < DIM; ++c) T[r][i][c] += inv[r][j] * S[j][i][c];
    for (int r = 0; r < 4; ++r)
        for (int k = 0; k < 4; ++k)
            for (int c = 0; c < DIM; ++c) {
                double x = 0;
                for (int i = 0; i < 4; ++i) x += T[r][i][c] * inv[k][i];
                q[(4 * r + k) * DIM + c] = x;
            }
}

// Picks a fast path for a surface (0 = Bfr's general path; kinds as
// FaceEvaluator::posKind_), checked against Bfr by agreesWithBfr. A regular
// patch whose points fail the check (boundary, sharp crease) gets its plain
// B-spline points fitted from Bfr (fitBSpline), which then replace `patch`
// (`fitted` set) when they pass it. The B-spline's convex-hull property keeps
// the bounds of the new points valid for the surface.
template <int DIM>
int chooseKind(const Bfr::Surface<double>& s, PatchPoints& patch, bool fit, bool& fitted) {
    fitted = false;
    if (s.GetParameterization().GetType() != Bfr::Parameterization::QUAD) return 0;
    int kind = 0;
    if (s.IsRegular() && s.GetNumPatchPoints() == 16) kind = 1;
    else if (s.IsLinear() && s.GetNumPatchPoints() == 4) kind = 2;
    if (!kind) return 0;
    double scale = 0;
    for (double x : patch) scale = std::max(scale, std::abs(x));
    const double tol = 1e-12 * std::max(scale, 1e-300) + 1e-300;
    const BfrReference<DIM> ref(s, patch);  // (before `patch` is replaced by fitted points)
    if (kind == 2) return agreesWithBfr<DIM>(ref, patch.data(), 2, tol) ? 2 : 0;
    if (!agreesWithBfr<DIM>(ref, patch.data(), 1, tol)) {
        if (!fit) return 0;
        double q[16 * DIM];
        fitBSpline<DIM>(s, patch, q);
        if (!agreesWithBfr<DIM>(ref, q, 1, tol)) return 0;
        std::copy(q, q + 16 * DIM, patch.begin());
        fitted = true;
    }
    // UVs only: an affine grid of points is the affine function.
    if (DIM == 2 && affineGrid<DIM>(patch, tol) && agreesWithBfr<DIM>(ref, patch.data(), 3, tol)) kind = 3;
    return kind;
}

}  // namespace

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
    rowV_ = rowUV_ = -1.0;
    posFitted_ = uvFitted_ = false;
    const bool fit = sd_->fitRegularPatches();
    posKind_ = sd_->fastEvaluation() ? chooseKind<3>(pos_, posPatch_, fit, posFitted_) : 0;
    uvKind_ = haveUV_ && sd_->fastEvaluation() ? chooseKind<2>(uv_, uvPatch_, fit, uvFitted_) : 0;
    if (posKind_ == 1) {
        powerInU<3>(posPatch_.data(), posPow_);
        powerInV<3>(posPow_, posPowV_);
    }
    if (uvKind_ == 1) {
        powerInU<2>(uvPatch_.data(), uvPow_);
        powerInV<2>(uvPow_, uvPowV_);
    }
    return true;
}

void FaceEvaluator::evaluate(double u, double v, LimitSample& s, bool second) const {
    const double uv[2] = {u, v};
    if (posKind_ == 1) {
        if (v != rowV_) {
            bsplineRows<3>(posPow_, v, rowP_);
            rowV_ = v;
        }
        if (second) bsplineColumns<3>(rowP_, u, &s.P.x, &s.Du.x, &s.Dv.x, &s.Duu.x, &s.Duv.x, &s.Dvv.x);
        else {
            bsplineColumns<3>(rowP_, u, &s.P.x, &s.Du.x, &s.Dv.x, nullptr, nullptr, nullptr);
            s.Duu = s.Duv = s.Dvv = glm::dvec3(0);
        }
    } else if (second) {
        pos_.Evaluate(uv, posPatch_.data(), 3, &s.P.x, &s.Du.x, &s.Dv.x, &s.Duu.x, &s.Duv.x, &s.Dvv.x);
    } else {
        pos_.Evaluate(uv, posPatch_.data(), 3, &s.P.x, &s.Du.x, &s.Dv.x);
        s.Duu = s.Duv = s.Dvv = glm::dvec3(0);
    }
    if (uvKind_ == 1) {
        if (v != rowUV_) {
            bsplineRows<2>(uvPow_, v, rowT_);
            rowUV_ = v;
        }
        bsplineColumns<2>(rowT_, u, &s.uv.x, &s.uvDu.x, &s.uvDv.x, nullptr, nullptr, nullptr);
    } else if (uvKind_ == 2) {
        evalBilinear<2>(uvPatch_.data(), u, v, &s.uv.x, &s.uvDu.x, &s.uvDv.x);
    } else if (uvKind_ == 3) {
        evalAffine<2>(uvPatch_.data(), u, v, &s.uv.x, &s.uvDu.x, &s.uvDv.x);
    } else if (haveUV_) {
        uv_.Evaluate(uv, uvPatch_.data(), 2, &s.uv.x, &s.uvDu.x, &s.uvDv.x);
    } else {
        s.uv = s.uvDu = s.uvDv = glm::dvec2(0);
    }
}

void FaceEvaluator::evaluateBatch(const double* u, const double* v, int n, LimitBatch& o) const {
    assert(n <= LimitBatch::kMax);
    if (posKind_ == 1) {
        positionsPowerSecond(posPowV_, u, v, n, o);
    } else {
        for (int k = 0; k < n; ++k) {
            const double c[2] = {u[k], v[k]};
            double P[3], Du[3], Dv[3], Duu[3], Duv[3], Dvv[3];
            pos_.Evaluate(c, posPatch_.data(), 3, P, Du, Dv, Duu, Duv, Dvv);
            for (int d = 0; d < 3; ++d) {
                o.P[d][k] = P[d]; o.Du[d][k] = Du[d]; o.Dv[d][k] = Dv[d];
                o.Duu[d][k] = Duu[d]; o.Duv[d][k] = Duv[d]; o.Dvv[d][k] = Dvv[d];
            }
        }
    }
    if (uvKind_ == 1) {
        uvPowerDerivs(uvPowV_, u, v, n, o);
    } else if (uvKind_ == 2) {
        uvBilinear(uvPatch_.data(), u, v, n, o);
    } else if (uvKind_ == 3) {
        uvAffine(uvPatch_.data(), u, v, n, o);
    } else {
        for (int k = 0; k < n; ++k) {
            double t[2] = {0, 0}, tu[2] = {0, 0}, tv[2] = {0, 0};
            if (haveUV_) {
                const double c[2] = {u[k], v[k]};
                uv_.Evaluate(c, uvPatch_.data(), 2, t, tu, tv);
            }
            for (int d = 0; d < 2; ++d) { o.uv[d][k] = t[d]; o.uvDu[d][k] = tu[d]; o.uvDv[d][k] = tv[d]; }
        }
    }
}

namespace {
SUBDISP_BATCH_KERNEL void uvValuesAffine(const double* cp, const double* __restrict u, const double* __restrict v,
                                         int n, PositionBatch& __restrict o) {
    uvPerPoint<false>([cp](double a, double b, double* P, double* Du, double* Dv) { evalAffine<2>(cp, a, b, P, Du, Dv); },
                      u, v, n, o);
}
SUBDISP_BATCH_KERNEL void uvValuesBilinear(const double* cp, const double* __restrict u, const double* __restrict v,
                                           int n, PositionBatch& __restrict o) {
    uvPerPoint<false>([cp](double a, double b, double* P, double* Du, double* Dv) { evalBilinear<2>(cp, a, b, P, Du, Dv); },
                      u, v, n, o);
}
}  // namespace

void FaceEvaluator::evaluatePositionBatch(const double* u, const double* v, int n, PositionBatch& o) const {
    assert(n <= PositionBatch::kMax);
    if (posKind_ == 1) {
        positionsPower(posPowV_, u, v, n, o);
    } else {
        for (int k = 0; k < n; ++k) {
            const double c[2] = {u[k], v[k]};
            double P[3], Du[3], Dv[3];
            pos_.Evaluate(c, posPatch_.data(), 3, P, Du, Dv);
            for (int d = 0; d < 3; ++d) {
                o.P[d][k] = P[d];
                o.Du[d][k] = Du[d];
                o.Dv[d][k] = Dv[d];
            }
        }
    }
    if (uvKind_ == 1) {
        uvValuesPower(uvPowV_, u, v, n, o);
    } else if (uvKind_ == 2) {
        uvValuesBilinear(uvPatch_.data(), u, v, n, o);
    } else if (uvKind_ == 3) {
        uvValuesAffine(uvPatch_.data(), u, v, n, o);
    } else {
        for (int k = 0; k < n; ++k) {
            double t[2] = {0, 0};
            if (haveUV_) {
                const double c[2] = {u[k], v[k]};
                uv_.Evaluate(c, uvPatch_.data(), 2, t);
            }
            o.uv[0][k] = t[0];
            o.uv[1][k] = t[1];
        }
    }
}

void FaceEvaluator::evaluatePositionUV(double u, double v, glm::dvec3& P, glm::dvec3& Du, glm::dvec3& Dv,
                                       glm::dvec2& uv) const {
    const double c[2] = {u, v};
    if (posKind_ == 1) evalPower<3>(posPow_, u, v, &P.x, &Du.x, &Dv.x, nullptr, nullptr, nullptr);
    else pos_.Evaluate(c, posPatch_.data(), 3, &P.x, &Du.x, &Dv.x);
    if (uvKind_ == 1) {
        glm::dvec2 du, dv;
        evalPower<2>(uvPow_, u, v, &uv.x, &du.x, &dv.x, nullptr, nullptr, nullptr);
    } else if (uvKind_ == 2) {
        glm::dvec2 du, dv;
        evalBilinear<2>(uvPatch_.data(), u, v, &uv.x, &du.x, &dv.x);
    } else if (uvKind_ == 3) {
        glm::dvec2 du, dv;
        evalAffine<2>(uvPatch_.data(), u, v, &uv.x, &du.x, &dv.x);
    } else if (haveUV_) {
        uv_.Evaluate(c, uvPatch_.data(), 2, &uv.x);
    } else {
        uv = glm::dvec2(0);
    }
}

void FaceEvaluator::controlBounds(glm::dvec3& lo, glm::dvec3& hi) const {
    if (!posFitted_) return pos_.BoundControlPoints(posPatch_.data(), 3, &lo.x, &hi.x);
    // Fitted points: all 16 bound the surface (B-spline convex hull).
    lo = glm::dvec3(1e300);
    hi = glm::dvec3(-1e300);
    for (size_t i = 0; i + 2 < posPatch_.size(); i += 3) {
        lo = glm::min(lo, glm::dvec3(posPatch_[i], posPatch_[i + 1], posPatch_[i + 2]));
        hi = glm::max(hi, glm::dvec3(posPatch_[i], posPatch_[i + 1], posPatch_[i + 2]));
    }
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

// The regular test uses first derivatives only, so that callers holding
// only first derivatives (evalSurfacePosition) decide the same way, and
// squared lengths, as the batch kernel (displace.cpp) does.
bool regularLimitNormal(const glm::dvec3& Du, const glm::dvec3& Dv, glm::dvec3& n) {
    const glm::dvec3 N = glm::cross(Du, Dv);
    const double len2 = glm::dot(N, N);
    const double s2 = std::max(glm::dot(Du, Du), glm::dot(Dv, Dv));
    if (!(std::isfinite(len2) && len2 > 1e-24 * s2 * s2 && len2 > 0)) return false;
    n = N * (1.0 / std::sqrt(len2));
    return true;
}

glm::dvec3 limitNormal(const LimitSample& s, const Bfr::Parameterization& param, double u, double v) {
    if (glm::dvec3 n; regularLimitNormal(s.Du, s.Dv, n)) return n;
    const double scale1 = std::max(glm::length(s.Du), glm::length(s.Dv));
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
