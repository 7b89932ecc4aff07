#include "core/accuracy.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <opensubdiv/bfr/tessellation.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/param_space.h"

namespace subdisp {

std::vector<uint8_t> seamVertices(const TessMesh& m, const Displacement& disp) {
    std::vector<uint8_t> seam(m.numVertices(), 0);
    if (!disp.active()) return seam;
    // Height range of the vertices sharing each position.
    std::vector<float> lo(m.numPositions, 1e30f), hi(m.numPositions, -1e30f);
    std::vector<uint32_t> count(m.numPositions, 0);
    for (size_t i = 0; i < m.numVertices(); ++i) {
        int32_t p = m.posId[i];
        ++count[p];
        float h = static_cast<float>(disp.map->sample(m.UV[i].x, m.UV[i].y));
        lo[p] = std::min(lo[p], h);
        hi[p] = std::max(hi[p], h);
    }
    const float eps = 1e-4f * static_cast<float>(std::max(1e-30, disp.map->maxValue() - disp.map->minValue()));
    for (size_t i = 0; i < m.numVertices(); ++i) {
        int32_t p = m.posId[i];
        seam[i] = count[p] > 1 && hi[p] - lo[p] > eps;
    }
    return seam;
}

std::vector<uint32_t> faceEdgeOffsets(const Subdivision& sd) {
    std::vector<uint32_t> off(sd.numFaces() + 1, 0);
    for (int f = 0; f < sd.numFaces(); ++f) off[f + 1] = off[f] + sd.base().GetFaceEdges(f).size();
    return off;
}

namespace {

// Same rate layout as tessellate.cpp (edge rates, then inner rates).
int faceRatesFor(const Subdivision& sd, const TessRates& rates, int f, int* out) {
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

struct Worker {
    explicit Worker(const Subdivision& sd) : ev(sd) {}
    FaceEvaluator ev;
    std::vector<int> rates, facets;
    std::vector<double> coords;
    std::vector<int> edgeOfBoundary;  // boundary coord -> edge (corners: -1 - corner index)
    std::vector<float> samples;
};

}  // namespace

void measureFaces(const Subdivision& sd, const Displacement& disp, const Camera& cam, const TessMesh& mesh,
                  const TessRates& rates, const std::vector<uint8_t>& seam, const MeasureOptions& opts,
                  const std::vector<int>* faces, std::vector<FaceError>& faceOut,
                  const std::vector<uint32_t>& edgeOffset, std::vector<float>& edgeOut,
                  std::vector<std::vector<float>>* faceSamples) {
    const int nF = sd.numFaces();
    faceOut.resize(nF);
    edgeOut.resize(edgeOffset.back(), 0.f);
    std::vector<int> all;
    if (!faces) {
        for (int f = 0; f < nF; ++f)
            if (mesh.faceTriStart[f + 1] > mesh.faceTriStart[f]) all.push_back(f);
        faces = &all;
    }
    const Projector proj(cam);
    const double imageDiag = std::hypot(cam.width, cam.height);
    const int texW = disp.active() ? disp.map->width() : 0, texH = disp.active() ? disp.map->height() : 0;
    // Samples per texel crossed: a bilinear height has creases at texel
    // borders (two samples per texel); a Catmull-Rom height is C1 (one).
    const double perTexel = disp.active() && disp.map->filter() == HeightFilter::CatmullRom ? 1.0 : 2.0;
    if (faceSamples) faceSamples->resize(nF);
    tbb::enumerable_thread_specific<Worker> workers([&] { return Worker(sd); });
    const Bfr::Tessellation::Options topts = Bfr::Tessellation::Options().SetFacetSize(3);

    auto measureOne = [&](size_t slot) {
        const int f = (*faces)[slot];
        FaceError fe{};
        float* edgeErr = edgeOut.data() + edgeOffset[f];
        const int nEdges = static_cast<int>(edgeOffset[f + 1] - edgeOffset[f]);
        std::fill(edgeErr, edgeErr + nEdges, 0.f);
        Worker& w = workers.local();
        if (!w.ev.bind(f)) { faceOut[f] = fe; return; }
        w.rates.resize(nEdges + 2);
        int nr = faceRatesFor(sd, rates, f, w.rates.data());
        Bfr::Tessellation tess(w.ev.parameterization(), nr, w.rates.data(), topts);
        const int nb = tess.GetNumBoundaryCoords(), nc = tess.GetNumCoords(), nt = tess.GetNumFacets();
        if (static_cast<uint32_t>(nt) != mesh.faceTriStart[f + 1] - mesh.faceTriStart[f]) {
            assert(!"mesh was not tessellated with these rates");
            faceOut[f] = fe;
            return;
        }
        w.coords.resize(2 * static_cast<size_t>(nc));
        tess.GetCoords(w.coords.data());
        w.facets.resize(3 * static_cast<size_t>(nt));
        tess.GetFacets(w.facets.data());
        // Boundary coord -> edge: corner i sits at the start of edge i.
        w.edgeOfBoundary.resize(nb);
        for (int i = 0, b = 0; i < nEdges; ++i) {
            w.edgeOfBoundary[b] = -1 - i;
            for (int j = 1; j < w.rates[i]; ++j) w.edgeOfBoundary[b + j] = i;
            b += w.rates[i];
        }
        const ParamSpace space(w.ev.parameterization());
        std::vector<float>* keep = faceSamples ? &(*faceSamples)[f] : nullptr;
        if (keep) keep->clear();
        const uint32_t* tri = mesh.indices.data() + 3 * static_cast<size_t>(mesh.faceTriStart[f]);
        for (int t = 0; t < nt; ++t) {
            glm::dvec2 X[3];
            glm::dvec3 P[3];
            glm::dvec2 st[3];
            bool isSeam = false, boundary = false;
            uint32_t edgeMask = 0;
            for (int j = 0; j < 3; ++j) {
                int c = w.facets[3 * t + j];
                X[j] = space.toPlane({w.coords[2 * c], w.coords[2 * c + 1]});
                uint32_t vtx = tri[3 * t + j];
                P[j] = mesh.P[vtx];
                st[j] = glm::dvec2(mesh.UV[vtx]);
                isSeam |= seam[vtx] != 0;
                if (c < nb) {
                    boundary = true;
                    int e = w.edgeOfBoundary[c];
                    if (e >= 0) edgeMask |= 1u << std::min(e, 31);
                    else {
                        int i = -1 - e;
                        edgeMask |= 1u << std::min(i, 31);
                        edgeMask |= 1u << std::min((i + nEdges - 1) % nEdges, 31);
                    }
                }
            }
            int n = opts.minSubdiv;
            if (texW > 0) {
                double span = 0;
                for (int j = 0; j < 3; ++j) {
                    glm::dvec2 d = st[(j + 1) % 3] - st[j];
                    span = std::max(span, std::hypot(d.x * texW, d.y * texH));
                }
                n = std::clamp(static_cast<int>(std::ceil(perTexel * span)), opts.minSubdiv, opts.maxSubdiv);
            }
            float triErr = 0;
            // Contour triangle: the UNDISPLACED surface changes facing within
            // it (the macro silhouette band, where coverage is decided).
            int front = 0, back = 0;
            for (int a = 0; a <= n; ++a)
                for (int b = 0; a + b <= n; ++b) {
                    int c3 = n - a - b;
                    if ((a == n) || (b == n) || (c3 == n)) continue;  // the vertices themselves
                    double wa = static_cast<double>(a) / n, wb = static_cast<double>(b) / n, wc = 1.0 - wa - wb;
                    glm::dvec2 uv = space.fromPlane(wa * X[0] + wb * X[1] + wc * X[2]);
                    glm::dvec3 bn;
                    glm::dvec3 S = evalSurfacePosition(w.ev, uv.x, uv.y, disp, &bn);
                    (glm::dot(bn, proj.eye - S) > 0 ? front : back)++;
                    glm::dvec2 ps, pl;
                    if (!proj.project(S, ps) || !proj.inImage(ps)) continue;
                    glm::dvec3 L = wa * P[0] + wb * P[1] + wc * P[2];
                    double e = proj.project(L, pl) ? glm::length(ps - pl) : imageDiag;
                    float ef = static_cast<float>(std::min(e, imageDiag));
                    triErr = std::max(triErr, ef);
                    if (!isSeam) {
                        fe.sumPx += ef;
                        ++fe.samples;
                        if (keep) keep->push_back(ef);
                    }
                }
            if (isSeam) {
                fe.seamPx = std::max(fe.seamPx, triErr);
                continue;
            }
            fe.maxPx = std::max(fe.maxPx, triErr);
            if (!boundary) fe.interiorPx = std::max(fe.interiorPx, triErr);
            const bool contour = front > 0 && back > 0;
            if (contour) fe.silhouettePx = std::max(fe.silhouettePx, triErr);
            if (triErr > opts.tolerancePx) ++fe.trianglesOver;
            const float edgeValue = contour ? static_cast<float>(triErr * opts.contourWeight) : triErr;
            for (int e = 0; e < std::min(nEdges, 32); ++e)
                if (edgeMask & (1u << e)) edgeErr[e] = std::max(edgeErr[e], edgeValue);
        }
        faceOut[f] = fe;
    };

    int threads = opts.threads > 0 ? opts.threads : tbb::this_task_arena::max_concurrency();
    tbb::task_arena arena(threads);
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, faces->size(), 1), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t i = r.begin(); i != r.end(); ++i) measureOne(i);
        });
    });
}

