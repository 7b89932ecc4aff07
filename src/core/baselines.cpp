#include "core/baselines.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <glm/geometric.hpp>
#include <opensubdiv/far/primvarRefiner.h>

#include "core/primvar.h"

namespace subdisp {

TessRates edgeLengthRates(const Subdivision& sd, const Camera& cam, double dicingPx, int maxRate) {
    const Far::TopologyLevel& L = sd.base();
    TessRates r;
    r.edge.assign(sd.numEdges(), 1);
    Projector proj(cam);
    FaceEvaluator ev(sd);
    std::vector<uint8_t> done(sd.numEdges(), 0);
    for (int f = 0; f < sd.numFaces(); ++f) {
        if (!ev.bind(f)) continue;
        auto fe = L.GetFaceEdges(f);
        Bfr::Parameterization param = ev.parameterization();
        for (int i = 0; i < fe.size(); ++i) {
            if (done[fe[i]]) continue;
            done[fe[i]] = 1;
            double len = 0;
            glm::dvec2 prev;
            bool have = false;
            for (int k = 0; k <= 8; ++k) {
                double uv[2];
                param.GetEdgeCoord(i, k / 8.0, uv);
                glm::dvec2 px;
                if (!proj.project(evalSurfacePosition(ev, uv[0], uv[1], Displacement{}), px)) { have = false; continue; }
                if (have) len += glm::length(px - prev);
                prev = px;
                have = true;
            }
            r.edge[fe[i]] = std::clamp(static_cast<int>(std::ceil(len / dicingPx)), 1, maxRate);
        }
    }
    return r;
}

namespace {
using V3 = Primvar<3>;
}  // namespace

FarUniformMesh farUniform(const Subdivision& base, const Subdivision& cage, const Displacement& disp, int level) {
    FarUniformMesh out;
    auto t0 = std::chrono::steady_clock::now();
    const ControlMesh& m = base.mesh();
    auto rr = createRefiner(m);
    if (!rr) return out;
    Far::TopologyRefiner& R = *rr.value();
    Far::TopologyRefiner::UniformOptions uo(level);
    uo.fullTopologyInLastLevel = true;
    R.RefineUniform(uo);
    std::vector<V3> pos(R.GetNumVerticesTotal());
    for (int i = 0; i < m.numVertices(); ++i)
        for (int k = 0; k < 3; ++k) pos[i].v[k] = m.positions[i][k];
    const V3* src = interpolateLevels(R, pos.data());
    Far::PrimvarRefinerReal<double> pr(R);
    const Far::TopologyLevel& Lk = R.GetLevel(level);
    const int nv = Lk.GetNumVertices();
    std::vector<V3> lim(nv), t1(nv), t2(nv);
    pr.Limit(src, lim, t1, t2);
    // UVs at the limit, per face-varying value; a vertex takes the height of
    // its first face-varying value (the same owner rule as the tessellator).
    std::vector<glm::dvec2> vertexUV(nv, glm::dvec2(0));
    std::vector<uint8_t> seam(nv, 0);
    if (disp.active() && m.hasUVs()) {
        std::vector<V3> uv(R.GetNumFVarValuesTotal(0));
        for (size_t i = 0; i < m.uvs.size(); ++i) { uv[i].v[0] = m.uvs[i].x; uv[i].v[1] = m.uvs[i].y; }
        const V3* us = interpolateFaceVaryingLevels(R, uv.data());
        std::vector<V3> ulim(Lk.GetNumFVarValues(0));
        pr.LimitFaceVarying(us, ulim, 0);
        std::vector<uint8_t> set(nv, 0);
        const double eps = 1e-4 * std::max(1e-30, disp.map->maxValue() - disp.map->minValue());
        for (int f = 0; f < Lk.GetNumFaces(); ++f) {
            auto fv = Lk.GetFaceVertices(f);
            auto fu = Lk.GetFaceFVarValues(f, 0);
            for (int j = 0; j < fv.size(); ++j) {
                glm::dvec2 t(ulim[fu[j]].v[0], ulim[fu[j]].v[1]);
                if (!set[fv[j]]) {
                    set[fv[j]] = 1;
                    vertexUV[fv[j]] = t;
                } else if (std::abs(disp.map->sample(t.x, t.y) - disp.map->sample(vertexUV[fv[j]].x, vertexUV[fv[j]].y)) > eps) {
                    seam[fv[j]] = 1;
                }
            }
        }
    }
    out.P.resize(nv);
    for (int i = 0; i < nv; ++i) {
        glm::dvec3 n = glm::cross(t1[i].xyz(), t2[i].xyz());
        double ln = glm::length(n);
        n = ln > 0 ? n / ln : glm::dvec3(0, 0, 1);
        double off = disp.active() ? disp.scale * (disp.map->sample(vertexUV[i].x, vertexUV[i].y) - disp.midlevel) : 0.0;
        out.P[i] = lim[i].xyz() + off * n;
    }
    for (int f = 0; f < Lk.GetNumFaces(); ++f) {
        if (Lk.IsFaceHole(f) || !cage.faceHasLimit(f)) continue;
        auto fv = Lk.GetFaceVertices(f);
        const int n = fv.size();
        // Fan triangulation (refined Catmark faces are quads).
        for (int j = 1; j + 1 < n; ++j) {
            out.indices.push_back(fv[0]);
            out.indices.push_back(fv[j]);
            out.indices.push_back(fv[j + 1]);
            out.triFace.push_back(cage.baseFaceOf(f));
            out.triSeam.push_back(seam[fv[0]] | seam[fv[j]] | seam[fv[j + 1]]);
            const glm::dvec2 corner[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
            const glm::dvec2 tri[3] = {{0, 0}, {1, 0}, {0, 1}};
            for (int k : {0, j, j + 1})
                out.cornerParam.push_back(cage.toBaseParam(f, n == 3 ? tri[k] : corner[k]));
        }
    }
    out.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

}  // namespace subdisp
