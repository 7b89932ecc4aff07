#include "core/accuracy.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <opensubdiv/bfr/tessellation.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/order_stat.h"
#include "core/param_space.h"
#include "core/threads.h"
#include "core/simd_dispatch.h"

namespace subdisp {

std::vector<uint8_t> seamVertices(const TessMesh& m, const Displacement& disp) {
    std::vector<uint8_t> seam(m.numVertices(), 0);
    if (!disp.active()) return seam;
    // Only vertices that share their position with another (the copies a UV
    // seam makes) can be on one: their heights, 64 at a time (the batch
    // sampler), and the range of each such position's heights.
    std::vector<uint32_t> count(m.numPositions, 0);
    for (size_t i = 0; i < m.numVertices(); ++i) ++count[m.posId[i]];
    std::vector<uint32_t> shared;
    for (size_t i = 0; i < m.numVertices(); ++i)
        if (count[m.posId[i]] > 1) shared.push_back(static_cast<uint32_t>(i));
    std::vector<float> lo(m.numPositions, 1e30f), hi(m.numPositions, -1e30f);
    constexpr int K = HeightMap::kBatch;
    double s[K], t[K], h[K];
    for (size_t i0 = 0; i0 < shared.size(); i0 += K) {
        const int n = static_cast<int>(std::min<size_t>(K, shared.size() - i0));
        for (int k = 0; k < n; ++k) {
            s[k] = m.UV[shared[i0 + k]].x;
            t[k] = m.UV[shared[i0 + k]].y;
        }
        disp.map->sampleBatch(s, t, n, h);
        for (int k = 0; k < n; ++k) {
            const int32_t p = m.posId[shared[i0 + k]];
            const float hf = static_cast<float>(h[k]);
            lo[p] = std::min(lo[p], hf);
            hi[p] = std::max(hi[p], hf);
        }
    }
    const float eps = 1e-4f * static_cast<float>(std::max(1e-30, disp.map->maxValue() - disp.map->minValue()));
    for (uint32_t i : shared) {
        const int32_t p = m.posId[i];
        seam[i] = hi[p] - lo[p] > eps;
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

// The screen-space error of samples [0, n): S (the surface point) and L
// (the triangle's linear interpolant there) projected; valid[k] = 1 where S
// is in front of the eye and lands in the image, err[k] = |px(S) - px(L)|
// (the image diagonal when L is behind the eye; at most that), front[k] = 1
// where the undisplaced surface faces the eye. Branch-free (conditions as
// 0/1 doubles, selects), so the loop vectorises; Projector::project's
// arithmetic.
struct ErrorParams {
    double eye[3], fwd[3], right[3], upv[3];
    double focal, cx, cy, width, height, diag;
};
SUBDISP_BATCH_KERNEL void sampleErrors(const ErrorParams& p, const PositionSurfaceBatch& __restrict s,
                                       const double (*__restrict L)[PositionSurfaceBatch::kMax], int n,
                                       double* __restrict front, double* __restrict valid, double* __restrict err) {
    for (int k = 0; k < n; ++k) {
        const double qx = s.P[0][k] - p.eye[0], qy = s.P[1][k] - p.eye[1], qz = s.P[2][k] - p.eye[2];
        front[k] = s.baseN[0][k] * -qx + s.baseN[1][k] * -qy + s.baseN[2][k] * -qz > 0 ? 1.0 : 0.0;
        const double z = qx * p.fwd[0] + qy * p.fwd[1] + qz * p.fwd[2];
        double ok = z > 1e-12 * (std::abs(qx) + std::abs(qy) + std::abs(qz) + 1e-300) ? 1.0 : 0.0;
        const double iz = p.focal / z;
        const double sx = p.cx + (qx * p.right[0] + qy * p.right[1] + qz * p.right[2]) * iz;
        const double sy = p.cy - (qx * p.upv[0] + qy * p.upv[1] + qz * p.upv[2]) * iz;
        ok = sx >= 0 ? ok : 0.0;
        ok = sy >= 0 ? ok : 0.0;
        ok = sx <= p.width ? ok : 0.0;
        ok = sy <= p.height ? ok : 0.0;
        valid[k] = ok;
        const double lx = L[0][k] - p.eye[0], ly = L[1][k] - p.eye[1], lz = L[2][k] - p.eye[2];
        const double zl = lx * p.fwd[0] + ly * p.fwd[1] + lz * p.fwd[2];
        const bool inFront = zl > 1e-12 * (std::abs(lx) + std::abs(ly) + std::abs(lz) + 1e-300);
        const double izl = p.focal / zl;
        const double px = p.cx + (lx * p.right[0] + ly * p.right[1] + lz * p.right[2]) * izl;
        const double py = p.cy - (lx * p.upv[0] + ly * p.upv[1] + lz * p.upv[2]) * izl;
        const double dx = sx - px, dy = sy - py;
        const double e = inFront ? std::sqrt(dx * dx + dy * dy) : p.diag;
        err[k] = e < p.diag ? e : p.diag;  // NaN (an S behind the eye) is not valid anyway
    }
}

ErrorParams errorParams(const Projector& proj, double diag) {
    ErrorParams p;
    for (int c = 0; c < 3; ++c) {
        p.eye[c] = proj.eye[c];
        p.fwd[c] = proj.fwd[c];
        p.right[c] = proj.right[c];
        p.upv[c] = proj.upv[c];
    }
    p.focal = proj.focal, p.cx = proj.cx, p.cy = proj.cy;
    p.width = proj.width, p.height = proj.height, p.diag = diag;
    return p;
}

// Surface samples of one bound face, each with a tag (its triangle) and its
// point L on the triangle, evaluated and measured kMax at a time;
// sink(tag, front, valid, err) gets them in the order they were pushed.
// Unbatched (the reference), each surface point is evaluated by
// evalSurfacePosition when pushed and its error computed by Projector, one
// sample at a time: the batched evaluation and error kernel are checked
// against code that shares neither.
class SampleQueue {
public:
    struct Context {
        const FaceEvaluator& ev;
        const Displacement& disp;
        bool batch;
        const ErrorParams& ep;
        const Projector& proj;
    };
    template <class Sink>
    void push(const Context& c, const glm::dvec2& uv, int tag, const glm::dvec3& L, Sink&& sink) {
        if (!c.batch) {
            glm::dvec3 bn;
            const glm::dvec3 S = evalSurfacePosition(c.ev, uv.x, uv.y, c.disp, &bn);
            const bool front = glm::dot(bn, c.proj.eye - S) > 0;
            glm::dvec2 ps, pl;
            if (!c.proj.project(S, ps) || !c.proj.inImage(ps)) {
                sink(tag, front, false, 0.0);
                return;
            }
            const double e = c.proj.project(L, pl) ? glm::length(ps - pl) : c.ep.diag;
            sink(tag, front, true, std::min(e, c.ep.diag));
            return;
        }
        u_[n_] = uv.x, v_[n_] = uv.y;
        for (int d = 0; d < 3; ++d) L_[d][n_] = L[d];
        tag_[n_] = tag;
        if (++n_ == K) flush(c, sink);
    }
    template <class Sink>
    void flush(const Context& c, Sink&& sink) {
        if (n_ == 0) return;
        evalSurfacePositionBatch(c.ev, u_, v_, n_, c.disp, out_);
        sampleErrors(c.ep, out_, L_, n_, front_, valid_, err_);
        for (int k = 0; k < n_; ++k) sink(tag_[k], front_[k] != 0, valid_[k] != 0, err_[k]);
        n_ = 0;
    }

private:
    static constexpr int K = PositionSurfaceBatch::kMax;
    double u_[K], v_[K], L_[3][K], front_[K], valid_[K], err_[K];
    int tag_[K];
    int n_ = 0;
    PositionSurfaceBatch out_;
};

// How densely a triangle is sampled: n subdivisions per side, clamped to
// [minSubdiv, maxSubdiv], from the texels its longest UV edge crosses (a
// bilinear height has creases at texel borders: two samples per texel; a
// Catmull-Rom height is C1: one). Without displacement, minSubdiv.
struct SampleDensity {
    SampleDensity(const Displacement& disp, const MeasureOptions& opts)
        : texW(disp.active() ? disp.map->width() : 0), texH(disp.active() ? disp.map->height() : 0),
          perTexel(disp.active() && disp.map->filter() == HeightFilter::CatmullRom ? 1.0 : 2.0),
          minSubdiv(opts.minSubdiv), maxSubdiv(opts.maxSubdiv) {}
    bool needsUVs() const { return texW > 0; }
    int subdivisions(const glm::dvec2 st[3]) const {
        if (texW <= 0) return minSubdiv;
        // The longest side in texels: squared lengths compared, one square
        // root (std::hypot, overflow-safe and slow, was 2% of a preview; a
        // side beyond about 1e154 texels, whose square overflows, or one
        // that is not finite just gives maxSubdiv).
        double span2 = 0;
        for (int j = 0; j < 3; ++j) {
            const double dx = (st[(j + 1) % 3].x - st[j].x) * texW, dy = (st[(j + 1) % 3].y - st[j].y) * texH;
            span2 = std::max(span2, dx * dx + dy * dy);
        }
        const double n = std::ceil(perTexel * std::sqrt(span2));
        if (!(n < maxSubdiv)) return maxSubdiv;
        return std::max(static_cast<int>(n), minSubdiv);
    }
    int texW, texH;
    double perTexel;
    int minSubdiv, maxSubdiv;
};

// One triangle of a face as the sampling sees it.
struct TriSamples {
    glm::dvec2 X[3];   // corners in the face's ParamSpace plane
    glm::dvec3 P[3];   // the triangle's vertices
    int n = 0;         // subdivisions per side
    bool seam = false, boundary = false;
    uint32_t edgeMask = 0;
    float err = 0;     // largest sample error
    int front = 0, back = 0;  // samples where the undisplaced surface faces the eye, or not
};

struct Worker {
    explicit Worker(const Subdivision& sd) : ev(sd) {}
    FaceEvaluator ev;
    std::vector<int> rates, facets;
    std::vector<double> coords;
    std::vector<int> edgeOfBoundary;  // boundary coord -> edge (corners: -1 - corner index)
    std::vector<uint8_t> twin;        // twinEdgeCorners() of the face
    std::vector<TriSamples> tris;
    SampleQueue queue;
};

// Pushes the samples of tris[t] (a barycentric grid of n subdivisions, its
// vertices left out) onto the queue.
template <class Sink>
void sampleTriangle(const TriSamples& tri, int t, const ParamSpace& space, const SampleQueue::Context& ctx,
                    SampleQueue& queue, Sink&& sink) {
    const int n = tri.n;
    for (int a = 0; a <= n; ++a)
        for (int b = 0; a + b <= n; ++b) {
            const int c3 = n - a - b;
            if ((a == n) || (b == n) || (c3 == n)) continue;  // the vertices themselves
            const double wa = static_cast<double>(a) / n, wb = static_cast<double>(b) / n, wc = 1.0 - wa - wb;
            queue.push(ctx, space.fromPlane(wa * tri.X[0] + wb * tri.X[1] + wc * tri.X[2]), t,
                       wa * tri.P[0] + wb * tri.P[1] + wc * tri.P[2], sink);
        }
}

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
    const ErrorParams ep = errorParams(proj, imageDiag);
    const SampleDensity density(disp, opts);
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
        // The tessellator's flips at valence-2 corners (tessellate.h).
        w.twin.resize(nEdges);
        if (twinEdgeCorners(sd.base(), f, w.twin.data()))
            flipCornerEars(w.facets.data(), nt, w.rates.data(), nEdges, w.twin.data());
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
        w.tris.resize(nt);
        for (int t = 0; t < nt; ++t) {
            TriSamples& ts = w.tris[t];
            ts = TriSamples{};
            glm::dvec2 st[3];
            for (int j = 0; j < 3; ++j) {
                int c = w.facets[3 * t + j];
                ts.X[j] = space.toPlane({w.coords[2 * c], w.coords[2 * c + 1]});
                uint32_t vtx = tri[3 * t + j];
                ts.P[j] = mesh.P[vtx];
                st[j] = glm::dvec2(mesh.UV[vtx]);
                ts.seam |= seam[vtx] != 0;
                if (c < nb) {
                    ts.boundary = true;
                    int e = w.edgeOfBoundary[c];
                    if (e >= 0) ts.edgeMask |= 1u << std::min(e, 31);
                    else {
                        int i = -1 - e;
                        ts.edgeMask |= 1u << std::min(i, 31);
                        ts.edgeMask |= 1u << std::min((i + nEdges - 1) % nEdges, 31);
                    }
                }
            }
            ts.n = density.subdivisions(st);
        }
        // Every sample: the exact displaced surface S against the
        // triangle's linear interpolant, in pixels; and whether the
        // UNDISPLACED surface faces the eye there (a triangle where it
        // changes is on the contour: the macro silhouette band, where
        // coverage is decided).
        auto sink = [&](int t, bool front, bool valid, double e) {
            TriSamples& ts = w.tris[t];
            (front ? ts.front : ts.back)++;
            if (!valid) return;
            const float ef = static_cast<float>(e);
            ts.err = std::max(ts.err, ef);
            if (!ts.seam) {
                fe.sumPx += ef;
                ++fe.samples;
                if (keep) keep->push_back(ef);
            }
        };
        const SampleQueue::Context ctx{w.ev, disp, opts.batch, ep, proj};
        for (int t = 0; t < nt; ++t) sampleTriangle(w.tris[t], t, space, ctx, w.queue, sink);
        w.queue.flush(ctx, sink);
        for (int t = 0; t < nt; ++t) {
            const TriSamples& ts = w.tris[t];
            const float triErr = ts.err;
            if (ts.seam) {
                fe.seamPx = std::max(fe.seamPx, triErr);
                continue;
            }
            fe.maxPx = std::max(fe.maxPx, triErr);
            if (!ts.boundary) fe.interiorPx = std::max(fe.interiorPx, triErr);
            const bool contour = ts.front > 0 && ts.back > 0;
            if (contour) fe.silhouettePx = std::max(fe.silhouettePx, triErr);
            if (triErr > opts.tolerancePx) ++fe.trianglesOver;
            const float edgeValue = contour ? static_cast<float>(triErr * opts.contourWeight) : triErr;
            for (int e = 0; e < std::min(nEdges, 32); ++e)
                if (ts.edgeMask & (1u << e)) edgeErr[e] = std::max(edgeErr[e], edgeValue);
        }
        faceOut[f] = fe;
        // Kept to the end of the rule: without the growth's slack (up to
        // half of the block; a face's list is refilled in place when the
        // face is measured again).
        if (keep && keep->capacity() - keep->size() > keep->size() / 8) keep->shrink_to_fit();
    };

    const int threads = workerThreads(opts.threads);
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
    if (faceSamples) {
        // The p99 of the kept samples, counted where they lie (a copy of
        // them all for std::nth_element was the largest block of a fine
        // tessellation's peak memory).
        auto forEachPart = [&](auto&& visit) {
            for (size_t f = 0; f < faceSamples->size(); ++f)
                if (faceMask.empty() || faceMask[f]) visit(std::span<const float>((*faceSamples)[f]));
        };
        size_t n = 0;
        forEachPart([&](std::span<const float> part) { n += part.size(); });
        if (n) s.p99Px = kthSmallest(forEachPart, quantileRank(n, 0.99));
    }
    return s;
}

ErrorStats measureError(const Subdivision& sd, const Displacement& disp, const Camera& cam, const TessMesh& mesh,
                        const TessRates& rates, const MeasureOptions& opts, std::vector<float>* faceMaxPx,
                        const std::vector<uint8_t>& faceMask) {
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
    return summarize(faces, faceMask, &samples);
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
    const ErrorParams ep = errorParams(proj, imageDiag);
    const SampleDensity density(disp, opts);
    struct Acc {
        double max = 0, sum = 0, seamMax = 0;
        int64_t n = 0;
        FloatChunks samples;  // in blocks: no growth by copying, little slack
    };
    struct Local {
        explicit Local(const Subdivision& sd) : ev(sd) {}
        FaceEvaluator ev;
        SampleQueue queue;
        std::vector<TriSamples> pending;  // the queued samples' triangles
    };
    tbb::enumerable_thread_specific<Local> locals([&] { return Local(sd); });
    tbb::enumerable_thread_specific<Acc> accs;
    const int threads = workerThreads(opts.threads);
    tbb::task_arena arena(threads);
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, nt, 256), [&](const tbb::blocked_range<size_t>& r) {
            Local& lc = locals.local();
            FaceEvaluator& ev = lc.ev;
            Acc& acc = accs.local();
            auto sink = [&](int tag, bool, bool valid, double e) {
                if (!valid) return;
                if (lc.pending[tag].seam) {
                    acc.seamMax = std::max(acc.seamMax, e);
                    return;
                }
                acc.max = std::max(acc.max, e);
                acc.sum += e;
                ++acc.n;
                acc.samples.push_back(static_cast<float>(e));
            };
            // Evaluates what is queued (on the face still bound).
            const SampleQueue::Context ctx{ev, disp, opts.batch, ep, proj};
            auto drain = [&] {
                lc.queue.flush(ctx, sink);
                lc.pending.clear();
            };
            int bound = -1;
            bool ok = false;
            for (size_t i = r.begin(); i != r.end(); ++i) {
                uint32_t t = order[i];
                if (triFace[t] != bound) {
                    drain();
                    bound = triFace[t];
                    ok = ev.bind(bound);
                }
                if (!ok) continue;
                const ParamSpace space(ev.parameterization());
                TriSamples ts;
                for (int j = 0; j < 3; ++j) {
                    ts.X[j] = space.toPlane(cornerParam[3 * t + j]);
                    ts.P[j] = P[indices[3 * t + j]];
                }
                ts.seam = !triSeam.empty() && triSeam[t];
                glm::dvec2 st[3] = {};
                if (density.needsUVs())
                    for (int j = 0; j < 3; ++j) {
                        LimitSample s;
                        ev.evaluate(cornerParam[3 * t + j].x, cornerParam[3 * t + j].y, s, false);
                        st[j] = s.uv;
                    }
                ts.n = density.subdivisions(st);
                lc.pending.push_back(ts);
                sampleTriangle(lc.pending.back(), static_cast<int>(lc.pending.size()) - 1, space, ctx, lc.queue, sink);
                if (lc.pending.size() >= 64) drain();
            }
            drain();
        });
    });
    ErrorStats s;
    double sum = 0;
    size_t kept = 0;
    for (Acc& a : accs) {
        s.maxPx = std::max(s.maxPx, a.max);
        s.seamMaxPx = std::max(s.seamMaxPx, a.seamMax);
        sum += a.sum;
        s.samples += a.n;
        kept += a.samples.size();
    }
    s.meanPx = s.samples ? sum / s.samples : 0;
    if (kept) {
        auto forEachPart = [&](auto&& visit) {
            for (const Acc& a : accs) a.samples.forEachPart(visit);
        };
        s.p99Px = kthSmallest(forEachPart, quantileRank(kept, 0.99));
    }
    return s;
}

}  // namespace subdisp