ErrorStats summarize(const std::vector<FaceError>& faces, const std::vector<uint8_t>& faceMask,
                     const std::vector<std::vector<float>>* faceSamples) {
    ErrorStats s;
    double sum = 0;
    for (size_t f = 0; f < faces.size(); ++f) {
        if (!faceMask.empty() && !faceMask[f]) continue;
        s.maxPx = std::max(s.maxPx, static_cast<double>(faces[f].maxPx));
        s.seamMaxPx = std::max(s.seamMaxPx, static_cast<double>(faces[f].seamPx));
        s.silhouetteMaxPx = std::max(s.silhouetteMaxPx, static_cast<double>(faces[f].silhouettePx));
        sum += faces[f].sumPx;
        s.samples += faces[f].samples;
        s.trianglesOverTolerance += faces[f].trianglesOver;
    }
    s.meanPx = s.samples ? sum / s.samples : 0.0;
    std::vector<float> samples;
    if (faceSamples)
        for (size_t f = 0; f < faceSamples->size(); ++f)
            if (faceMask.empty() || faceMask[f]) samples.insert(samples.end(), (*faceSamples)[f].begin(), (*faceSamples)[f].end());
    if (!samples.empty()) {
        size_t k = std::min(samples.size() - 1, static_cast<size_t>(std::ceil(0.99 * samples.size())) - 1);
        std::nth_element(samples.begin(), samples.begin() + k, samples.end());
        s.p99Px = samples[k];
    }
    return s;
}

