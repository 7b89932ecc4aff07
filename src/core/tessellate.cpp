#include "core/tessellate.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <opensubdiv/bfr/tessellation.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>

namespace subdisp {

TessRates uniformRates(const Subdivision& sd, int rate) {
    TessRates r;
    r.edge.assign(sd.numEdges(), std::max(1, rate));
    r.inner.assign(2 * static_cast<size_t>(sd.numFaces()), std::max(1, rate));
    return r;
}

namespace {

// Rates in Bfr's layout for face f: N edge rates, then 1 (n-gon, triangle)
// or 2 (quad) inner rates when given.
int faceRates(const Subdivision& sd, const TessRates& rates, int f, int* out) {
    auto fe = sd.base().GetFaceEdges(f);
    int n = fe.size();
    for (int i = 0; i < n; ++i) out[i] = std::max(1, rates.edge[fe[i]]);
    if (rates.inner.empty() || rates.inner[2 * f] <= 0) return n;
    bool quad = sd.factory().GetFaceParameterization(f).GetType() == Bfr::Parameterization::QUAD;
    out[n] = std::max(1, rates.inner[2 * f]);
    if (!quad) return n + 1;
    out[n + 1] = std::max(1, rates.inner[2 * f + 1] > 0 ? rates.inner[2 * f + 1] : rates.inner[2 * f]);
    return n + 2;
}

Bfr::Tessellation::Options tessOptions() {
    Bfr::Tessellation::Options o;
    o.SetFacetSize(3);
    return o;
}

struct Worker {
    explicit Worker(const Subdivision& sd) : ev(sd) {}
    FaceEvaluator ev;
    std::vector<double> coords;
    std::vector<int> facets;
    std::vector<int> rates;
};

}  // namespace

TessMesh tessellate(const Subdivision& sd, const TessRates& rates, const Displacement& disp, const TessOptions& opts,
                    TessStats* stats) {
    auto t0 = std::chrono::steady_clock::now();
    assert(rates.edge.size() == static_cast<size_t>(sd.numEdges()));
    assert(rates.inner.empty() || rates.inner.size() == 2 * static_cast<size_t>(sd.numFaces()));
    assert(rates.drop.empty() || rates.drop.size() == static_cast<size_t>(sd.numFaces()));

    const Far::TopologyLevel& L = sd.base();
    const int nF = L.GetNumFaces();
    const bool hasUV = sd.hasUVs();
    TessMesh out;
    out.faceTriStart.assign(nF + 1, 0);
    out.faceVertStart.assign(nF + 1, 0);
    TessStats st;

    // ---- serial allocation pass: who owns which point, and where it goes ----
    std::vector<int32_t> posSrc;        // vertex whose position to copy (-1: own)
    std::vector<int32_t> posId;
    std::vector<uint32_t> bmapStart(nF + 1, 0);
    std::vector<int32_t> bmap;          // per face boundary coord -> output vertex
    std::vector<int32_t> interiorStart(nF, 0);
    std::vector<int32_t> vertexFirst(L.GetNumVertices(), -1);  // first output vertex of a base vertex
    // Output vertices of a base vertex, keyed by UV value (seams).
    std::vector<std::vector<std::pair<int32_t, int32_t>>> cornerKeys(L.GetNumVertices());
    std::vector<int32_t> edgeOwnerStart(L.GetNumEdges(), -1);
    std::vector<int32_t> edgeUV0(hasUV ? L.GetNumEdges() : 0), edgeUV1(hasUV ? L.GetNumEdges() : 0);
    int32_t nextVertex = 0, nextPos = 0;
    std::vector<int> rbuf(64);
    const Bfr::Tessellation::Options topts = tessOptions();

    auto newVertex = [&](int32_t src, int32_t pid) {
        posSrc.push_back(src);
        posId.push_back(pid);
        return nextVertex++;
    };

    for (int f = 0; f < nF; ++f) {
        out.faceVertStart[f] = nextVertex;
        bmapStart[f] = static_cast<uint32_t>(bmap.size());
        interiorStart[f] = nextVertex;
        out.faceTriStart[f + 1] = out.faceTriStart[f];
        bool dropped = !rates.drop.empty() && rates.drop[f];
        if (!sd.faceHasLimit(f)) { ++st.facesWithoutLimit; continue; }
        if (dropped) { ++st.facesDropped; continue; }
        ++st.facesTessellated;

        auto fv = L.GetFaceVertices(f);
        auto fe = L.GetFaceEdges(f);
        const int n = fv.size();
        if (static_cast<int>(rbuf.size()) < n + 2) rbuf.resize(n + 2);
        int nr = faceRates(sd, rates, f, rbuf.data());
        Bfr::Tessellation tess(sd.factory().GetFaceParameterization(f), nr, rbuf.data(), topts);
        assert(tess.IsValid());
        const int nb = tess.GetNumBoundaryCoords();
        bmap.resize(bmap.size() + nb, -1);
        int32_t* bm = bmap.data() + bmapStart[f];
        OpenSubdiv::Far::ConstIndexArray fuv;
        if (hasUV) fuv = L.GetFaceFVarValues(f, 0);

        // Corners.
        int b = 0;
        for (int i = 0; i < n; ++i) {
            int32_t v = fv[i];
            int32_t key = hasUV ? fuv[i] : -1;
            int32_t found = -1;
            for (auto& [k, o] : cornerKeys[v])
                if (k == key) { found = o; break; }
            if (found < 0) {
                if (vertexFirst[v] < 0) {
                    found = newVertex(-1, nextPos++);
                    vertexFirst[v] = found;
                } else {
                    found = newVertex(vertexFirst[v], posId[vertexFirst[v]]);
                }
                cornerKeys[v].push_back({key, found});
            }
            bm[b] = found;
            b += rbuf[i];
        }
        // Edge points.
        b = 0;
        for (int i = 0; i < n; ++i) {
            const int r = rbuf[i];
            if (r > 1) {
                const int e = fe[i];
                auto ev = L.GetEdgeVertices(e);
                const bool forward = fv[i] == ev[0];
                int32_t uvA = -1, uvB = -1;  // this face's UV values at ev[0], ev[1]
                if (hasUV) {
                    uvA = forward ? fuv[i] : fuv[(i + 1) % n];
                    uvB = forward ? fuv[(i + 1) % n] : fuv[i];
                }
                int32_t start;
                if (edgeOwnerStart[e] < 0) {
                    start = nextVertex;
                    for (int k = 1; k < r; ++k) newVertex(-1, nextPos++);
                    edgeOwnerStart[e] = start;
                    if (hasUV) { edgeUV0[e] = uvA; edgeUV1[e] = uvB; }
                } else if (!hasUV || (edgeUV0[e] == uvA && edgeUV1[e] == uvB)) {
                    start = edgeOwnerStart[e];
                } else {
                    start = nextVertex;
                    for (int k = 1; k < r; ++k) {
                        int32_t src = edgeOwnerStart[e] + (k - 1);
                        newVertex(src, posId[src]);
                    }
                }
                for (int j = 1; j < r; ++j) {
                    int k = forward ? j : r - j;  // canonical index along ev[0] -> ev[1]
                    bm[b + j] = start + (k - 1);
                }
            }
            b += r;
        }
        // Interior.
        interiorStart[f] = nextVertex;
        for (int k = 0; k < tess.GetNumInteriorCoords(); ++k) newVertex(-1, nextPos++);
        out.faceTriStart[f + 1] = out.faceTriStart[f] + tess.GetNumFacets();
    }
    out.faceVertStart[nF] = nextVertex;
    bmapStart[nF] = static_cast<uint32_t>(bmap.size());

    const size_t nv = nextVertex;
    out.P.resize(nv);
    out.N.resize(nv);
    out.T.resize(nv);
    out.UV.resize(nv);
    out.face.resize(nv);
    out.param.resize(nv);
    out.offset.resize(nv);
    out.posId = std::move(posId);
    out.numPositions = nextPos;
    out.indices.resize(3 * static_cast<size_t>(out.faceTriStart[nF]));

    // ---- parallel evaluation pass: each face evaluates what it created ----
    tbb::enumerable_thread_specific<Worker> workers([&] { return Worker(sd); });
    auto evalFace = [&](int f) {
        if (!sd.faceHasLimit(f) || (!rates.drop.empty() && rates.drop[f])) return;
        Worker& w = workers.local();
        if (!w.ev.bind(f)) return;
        auto fv = L.GetFaceVertices(f);
        if (w.rates.size() < static_cast<size_t>(fv.size()) + 2) w.rates.resize(fv.size() + 2);
        int nr = faceRates(sd, rates, f, w.rates.data());
        Bfr::Tessellation tess(w.ev.parameterization(), nr, w.rates.data(), topts);
        const int nb = tess.GetNumBoundaryCoords(), nc = tess.GetNumCoords();
        w.coords.resize(2 * static_cast<size_t>(nc));
        tess.GetCoords(w.coords.data());
        const int32_t* bm = bmap.data() + bmapStart[f];
        const int32_t own0 = out.faceVertStart[f], own1 = out.faceVertStart[f + 1];
        SurfacePoint sp;
        auto evalAt = [&](int32_t o, int c) {
            double u = w.coords[2 * c], v = w.coords[2 * c + 1];
            evalSurface(w.ev, u, v, disp, sp, true);
            out.P[o] = sp.P;
            out.N[o] = glm::vec3(sp.N);
            out.T[o] = glm::vec4(sp.T);
            out.UV[o] = glm::vec2(sp.uv);
            out.face[o] = f;
            out.param[o] = glm::vec2(static_cast<float>(u), static_cast<float>(v));
            out.offset[o] = static_cast<float>(sp.offset);
        };
        for (int c = 0; c < nb; ++c)
            if (bm[c] >= own0 && bm[c] < own1) evalAt(bm[c], c);
        for (int c = nb; c < nc; ++c) evalAt(interiorStart[f] + (c - nb), c);

        const int nt = tess.GetNumFacets();
        w.facets.resize(3 * static_cast<size_t>(nt));
        tess.GetFacets(w.facets.data());
        uint32_t* dst = out.indices.data() + 3 * static_cast<size_t>(out.faceTriStart[f]);
        for (int k = 0; k < 3 * nt; ++k) {
            int c = w.facets[k];
            dst[k] = static_cast<uint32_t>(c < nb ? bm[c] : interiorStart[f] + (c - nb));
        }
    };

    int threads = opts.threads > 0 ? opts.threads : tbb::this_task_arena::max_concurrency();
    tbb::task_arena arena(threads);
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<int>(0, nF, 1), [&](const tbb::blocked_range<int>& r) {
            for (int f = r.begin(); f != r.end(); ++f) evalFace(f);
        });
        // Seam duplicates take the owner's position (and displacement).
        tbb::parallel_for(tbb::blocked_range<size_t>(0, nv, 4096), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t i = r.begin(); i != r.end(); ++i)
                if (posSrc[i] >= 0) {
                    out.P[i] = out.P[posSrc[i]];
                    out.offset[i] = out.offset[posSrc[i]];
                }
        });
    });

    st.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (stats) *stats = st;
    return out;
}