ErrorStats measureError(const Subdivision& sd, const Displacement& disp, const Camera& cam, const TessMesh& mesh,
                        const TessRates& rates, const MeasureOptions& opts, std::vector<float>* faceMaxPx) {
    std::vector<FaceError> faces;
    std::vector<uint32_t> off = faceEdgeOffsets(sd);
    std::vector<float> edges;
    std::vector<std::vector<float>> samples;
    std::vector<uint8_t> seam = seamVertices(mesh, disp);
    measureFaces(sd, disp, cam, mesh, rates, seam, opts, nullptr, faces, off, edges, &samples);
    if (faceMaxPx) {
        faceMaxPx->assign(sd.numFaces(), 0.f);
        for (int f = 0; f < sd.numFaces(); ++f) (*faceMaxPx)[f] = faces[f].maxPx;
    }
    return summarize(faces, {}, &samples);
}

ErrorStats measureTriangles(const Subdivision& sd, const Displacement& disp, const Camera& cam,
                            const std::vector<glm::dvec3>& P, const std::vector<uint32_t>& indices,
                            const std::vector<int32_t>& triFace, const std::vector<glm::dvec2>& cornerParam,
                            const std::vector<uint8_t>& triSeam, const MeasureOptions& opts) {
    const size_t nt = indices.size() / 3;
    // Triangles grouped by face, so each worker binds a face once.
    std::vector<uint32_t> order(nt);
    for (size_t t = 0; t < nt; ++t) order[t] = static_cast<uint32_t>(t);
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return triFace[a] < triFace[b]; });
    const Projector proj(cam);
    const double imageDiag = std::hypot(cam.width, cam.height);
    const int texW = disp.active() ? disp.map->width() : 0, texH = disp.active() ? disp.map->height() : 0;
    const double perTexel = disp.active() && disp.map->filter() == HeightFilter::CatmullRom ? 1.0 : 2.0;
    struct Acc {
        double max = 0, sum = 0, seamMax = 0;
        int64_t n = 0;
        std::vector<float> samples;
    };
    tbb::enumerable_thread_specific<FaceEvaluator> evs([&] { return FaceEvaluator(sd); });
    tbb::enumerable_thread_specific<Acc> accs;
    int threads = opts.threads > 0 ? opts.threads : tbb::this_task_arena::max_concurrency();
    tbb::task_arena arena(threads);
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, nt, 256), [&](const tbb::blocked_range<size_t>& r) {
            FaceEvaluator& ev = evs.local();
            Acc& acc = accs.local();
            int bound = -1;
            bool ok = false;
            for (size_t i = r.begin(); i != r.end(); ++i) {
                uint32_t t = order[i];
                if (triFace[t] != bound) {
                    bound = triFace[t];
                    ok = ev.bind(bound);
                }
                if (!ok) continue;
                const ParamSpace space(ev.parameterization());
                glm::dvec2 X[3];
                glm::dvec3 Pv[3];
                double span = 0;
                for (int j = 0; j < 3; ++j) {
                    X[j] = space.toPlane(cornerParam[3 * t + j]);
                    Pv[j] = P[indices[3 * t + j]];
                }
                int n = opts.minSubdiv;
                if (texW > 0) {
                    glm::dvec2 st[3];
                    for (int j = 0; j < 3; ++j) {
                        LimitSample s;
                        ev.evaluate(cornerParam[3 * t + j].x, cornerParam[3 * t + j].y, s, false);
                        st[j] = s.uv;
                    }
                    for (int j = 0; j < 3; ++j) {
                        glm::dvec2 d = st[(j + 1) % 3] - st[j];
                        span = std::max(span, std::hypot(d.x * texW, d.y * texH));
                    }
                    n = std::clamp(static_cast<int>(std::ceil(perTexel * span)), opts.minSubdiv, opts.maxSubdiv);
                }
                for (int a = 0; a <= n; ++a)
                    for (int b = 0; a + b <= n; ++b) {
                        int c3 = n - a - b;
                        if (a == n || b == n || c3 == n) continue;
                        double wa = static_cast<double>(a) / n, wb = static_cast<double>(b) / n, wc = 1.0 - wa - wb;
                        glm::dvec2 uv = space.fromPlane(wa * X[0] + wb * X[1] + wc * X[2]);
                        glm::dvec3 S = evalSurfacePosition(ev, uv.x, uv.y, disp);
                        glm::dvec2 ps, pl;
                        if (!proj.project(S, ps) || !proj.inImage(ps)) continue;
                        glm::dvec3 Lp = wa * Pv[0] + wb * Pv[1] + wc * Pv[2];
                        double e = proj.project(Lp, pl) ? glm::length(ps - pl) : imageDiag;
                        e = std::min(e, imageDiag);
                        if (!triSeam.empty() && triSeam[t]) {
                            acc.seamMax = std::max(acc.seamMax, e);
                            continue;
                        }
                        acc.max = std::max(acc.max, e);
                        acc.sum += e;
                        ++acc.n;
                        acc.samples.push_back(static_cast<float>(e));
                    }
            }
        });
    });
    ErrorStats s;
    std::vector<float> all;
    double sum = 0;
    for (Acc& a : accs) {
        s.maxPx = std::max(s.maxPx, a.max);
        s.seamMaxPx = std::max(s.seamMaxPx, a.seamMax);
        sum += a.sum;
        s.samples += a.n;
        all.insert(all.end(), a.samples.begin(), a.samples.end());
    }
    s.meanPx = s.samples ? sum / s.samples : 0;
    if (!all.empty()) {
        size_t k = std::min(all.size() - 1, static_cast<size_t>(std::ceil(0.99 * all.size())) - 1);
        std::nth_element(all.begin(), all.begin() + k, all.end());
        s.p99Px = all[k];
    }
    return s;
}

}  // namespace subdisp