int64_t countBoundaryEdges(const TessMesh& m) {
    std::vector<uint64_t> edges;
    edges.reserve(m.indices.size());
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3)
        for (int k = 0; k < 3; ++k) {
            uint64_t a = static_cast<uint32_t>(m.posId[m.indices[t + k]]);
            uint64_t b = static_cast<uint32_t>(m.posId[m.indices[t + (k + 1) % 3]]);
            if (a == b) continue;  // degenerate triangle side
            edges.push_back(a < b ? (a << 32) | b : (b << 32) | a);
        }
    tbb::parallel_sort(edges.begin(), edges.end());
    int64_t boundary = 0;
    for (size_t i = 0; i < edges.size();) {
        size_t j = i;
        while (j < edges.size() && edges[j] == edges[i]) ++j;
        if (j - i == 1) ++boundary;
        i = j;
    }
    return boundary;
}

bool allFinite(const TessMesh& m) {
    auto fin = [](auto v) {
        for (int k = 0; k < v.length(); ++k)
            if (!std::isfinite(v[k])) return false;
        return true;
    };
    for (size_t i = 0; i < m.P.size(); ++i)
        if (!fin(m.P[i]) || !fin(m.N[i]) || !fin(m.T[i]) || !fin(m.UV[i]) || !fin(m.param[i])) return false;
    for (uint32_t i : m.indices)
        if (i >= m.P.size()) return false;
    return true;
}

}  // namespace subdisp
