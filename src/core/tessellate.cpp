#include "core/tessellate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <unordered_map>

#include <unistd.h>

#include <glm/geometric.hpp>
#include <opensubdiv/bfr/tessellation.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/simd_dispatch.h"
#include "core/threads.h"

namespace subdisp {

TessRates uniformRates(const Subdivision& sd, int rate) {
    TessRates r;
    r.edge.assign(sd.numEdges(), std::max(1, rate));
    r.inner.assign(2 * static_cast<size_t>(sd.numFaces()), std::max(1, rate));
    return r;
}

namespace {

using Clock = std::chrono::steady_clock;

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

// A UV scale (positive, finite in double) as a positive, finite float: an
// absurdly small or large mesh keeps a usable scale instead of 0 or inf.
inline float toScale(double s) {
    return static_cast<float>(std::clamp(s, double(std::numeric_limits<float>::min()),
                                         double(std::numeric_limits<float>::max())));
}

// Tessellator::Impl::writeStreams' loops, one copy per instruction set
// (simd_dispatch.h): the conversions to float and the interleaving of the
// records vectorise 4 or 8 points wider than in the baseline copy: 0.97x to
// 1.00x the time of a one-shot tessellation, paired (docs/performance.md;
// the same bits: conversions round alike in every copy).
SUBDISP_BATCH_KERNEL void writeBatchStreams(const SurfaceBatch& __restrict b, const double* __restrict u,
                                            const double* __restrict v, int n, int f, glm::dvec3* __restrict P,
                                            glm::vec3* __restrict N, glm::vec4* __restrict T, glm::vec2* __restrict UV,
                                            glm::vec2* __restrict uvScale, int32_t* __restrict face,
                                            glm::vec2* __restrict param, float* __restrict offset,
                                            int32_t* __restrict pos, int32_t firstPos) {
    for (int k = 0; k < n; ++k) P[k] = {b.P[0][k], b.P[1][k], b.P[2][k]};
    for (int k = 0; k < n; ++k)
        N[k] = {static_cast<float>(b.N[0][k]), static_cast<float>(b.N[1][k]), static_cast<float>(b.N[2][k])};
    for (int k = 0; k < n; ++k)
        T[k] = {static_cast<float>(b.T[0][k]), static_cast<float>(b.T[1][k]), static_cast<float>(b.T[2][k]),
                static_cast<float>(b.T[3][k])};
    for (int k = 0; k < n; ++k) UV[k] = {static_cast<float>(b.uv[0][k]), static_cast<float>(b.uv[1][k])};
    for (int k = 0; k < n; ++k) uvScale[k] = {toScale(b.uvScale[0][k]), toScale(b.uvScale[1][k])};
    for (int k = 0; k < n; ++k) param[k] = {static_cast<float>(u[k]), static_cast<float>(v[k])};
    for (int k = 0; k < n; ++k) offset[k] = static_cast<float>(b.offset[k]);
    for (int k = 0; k < n; ++k) face[k] = f;
    for (int k = 0; k < n; ++k) pos[k] = firstPos + k;
}

// Everything the output needs of one evaluated point.
struct VertexData {
    glm::dvec3 P;
    glm::vec3 N;
    glm::vec4 T;
    glm::vec2 UV;
    glm::vec2 uvScale;
    glm::vec2 param;
    float offset;
    int32_t face;
};

// Blocks of one array: the cached points (or facets) of every face and edge
// in one allocation instead of one vector each, so that a run allocates
// almost nothing and a Tessellator frees a handful of arrays. A block that
// must grow moves to the end; compact() drops abandoned space when it is
// more than a third of the pool. Blocks are placed serially (place(), then
// commit()); the parallel phases only read and write inside them.
// The array is malloc'ed and grown by realloc: a large one (glibc maps it
// with mmap) then moves by remapping its pages, so growing neither copies
// it nor holds the old and the new array at once -- with a std::vector that
// transient was the largest block of a fine adaptive tessellation's peak
// memory (the rule grows the pool at every pass).
template <class T>
struct Pool {
    static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T> &&
                  alignof(T) <= alignof(std::max_align_t));  // what malloc gives
    struct Block {
        uint32_t off = 0, cap = 0;
        uint32_t need = 0;  // the items its last place() asked for (its content)
        // What compact() keeps of it: all, or only its content where that is
        // under a quarter (so that the pool follows the rates down as well as
        // up: a camera that came close to every face in turn left each
        // face's largest block in the cache).
        uint32_t kept() const { return cap > 4 * static_cast<uint64_t>(need) ? need : cap; }
    };
    size_t used = 0;

    Pool() = default;
    Pool(const Pool&) = delete;
    Pool& operator=(const Pool&) = delete;
    ~Pool() { std::free(data_); }

    size_t size() const { return size_; }  // items allocated
    T* at(const Block& b) { return data_ + b.off; }
    const T* at(const Block& b) const { return data_ + b.off; }
    // Makes b hold n items; its content is kept when it already could.
    void place(Block& b, size_t n) {
        if (n <= b.cap) {
            b.need = static_cast<uint32_t>(n);
            return;
        }
        if (used + n > UINT32_MAX) throw std::length_error("tessellation too large: its cache would hold more than 2^32 items");
        b.off = static_cast<uint32_t>(used);
        b.cap = b.need = static_cast<uint32_t>(n);
        used += n;
    }
    void commit() {
        if (size_ < used) reallocate(used);  // exactly: no growth factor
    }
    // Before any place() of a run: when abandoned space (and the spare
    // capacity of blocks whose content fell under a quarter of it) is more
    // than a third of the pool, slides the live blocks (every block of the
    // pool, in the vectors given; Block::kept() of each) down over it, in
    // address order -- a block's new offset is never above its old one, so
    // no block is overwritten before it moves -- and gives the tail back.
    // (Deferred to here, not done in place(), so that a face that toggles
    // between a fine rate and rate 1 -- culled, then in view again -- does not
    // move its block at every run.)
    void compact(std::initializer_list<std::vector<Block>*> lists) {
        size_t live = 0;
        for (const std::vector<Block>* v : lists)
            for (const Block& b : *v) live += b.kept();
        if (2 * used <= 3 * live + 8192) return;
        std::vector<Block*> order;
        for (std::vector<Block>* v : lists)
            for (Block& b : *v)
                if (b.kept()) order.push_back(&b);
                else b.cap = 0;
        std::sort(order.begin(), order.end(), [](const Block* a, const Block* b) { return a->off < b->off; });
        size_t off = 0;
        for (Block* b : order) {
            b->cap = b->kept();
            if (b->off != off) std::memmove(data_ + off, data_ + b->off, b->cap * sizeof(T));
            b->off = static_cast<uint32_t>(off);
            off += b->cap;
        }
        for (std::vector<Block>* v : lists)
            for (Block& b : *v)
                if (!b.cap) b.off = 0;
        used = live;
        reallocate(live);
    }

    // Frees the pool; every block given is emptied.
    void release(std::initializer_list<std::vector<Block>*> lists) {
        for (std::vector<Block>* v : lists) std::fill(v->begin(), v->end(), Block{});
        used = 0;
        std::free(data_);
        data_ = nullptr;
        size_ = 0;
    }

private:
    void reallocate(size_t n) {
        if (n == 0) {
            std::free(data_);
            data_ = nullptr;
        } else {
            void* p = std::realloc(data_, n * sizeof(T));
            if (!p) throw std::bad_alloc();
            data_ = static_cast<T*>(p);
        }
        size_ = n;
    }
    T* data_ = nullptr;
    size_t size_ = 0;
};

// A face's tessellation pattern: what Bfr::Tessellation gives for one
// parameterization and set of rates, in the order the tessellator uses it.
// It depends on nothing else, so faces with the same rates share one.
struct Pattern {
    int nb = 0, ni = 0, nt = 0;
    // Bfr's coordinates in Bfr's order: the boundary ring (corner i, then
    // edge i's points), then the interior (ring by ring).
    std::vector<double> coords;
    // Bfr's facets, 3 per triangle: a ring point as its ring index c < nb,
    // an interior point as nb + its place in the interior. (Empty in a
    // one-shot run's own pattern, whose facets Bfr writes into the output.)
    std::vector<int> facets;
};
size_t patternBytes(int nb, int ni, int nt) {
    return sizeof(Pattern) + 2 * sizeof(double) * (static_cast<size_t>(nb) + ni) + 3 * sizeof(int) * static_cast<size_t>(nt);
}

// Bfr's coordinates of tess (boundary ring, then interior, Bfr's order)
// into coords; returns the ring's size.
int bfrCoords(const Bfr::Tessellation& tess, std::vector<double>& coords) {
    coords.resize(2 * static_cast<size_t>(tess.GetNumCoords()));
    tess.GetCoords(coords.data());
    return tess.GetNumBoundaryCoords();
}

// Bfr's coordinates of tess into out.coords (bfrCoords), out's counts set.
void patternCoords(const Bfr::Tessellation& tess, Pattern& out) {
    out.nb = bfrCoords(tess, out.coords);
    out.ni = tess.GetNumCoords() - out.nb;
    out.nt = tess.GetNumFacets();
}

// Bfr's tessellation of (p, rates) into `out` (its vectors reused): its
// coordinates and facets. (The interior stays in Bfr's ring order: the
// batch kernels evaluate every point in full, so a row order, once worth
// 10% for their row cache, only cost a reordering and a renumbering per
// face -- 0.94x the time without it, paired.)
void makePattern(const Bfr::Parameterization& p, int numRates, const int* rates,
                 const Bfr::Tessellation::Options& topts, Pattern& out) {
    Bfr::Tessellation tess(p, numRates, rates, topts);
    patternCoords(tess, out);
    out.facets.resize(3 * static_cast<size_t>(out.nt));
    tess.GetFacets(out.facets.data());
}

}  // namespace

// The faces' evaluators (about 2.3 KB each: the inline patch points, power
// forms and row cache) in one block: a std::deque gave each its own node,
// so a tessellation of the default scene allocated and freed 2,048 of them
// (the one-shot run 0.975x the time with one block, paired).
class EvaluatorArray {
public:
    EvaluatorArray() = default;
    EvaluatorArray(const EvaluatorArray&) = delete;
    EvaluatorArray& operator=(const EvaluatorArray&) = delete;
    ~EvaluatorArray() {
        if (!data_) return;
        std::destroy_n(data_, n_);
        std::allocator<FaceEvaluator>().deallocate(data_, n_);
    }
    void init(const Subdivision& sd, size_t n) {  // once, on an empty array
        assert(!data_ && n_ == 0);
        FaceEvaluator* p = std::allocator<FaceEvaluator>().allocate(n);
        size_t made = 0;
        try {
            for (; made < n; ++made) std::construct_at(p + made, sd);
        } catch (...) {
            std::destroy_n(p, made);
            std::allocator<FaceEvaluator>().deallocate(p, n);
            throw;
        }
        data_ = p;
        n_ = n;
    }
    FaceEvaluator& operator[](size_t i) { return data_[i]; }

private:
    FaceEvaluator* data_ = nullptr;
    size_t n_ = 0;
};

namespace {
// The other face of edge e (exactly two faces, one of them `face`), or -1.
int otherFace(const Far::TopologyLevel& L, int e, int face) {
    auto fs = L.GetEdgeFaces(e);
    if (fs.size() != 2) return -1;
    const int g = fs[0] == face ? fs[1] : fs[0];
    return g == face ? -1 : g;
}
}  // namespace

bool twinEdgeCorners(const Far::TopologyLevel& L, int face, uint8_t* corners) {
    auto fe = L.GetFaceEdges(face);
    const int n = fe.size();
    std::fill(corners, corners + n, uint8_t{0});
    if (n < 2) return false;
    // Two faces that share all their edges (a closed "pillow"): every corner
    // of both is such a corner, and two faces flipping alike would end on
    // the same diagonals; only the first of the two flips.
    const int g0 = otherFace(L, fe[0], face);
    bool pillow = g0 >= 0 && g0 < face && L.GetFaceEdges(g0).size() == fe.size();
    for (int i = 1; i < n && pillow; ++i) pillow = otherFace(L, fe[i], face) == g0;
    if (pillow) return false;
    bool any = false;
    for (int i = 0; i < n; ++i) {
        const int a = fe[(i + n - 1) % n], b = fe[i];
        if (a == b) continue;
        const int g = otherFace(L, a, face);
        corners[i] = g >= 0 && otherFace(L, b, face) == g;
        any |= corners[i] != 0;
    }
    return any;
}

namespace {
// flipCornerEars for one corner; a triangle in `locked` (made by an earlier
// flip of the face) is not flipped again, and the two this flip makes are
// added to it.
bool flipCornerEar(int* facets, int nt, const int* rates, int n, int corner, std::vector<int>& locked) {
    int nb = 0, b = 0;
    for (int i = 0; i < n; ++i) {
        if (i == corner) b = nb;
        nb += rates[i];
    }
    if (nb < 4) return false;
    const int V = b, p = (b + 1) % nb, q = (b + nb - 1) % nb;
    const int after = rates[corner], before = rates[(corner + n - 1) % n];
    // Ring points of the corner's two edges, their far corners included.
    auto onCornerEdges = [&](int c) {
        if (c >= nb) return false;
        const int d = (c - V + nb) % nb;
        return d <= after || nb - d <= before;
    };
    auto isLocked = [&](int t) { return std::find(locked.begin(), locked.end(), t) != locked.end(); };
    int t1 = -1, r1 = 0;
    for (int t = 0; t < nt && t1 < 0; ++t)
        for (int r = 0; r < 3; ++r) {
            const int* tri = facets + 3 * t;
            const int x = tri[(r + 1) % 3], y = tri[(r + 2) % 3];
            if (tri[r] == V && ((x == p && y == q) || (x == q && y == p))) {
                t1 = t;
                r1 = r;
                break;
            }
        }
    if (t1 < 0 || isLocked(t1)) return false;
    const int x = facets[3 * t1 + (r1 + 1) % 3], y = facets[3 * t1 + (r1 + 2) % 3];
    for (int t = 0; t < nt; ++t) {
        if (t == t1) continue;
        int* tri = facets + 3 * t;
        for (int r = 0; r < 3; ++r)
            if (tri[r] == y && tri[(r + 1) % 3] == x) {  // the ear's edge (x, y), the other way round
                const int X = tri[(r + 2) % 3];
                if (onCornerEdges(X) || isLocked(t)) return false;
                int* ear = facets + 3 * t1;
                ear[0] = V, ear[1] = x, ear[2] = X;
                tri[0] = V, tri[1] = X, tri[2] = y;
                locked.push_back(t1);
                locked.push_back(t);
                return true;
            }
    }
    return false;
}
}  // namespace

int flipCornerEars(int* facets, int nt, const int* rates, int n, const uint8_t* corners) {
    std::vector<int> locked;
    int flipped = 0;
    for (int i = 0; i < n; ++i)
        if (corners[i]) flipped += flipCornerEar(facets, nt, rates, n, i, locked);
    return flipped;
}

// ---- Tessellator --------------------------------------------------------
//
// Static topology (built once): every face corner maps to a corner KEY
// (base vertex, UV value); the first face (in face order, with a limit
// surface) using a key evaluates it. Each base vertex has a PRIMARY key (its
// first); other keys of the same vertex are UV-seam duplicates that copy the
// primary's position. Each edge has a static OWNER (first face with a limit
// surface using it) that evaluates its points in canonical order (from
// GetEdgeVertices(e)[0] to [1]); a later face whose UV values at the edge's
// ends differ gets its own SIDE block (its UVs, normals, tangents; the
// owner's positions).
struct Tessellator::Impl {
    const Subdivision& sd;
    Displacement disp;
    int nF = 0, nE = 0;
    // One-shot (tessellate()): face interiors are written straight into the
    // output streams, not cached (and copied there later); the next run()
    // re-evaluates them.
    bool oneShot = false;
    int lastBatch = -1;  // TessOptions::batch of the runs the cache holds (-1: none yet)

    struct Key {
        int32_t face, corner, primary, baseVertex;
    };
    std::vector<uint32_t> cornerOff;   // per face, offset into faceKey
    std::vector<int32_t> faceKey;      // per face corner
    std::vector<Key> keys;
    std::vector<VertexData> keyData;
    std::vector<uint8_t> keyValid;

    std::vector<int32_t> edgeOwner, edgeOwnerLocal;
    struct Side {
        int32_t face, local, edge;
    };
    std::vector<int32_t> faceEdgeSide;  // per face edge (cornerOff layout): -1 = owner's block
    std::vector<Side> sides;
    std::vector<int32_t> ownerRate, sideRate;  // rate the block holds (0 = none)
    // Points of the owner / side edge blocks and of the face interiors, and
    // the faces' facets (pools: one allocation each).
    Pool<VertexData> points;
    Pool<int> facetPool;
    using VBlock = Pool<VertexData>::Block;
    std::vector<VBlock> ownerPts, sidePts, interiorPts;
    std::vector<Pool<int>::Block> facetBlocks;

    // A face's rates in Bfr's layout (faceRates) live at sigOff(f), at most
    // n + 2 of them for an n-sided face.
    std::vector<int> cachedSig;   // the rates the face's interior was evaluated at
    std::vector<int32_t> sigLen;  // per face, 0 = none
    size_t sigOff(int f) const { return cornerOff[f] + 2 * static_cast<size_t>(f); }

    // The tessellation patterns met so far, by parameterization and rates
    // (the key: parameterization type, face size, rates), kept across runs:
    // a camera move meets most sets of rates again. facePattern[f] is face
    // f's in this run (-1: none, or the face makes its own). Cleared when
    // they outgrow TessOptions::patternBudgetBytes.
    std::vector<Pattern> patterns;
    std::unordered_map<std::string, int32_t> patternIndex;
    std::vector<int32_t> facePattern;
    size_t patternBytes = 0;
    bool patternsFull = false;  // a face of the last run found no room

    struct FaceCache {
        int nb = 0, ni = 0, nt = 0;
        bool valid = false;
    };
    std::vector<FaceCache> faces;
    EvaluatorArray evals;  // one per face, bound on first use
    std::vector<uint8_t> evalBound;
    // Edges from a vertex to itself (a face that lists a vertex twice in a
    // row): their points fold back, point j onto point r - j (foldedPoint).
    std::vector<uint8_t> selfEdge;
    static int foldedPoint(bool self, int r, int j) { return self ? std::min(j, r - j) : j; }
    std::vector<uint8_t> twinCorner, faceHasTwin;  // twinEdgeCorners(), per face corner; any, per face

    // Face f's Bfr facets with the ears at its twin-edge corners flipped
    // (flipCornerEars); sig: its rates.
    void flipEars(int f, int* facets, int nt, const int* sig) const {
        if (!faceHasTwin[f]) return;
        const int n = static_cast<int>(cornerOff[f + 1] - cornerOff[f]);
        flipCornerEars(facets, nt, sig, n, twinCorner.data() + cornerOff[f]);
    }

    Impl(const Subdivision& s, const Displacement& d) : sd(s), disp(d) { buildTopology(); }

    void buildTopology() {
        const Far::TopologyLevel& L = sd.base();
        nF = L.GetNumFaces();
        nE = L.GetNumEdges();
        const bool hasUV = sd.hasUVs();
        cornerOff.assign(nF + 1, 0);
        for (int f = 0; f < nF; ++f) cornerOff[f + 1] = cornerOff[f] + L.GetFaceVertices(f).size();
        faceKey.assign(cornerOff[nF], -1);
        faceEdgeSide.assign(cornerOff[nF], -1);
        // Corners at interior valence-2 vertices (flipEars), per face corner.
        twinCorner.assign(cornerOff[nF], 0);
        faceHasTwin.assign(nF, 0);
        for (int f = 0; f < nF; ++f) faceHasTwin[f] = twinEdgeCorners(L, f, twinCorner.data() + cornerOff[f]);
        // The keys of each base vertex as a list threaded through the keys
        // (first key of the vertex, next key of the same vertex): no
        // allocation per vertex.
        std::vector<int32_t> firstKey(L.GetNumVertices(), -1), nextKey, keyUV;
        edgeOwner.assign(nE, -1);
        edgeOwnerLocal.assign(nE, -1);
        std::vector<int32_t> ownerUV0(nE, -1), ownerUV1(nE, -1);
        for (int f = 0; f < nF; ++f) {
            if (!sd.faceHasLimit(f)) continue;
            auto fv = L.GetFaceVertices(f);
            auto fe = L.GetFaceEdges(f);
            const int n = fv.size();
            OpenSubdiv::Far::ConstIndexArray fuv;
            if (hasUV) fuv = L.GetFaceFVarValues(f, 0);
            for (int i = 0; i < n; ++i) {
                int32_t v = fv[i], uvKey = hasUV ? fuv[i] : -1, found = -1, tail = -1;
                for (int32_t k = firstKey[v]; k >= 0; k = nextKey[k]) {
                    if (keyUV[k] == uvKey) found = k;
                    tail = k;
                }
                if (found < 0) {
                    found = static_cast<int32_t>(keys.size());
                    const int32_t primary = firstKey[v] >= 0 ? firstKey[v] : found;
                    keys.push_back({f, i, primary, v});
                    keyUV.push_back(uvKey);
                    nextKey.push_back(-1);
                    (tail >= 0 ? nextKey[tail] : firstKey[v]) = found;
                }
                faceKey[cornerOff[f] + i] = found;
            }
            for (int i = 0; i < n; ++i) {
                const int e = fe[i];
                auto ev = L.GetEdgeVertices(e);
                const bool forward = fv[i] == ev[0];
                int32_t a = -1, b = -1;
                if (hasUV) {
                    a = forward ? fuv[i] : fuv[(i + 1) % n];
                    b = forward ? fuv[(i + 1) % n] : fuv[i];
                }
                if (edgeOwner[e] < 0) {
                    edgeOwner[e] = f;
                    edgeOwnerLocal[e] = i;
                    ownerUV0[e] = a;
                    ownerUV1[e] = b;
                } else if (hasUV && (ownerUV0[e] != a || ownerUV1[e] != b)) {
                    faceEdgeSide[cornerOff[f] + i] = static_cast<int32_t>(sides.size());
                    sides.push_back({f, i, e});
                }
            }
        }
        keyData.resize(keys.size());
        keyValid.assign(keys.size(), 0);
        ownerRate.assign(nE, 0);
        selfEdge.assign(nE, 0);
        for (int e = 0; e < nE; ++e) selfEdge[e] = L.GetEdgeVertices(e)[0] == L.GetEdgeVertices(e)[1];
        ownerPts.assign(nE, {});
        sideRate.assign(sides.size(), 0);
        sidePts.assign(sides.size(), {});
        interiorPts.assign(nF, {});
        facetBlocks.assign(nF, {});
        cachedSig.assign(cornerOff[nF] + 2 * static_cast<size_t>(nF), 0);
        sigLen.assign(nF, 0);
        faces.assign(nF, {});
        evals.init(sd, nF);
        evalBound.assign(nF, 0);
    }

    // The bound evaluator of face f (Bfr surfaces and patch points kept).
    FaceEvaluator* evaluator(int f) {
        if (!evalBound[f]) evalBound[f] = evals[f].bind(f) ? 1 : 2;
        return evalBound[f] == 1 ? &evals[f] : nullptr;
    }

    // evalPoint for coords[2i], coords[2i+1], i < count, into dst(i): the
    // same values, by evalSurfaceBatch.
    template <class Dst>
    static void evalPoints(const FaceEvaluator& ev, int f, const double* coords, int count, const Displacement& disp,
                           bool batch, Dst&& dst) {
        if (!batch) {
            for (int i = 0; i < count; ++i) evalPoint(ev, f, coords[2 * i], coords[2 * i + 1], disp, dst(i));
            return;
        }
        forEachBatch(ev, coords, count, disp, [&](const SurfaceBatch& b, const double* u, const double* v, int n, int i0) {
            for (int k = 0; k < n; ++k)
                store(dst(i0 + k), f, u[k], v[k], {b.P[0][k], b.P[1][k], b.P[2][k]}, {b.N[0][k], b.N[1][k], b.N[2][k]},
                      {b.T[0][k], b.T[1][k], b.T[2][k], b.T[3][k]}, {b.uv[0][k], b.uv[1][k]},
                      {b.uvScale[0][k], b.uvScale[1][k]}, b.offset[k]);
        });
    }

    // The points coords[2i], coords[2i+1], i < count, through
    // evalSurfaceBatch kMax at a time: sink(batch, u, v, n, i0) for points
    // [i0, i0 + n).
    template <class Sink>
    static void forEachBatch(const FaceEvaluator& ev, const double* coords, int count, const Displacement& disp,
                             Sink&& sink) {
        constexpr int K = SurfaceBatch::kMax;
        SurfaceBatch b;
        double u[K], v[K];
        for (int i0 = 0; i0 < count; i0 += K) {
            const int n = std::min(K, count - i0);
            for (int k = 0; k < n; ++k) {
                u[k] = coords[2 * (i0 + k)];
                v[k] = coords[2 * (i0 + k) + 1];
            }
            evalSurfaceBatch(ev, u, v, n, disp, b);
            sink(b, u, v, n, i0);
        }
    }

    template <class Out>
    static void evalPoint(const FaceEvaluator& ev, int f, double u, double v, const Displacement& disp, Out&& out) {
        SurfacePoint sp;
        evalSurface(ev, u, v, disp, sp, true);
        store(out, f, u, v, sp.P, sp.N, sp.T, sp.uv, sp.uvScale, sp.offset);
    }

    // The output streams, and one vertex of them with its position id: where
    // a one-shot run stores face interiors (the conversions of the cached
    // VertexData and phase D's copy, in one step: the same bits).
    struct Streams {
        glm::dvec3* P;
        glm::vec3* N;
        glm::vec4* T;
        glm::vec2* UV;
        glm::vec2* uvScale;
        int32_t* face;
        glm::vec2* param;
        float* offset;
        int32_t* pos;
    };
    struct OutVertex {
        const Streams* s;
        int32_t idx, pos;
    };
    static void store(const OutVertex& o, int f, double u, double v, const glm::dvec3& P, const glm::dvec3& N,
                      const glm::dvec4& T, const glm::dvec2& uv, const glm::dvec2& uvScale, double offset) {
        VertexData d;
        store(d, f, u, v, P, N, T, uv, uvScale, offset);
        o.s->P[o.idx] = d.P;
        o.s->N[o.idx] = d.N;
        o.s->T[o.idx] = d.T;
        o.s->UV[o.idx] = d.UV;
        o.s->uvScale[o.idx] = d.uvScale;
        o.s->face[o.idx] = d.face;
        o.s->param[o.idx] = d.param;
        o.s->offset[o.idx] = d.offset;
        o.s->pos[o.idx] = o.pos;
    }

    // Impl::store(OutVertex) for points [0, n) of a batch, one stream at a time
    // (the same conversions, so the same bits).
    static void writeStreams(const SurfaceBatch& b, const double* u, const double* v, int n, int f, const Streams& s,
                             int32_t first, int32_t firstPos) {
        glm::dvec3* __restrict P = s.P + first;
        glm::vec3* __restrict N = s.N + first;
        glm::vec4* __restrict T = s.T + first;
        glm::vec2* __restrict UV = s.UV + first;
        glm::vec2* __restrict uvScale = s.uvScale + first;
        int32_t* __restrict face = s.face + first;
        glm::vec2* __restrict param = s.param + first;
        float* __restrict offset = s.offset + first;
        int32_t* __restrict pos = s.pos + first;
        writeBatchStreams(b, u, v, n, f, P, N, T, UV, uvScale, face, param, offset, pos, firstPos);
    }

    // evalPoints into consecutive output vertices first, first + 1, ...
    // (position ids firstPos, ...): the same values, written stream by
    // stream from the batch (loops the compiler vectorises, consecutive
    // stores) instead of one vertex, eight streams, at a time.
    static void evalPointsToStreams(const FaceEvaluator& ev, int f, const double* coords, int count,
                                    const Displacement& disp, bool batch, const Streams& s, int32_t first,
                                    int32_t firstPos) {
        if (!batch) {
            evalPoints(ev, f, coords, count, disp, false,
                       [&](int c) { return OutVertex{&s, first + c, firstPos + c}; });
            return;
        }
        forEachBatch(ev, coords, count, disp, [&](const SurfaceBatch& b, const double* u, const double* v, int n, int i0) {
            writeStreams(b, u, v, n, f, s, first + i0, firstPos + i0);
        });
    }

    // A surface point as the output keeps it (attributes in float).
    static void store(VertexData& out, int f, double u, double v, const glm::dvec3& P, const glm::dvec3& N,
                      const glm::dvec4& T, const glm::dvec2& uv, const glm::dvec2& uvScale, double offset) {
        out.P = P;
        out.N = glm::vec3(N);
        out.T = glm::vec4(T);
        out.UV = glm::vec2(uv);
        out.uvScale = glm::vec2(toScale(uvScale.x), toScale(uvScale.y));
        out.face = f;
        out.param = glm::vec2(static_cast<float>(u), static_cast<float>(v));
        out.offset = static_cast<float>(offset);
    }
};

namespace {
// Physical memory, or the cgroup (v2) limit where lower; 0 if unknown.
uint64_t machineMemoryBytes() {
    static const uint64_t bytes = [] {
        uint64_t m = 0;
#if defined(_SC_PHYS_PAGES) && defined(_SC_PAGE_SIZE)
        const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
        if (pages > 0 && page > 0) m = static_cast<uint64_t>(pages) * static_cast<uint64_t>(page);
#endif
        std::ifstream cg("/sys/fs/cgroup/memory.max");
        unsigned long long limit = 0;
        if (cg >> limit && limit > 0 && (m == 0 || limit < m)) m = limit;  // "max" reads as no number
        return m;
    }();
    return bytes;
}
std::string gib(double bytes) {
    char b[32];
    const double g = bytes / double(uint64_t(1) << 30);  // (a 5 MiB limit printed as "0.0 GiB")
    std::snprintf(b, sizeof b, g < 0.995 ? "%.2g GiB" : "%.1f GiB", g);
    return b;
}
}  // namespace

TessellationTooLarge::TessellationTooLarge(int64_t vertices, int64_t triangles)
    : TessellationTooLarge("about " + std::to_string(vertices) + " vertices and " + std::to_string(triangles) +
                               " triangles, more than the " + std::to_string(kMaxTessVertices) + " a mesh can index",
                           vertices, triangles) {}

Tessellator::Tessellator(const Subdivision& sd, const Displacement& disp) : impl_(std::make_unique<Impl>(sd, disp)) {}
Tessellator::~Tessellator() = default;

size_t Tessellator::cachedPoints() const { return impl_->points.size(); }
size_t Tessellator::cachedPatterns() const { return impl_->patterns.size(); }
size_t Tessellator::cachedPatternBytes() const { return impl_->patternBytes; }

void Tessellator::clearCache() {
    Impl& I = *impl_;
    std::fill(I.keyValid.begin(), I.keyValid.end(), 0);
    std::fill(I.ownerRate.begin(), I.ownerRate.end(), 0);
    std::fill(I.sideRate.begin(), I.sideRate.end(), 0);
    for (auto& fc : I.faces) fc = {};
    I.points.release({&I.ownerPts, &I.sidePts, &I.interiorPts});
    I.facetPool.release({&I.facetBlocks});
}

const TessMesh& Tessellator::run(const TessRates& rates, const TessOptions& opts, TessStats* stats) {
    try {
        return runOnce(rates, opts, stats);
    } catch (const TessellationTooLarge&) {
        throw;  // thrown before anything was placed: the cache is as it was
    } catch (...) {
        // Anything else (out of memory, a face Bfr cannot evaluate) may come
        // after blocks were placed anew or counts changed, while the flags
        // still call the old contents valid: a later run would reuse
        // garbage. The cache and the half-written mesh are dropped instead.
        clearCache();
        mesh_ = {};
        throw;
    }
}

const TessMesh& Tessellator::runOnce(const TessRates& rates, const TessOptions& opts, TessStats* stats) {
    const auto t0 = Clock::now();
    Impl& I = *impl_;
    // Batch and per-point evaluation agree to rounding, not to the bit: the
    // cache holds the points of one of them.
    if (I.lastBatch != static_cast<int>(opts.batch)) {
        if (I.lastBatch >= 0) clearCache();
        I.lastBatch = static_cast<int>(opts.batch);
    }
    const Subdivision& sd = I.sd;
    const Far::TopologyLevel& L = sd.base();
    const int nF = I.nF;
    assert(rates.edge.size() == static_cast<size_t>(I.nE));
    assert(rates.inner.empty() || rates.inner.size() == 2 * static_cast<size_t>(nF));
    assert(rates.drop.empty() || rates.drop.size() == static_cast<size_t>(nF));
    const Bfr::Tessellation::Options topts = tessOptions();
    TessStats st;
    auto dropped = [&](int f) { return !rates.drop.empty() && rates.drop[f]; };

    // ---- which faces have work: interior (rates changed), owned corners, owned edges ----
    std::vector<uint8_t> work(nF, 0), sideWork(nF, 0), interiorWork(nF, 0);
    std::vector<int> newSig(I.cachedSig.size());  // layout of Impl::sigOff
    std::vector<int32_t> newLen(nF, 0);
    for (int f = 0; f < nF; ++f) {
        if (!sd.faceHasLimit(f)) { ++st.facesWithoutLimit; continue; }
        if (dropped(f)) ++st.facesDropped;
        else ++st.facesTessellated;
        auto fe = L.GetFaceEdges(f);
        const int n = fe.size();
        int* sig = newSig.data() + I.sigOff(f);
        newLen[f] = faceRates(sd, rates, f, sig);
        const int* old = I.cachedSig.data() + I.sigOff(f);
        const bool same = I.faces[f].valid && I.sigLen[f] == newLen[f] && std::equal(sig, sig + newLen[f], old);
        if (!dropped(f) && !same) work[f] = interiorWork[f] = 1;
        for (int i = 0; i < n; ++i) {
            int32_t k = I.faceKey[I.cornerOff[f] + i];
            if (!I.keyValid[k] && I.keys[k].face == f) {
                if (I.keys[k].primary == k) work[f] = 1;
                else sideWork[f] = 1;
            }
            const int e = fe[i];
            if (I.edgeOwner[e] == f && I.ownerRate[e] != rates.edge[e]) work[f] = 1;
            int32_t side = I.faceEdgeSide[I.cornerOff[f] + i];
            if (side >= 0 && I.sideRate[side] != rates.edge[e]) sideWork[f] = 1;
        }
    }

    // ---- the blocks this run writes, placed before the parallel phases ----
    I.points.compact({&I.ownerPts, &I.sidePts, &I.interiorPts});
    I.facetPool.compact({&I.facetBlocks});
    struct Counts {
        int nb = 0, ni = 0, nt = 0;
    };
    std::vector<Counts> counts(nF);  // of the faces whose interior is (re)evaluated
    // The counts first, and their sums in 64 bits: rates a mesh cannot index
    // (2^31 vertices or triangles: uniform 2^10 on the car) are an error,
    // thrown before anything is placed or allocated, so the Tessellator is
    // left as it was (an overflowed size would have been writes past the end).
    // Shared patterns (opts.patterns, in a Tessellator that is run again:
    // a one-shot run meets each set of rates on about two faces, and its
    // patterns would be fresh memory, dearer than Bfr's work per face): a
    // face that phase A or B visits looks its pattern up (its counts are the
    // pattern's); new ones are made after the size check, in parallel (Bfr's
    // counts until then). Faces whose new pattern would take the kept ones
    // past opts.patternBudgetBytes make their own, as without opts.patterns,
    // and the next run starts afresh (the kept ones are then those of a view
    // the camera has left).
    const bool usePatterns = opts.patterns && !I.oneShot;
    if (!usePatterns || I.patternsFull || I.patternBytes > opts.patternBudgetBytes) {
        I.patterns.clear();
        I.patternIndex.clear();
        I.patternBytes = 0;
        I.patternsFull = false;
    }
    I.facePattern.assign(nF, -1);
    std::vector<std::string> pendingKey(usePatterns ? nF : 0);
    std::vector<int> pending;
    std::string key;
    int64_t vertexBound = 0, triangleSum = 0;
    for (int f = 0; f < nF; ++f) {
        bool known = false, isNew = false;
        if (usePatterns && sd.faceHasLimit(f) && (work[f] || sideWork[f])) {
            const Bfr::Parameterization p = sd.factory().GetFaceParameterization(f);
            const int head[3] = {static_cast<int>(p.GetType()), p.GetFaceSize(), newLen[f]};
            key.assign(reinterpret_cast<const char*>(head), sizeof head);
            key.append(reinterpret_cast<const char*>(newSig.data() + I.sigOff(f)), sizeof(int) * newLen[f]);
            if (auto it = I.patternIndex.find(key); it != I.patternIndex.end()) {
                I.facePattern[f] = it->second;
                const Pattern& pat = I.patterns[it->second];
                counts[f] = {pat.nb, pat.ni, pat.nt};
                known = true;
            } else {
                pendingKey[f] = key;
                pending.push_back(f);
                isNew = true;
            }
        }
        if ((interiorWork[f] || isNew) && !known) {  // (a new pattern's size is checked below)
            Bfr::Tessellation tess(sd.factory().GetFaceParameterization(f), newLen[f], newSig.data() + I.sigOff(f),
                                   topts);
            Counts& c = counts[f];
            c.nb = tess.GetNumBoundaryCoords();
            c.ni = tess.GetNumCoords() - c.nb;
            c.nt = tess.GetNumFacets();
        }
        if (!sd.faceHasLimit(f) || dropped(f)) continue;
        const Counts c = interiorWork[f] ? counts[f] : Counts{I.faces[f].nb, I.faces[f].ni, I.faces[f].nt};
        vertexBound += static_cast<int64_t>(c.nb) + c.ni;  // borders counted by both sides: an upper bound
        triangleSum += c.nt;
    }
    if (vertexBound > kMaxTessVertices || triangleSum > kMaxTessVertices)
        throw TessellationTooLarge(vertexBound, triangleSum);
    // The cache's pools have 32-bit offsets: what this run may place there
    // (at most every point and facet anew) must fit too, checked before the
    // first place() so that a throw leaves the pools as they were.
    if (!I.oneShot &&
        (I.points.used + static_cast<uint64_t>(vertexBound) > UINT32_MAX ||
         I.facetPool.used + 3 * static_cast<uint64_t>(triangleSum) > UINT32_MAX))
        throw TessellationTooLarge("about " + std::to_string(vertexBound) + " points and " +
                                       std::to_string(triangleSum) +
                                       " triangles on top of what the incremental cache holds exceed its 2^32 items",
                                   vertexBound, triangleSum);
    // The output streams and indices (and, incremental, the cached points)
    // must fit in memory: past it the kernel kills the process part way.
    {
        // (By default half the machine's: the error measurement keeps about as
        // much again per vertex, and the writers need their buffers.)
        // An incremental run's pools hold up to 1.5 times what is live
        // (compact() runs once a third is abandoned), points and facets.
        // Or what the pools already hold (compacted above) when that is more.
        const uint64_t limit = opts.memoryLimitBytes ? opts.memoryLimitBytes : machineMemoryBytes() / 2;
        const double cache = I.oneShot ? 0.0 : 1.5;
        const double cachePoints = std::max(cache * static_cast<double>(vertexBound), static_cast<double>(I.points.size()));
        const double cacheFacets =
            std::max(cache * 3 * static_cast<double>(triangleSum), static_cast<double>(I.facetPool.size()));
        const double need = static_cast<double>(vertexBound) * TessMesh::kBytesPerVertex +
                            cachePoints * sizeof(VertexData) + cacheFacets * sizeof(int) +
                            static_cast<double>(triangleSum) * (3 * sizeof(uint32_t) + opts.callerBytesPerTriangle);
        if (limit > 0 && need > static_cast<double>(limit))
            throw TessellationTooLarge("about " + std::to_string(vertexBound) + " vertices and " +
                                           std::to_string(triangleSum) + " triangles need " + gib(need) +
                                           ", more than the " + gib(static_cast<double>(limit)) + " of memory " +
                                           (opts.memoryLimitBytes ? "allowed" : "allowed (half of this machine's)"),
                                       vertexBound, triangleSum, /*memory=*/true);
    }
    for (int f = 0; f < nF; ++f) {
        if (!work[f] && !sideWork[f]) continue;
        auto fe = L.GetFaceEdges(f);
        for (int i = 0; i < fe.size(); ++i) {
            const int e = fe[i], r = std::max(1, rates.edge[e]);
            if (work[f] && I.edgeOwner[e] == f && I.ownerRate[e] != r) I.points.place(I.ownerPts[e], r - 1);
            const int32_t side = I.faceEdgeSide[I.cornerOff[f] + i];
            if (sideWork[f] && side >= 0 && I.sideRate[side] != r) I.points.place(I.sidePts[side], r - 1);
        }
        if (interiorWork[f]) {
            const Counts& c = counts[f];
            // A one-shot run caches neither (interiors and triangles go
            // straight into the output): no fresh pool pages to fault in.
            if (!I.oneShot) {
                I.points.place(I.interiorPts[f], c.ni);
                I.facetPool.place(I.facetBlocks[f], 3 * static_cast<size_t>(c.nt));
            }
        }
    }
    I.points.commit();
    I.facetPool.commit();

    const int threads = workerThreads(opts.threads);
    tbb::task_arena arena(threads);
    tbb::enumerable_thread_specific<int64_t> evaluated(0);
    tbb::enumerable_thread_specific<std::vector<int32_t>> slotBuf;
    tbb::enumerable_thread_specific<std::vector<double>> ringCoords;
    tbb::enumerable_thread_specific<std::vector<VertexData*>> ringDst;

    // Face f's pattern at its current rates: the shared one, or (without
    // opts.patterns, the "before" of the benchmarks) made for the face.
    tbb::enumerable_thread_specific<Pattern> ownPattern;
    auto patternOf = [&](int f, const FaceEvaluator& ev) -> const Pattern& {
        if (I.facePattern[f] >= 0) return I.patterns[I.facePattern[f]];
        Pattern& pat = ownPattern.local();
        makePattern(ev.parameterization(), newLen[f], newSig.data() + I.sigOff(f), topts, pat);
        return pat;
    };
    // Its boundary ring's coordinates only (phase B): a face without a
    // shared pattern needs none of the interior or the facets.
    tbb::enumerable_thread_specific<std::vector<double>> ownRing;
    auto ringOf = [&](int f, const FaceEvaluator& ev) -> const double* {
        if (I.facePattern[f] >= 0) return I.patterns[I.facePattern[f]].coords.data();
        std::vector<double>& coords = ownRing.local();
        const Bfr::Tessellation tess(ev.parameterization(), newLen[f], newSig.data() + I.sigOff(f), topts);
        coords.resize(2 * static_cast<size_t>(tess.GetNumBoundaryCoords()));
        tess.GetBoundaryCoords(coords.data());
        return coords.data();
    };

    // Phase timings (TessStats): lap(x) sets x to the time since the last lap.
    // The run's time is that of the last lap, so the laps add up to it.
    Clock::time_point lastLap = t0;
    auto lap = [&lastLap](double& ms) {
        const auto now = Clock::now();
        ms = std::chrono::duration<double, std::milli>(now - lastLap).count();
        lastLap = now;
    };
    // The new patterns: numbered in face order, made in parallel.
    std::vector<int> maker;  // per new pattern, the face it is made from
    const size_t firstNew = I.patterns.size();
    size_t keptBytes = I.patternBytes;
    try {
        for (int f : pending) {
            auto it = I.patternIndex.find(pendingKey[f]);
            if (it == I.patternIndex.end()) {
                const Counts& c = counts[f];
                const size_t bytes = patternBytes(c.nb, c.ni, c.nt);
                if (keptBytes + bytes > opts.patternBudgetBytes) {  // the face makes its own
                    I.patternsFull = true;
                    continue;
                }
                keptBytes += bytes;
                it = I.patternIndex.emplace(std::move(pendingKey[f]), static_cast<int32_t>(firstNew + maker.size())).first;
                maker.push_back(f);
            }
            I.facePattern[f] = it->second;
        }
        I.patterns.resize(firstNew + maker.size());
        if (!maker.empty())
            arena.execute([&] {
                tbb::parallel_for(tbb::blocked_range<size_t>(0, maker.size(), 4), [&](const tbb::blocked_range<size_t>& r) {
                    for (size_t i = r.begin(); i != r.end(); ++i) {
                        const int f = maker[i];
                        makePattern(sd.factory().GetFaceParameterization(f), newLen[f], newSig.data() + I.sigOff(f),
                                    topts, I.patterns[firstNew + i]);
                    }
                });
            });
    } catch (...) {  // (out of memory) no half-made pattern stays
        std::erase_if(I.patternIndex, [&](const auto& kv) { return static_cast<size_t>(kv.second) >= firstNew; });
        I.patterns.resize(firstNew);
        throw;
    }
    I.patternBytes = keptBytes;
    st.patternsMade = static_cast<int>(maker.size());
    for (int f = 0; f < nF; ++f)
        st.facesWithOwnPattern += I.facePattern[f] < 0 && sd.faceHasLimit(f) && (work[f] || sideWork[f]);
    lap(st.msPrepare);
    // Every face with work is bound first (in parallel), so that the counts
    // of the faces whose interior changes are known, as the numbering needs
    // them, before anything is evaluated. (A face that fails to bind keeps
    // its old counts, none for a fresh one, as it did before.)
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<int>(0, nF, 4), [&](const tbb::blocked_range<int>& r) {
            for (int f = r.begin(); f != r.end(); ++f)
                if (work[f] || sideWork[f]) I.evaluator(f);
        });
    });
    // A face that has a limit surface but that Bfr cannot evaluate (no
    // known input: Subdivision::create refuses the faces it knows of) would
    // leave its corners, edges and triangles unwritten: an error.
    for (int f = 0; f < nF; ++f)
        if ((work[f] || sideWork[f]) && I.evalBound[f] == 2)
            throw std::runtime_error("tessellate: face " + std::to_string(f) +
                                     ": OpenSubdiv's Bfr could not build its limit surface (please report this mesh)");
    for (int f = 0; f < nF; ++f)
        if (interiorWork[f] && I.evalBound[f] == 1) {
            Impl::FaceCache& fc = I.faces[f];
            fc.nb = counts[f].nb;
            fc.ni = counts[f].ni;
            fc.nt = counts[f].nt;
        }

    lap(st.msBind);
    // ---- phase C: output numbering in face order (serial, per face and corner) ----
    // Each output vertex is created by the first face (in face order) that
    // emits it: a corner key, an edge block (owner or seam side) or its own
    // interior. This pass only decides who creates what at which index (it
    // needs only the faces' counts, set above); the vertices themselves are
    // written in parallel: interiors of a one-shot run in phase A, the rest
    // in phase D.
    TessMesh& out = mesh_;
    // Cleared, not replaced: a run after the first reuses the capacity
    // (no fresh pages to fault in for a camera move).
    out.P.clear(); out.N.clear(); out.T.clear(); out.UV.clear(); out.uvScale.clear(); out.face.clear(); out.param.clear();
    out.posId.clear(); out.offset.clear(); out.indices.clear();
    out.faceTriStart.assign(nF + 1, 0);
    out.faceVertStart.assign(nF + 1, 0);
    std::vector<int32_t> keyOut(I.keys.size(), -1), keyPos(I.keys.size(), -1), keyMaker(I.keys.size(), -1);
    std::vector<int32_t> basePos(L.GetNumVertices(), -1);
    std::vector<int32_t> ownerOut(I.nE, -1), sideOut(I.sides.size(), -1), edgePos(I.nE, -1);
    std::vector<int32_t> ownerMaker(I.nE, -1), sideMaker(I.sides.size(), -1);
    std::vector<int32_t> interiorStart(nF, 0), interiorPos(nF, 0);
    int32_t nextPos = 0, nextVert = 0;
    for (int f = 0; f < nF; ++f) {
        out.faceVertStart[f] = static_cast<uint32_t>(nextVert);
        out.faceTriStart[f + 1] = out.faceTriStart[f];
        if (!sd.faceHasLimit(f) || dropped(f)) continue;
        const Impl::FaceCache& fc = I.faces[f];
        auto fe = L.GetFaceEdges(f);
        const int n = fe.size();
        const int* sig = newSig.data() + I.sigOff(f);
        for (int i = 0; i < n; ++i) {
            int32_t k = I.faceKey[I.cornerOff[f] + i];
            if (keyOut[k] < 0) {
                int32_t v = I.keys[k].baseVertex;
                if (basePos[v] < 0) basePos[v] = nextPos++;
                keyOut[k] = nextVert++;
                keyPos[k] = basePos[v];
                keyMaker[k] = f;
            }
        }
        for (int i = 0; i < n; ++i) {
            const int e = fe[i], r = sig[i];
            if (r <= 1) continue;
            int32_t side = I.faceEdgeSide[I.cornerOff[f] + i];
            int32_t& start = side >= 0 ? sideOut[side] : ownerOut[e];
            if (start >= 0) continue;
            if (edgePos[e] < 0) {
                edgePos[e] = nextPos;
                nextPos += I.selfEdge[e] ? r / 2 : r - 1;  // (foldedPoint)
            }
            start = nextVert;
            nextVert += r - 1;
            (side >= 0 ? sideMaker[side] : ownerMaker[e]) = f;
        }
        interiorStart[f] = nextVert;
        interiorPos[f] = nextPos;
        nextVert += fc.ni;
        nextPos += fc.ni;
        out.faceTriStart[f + 1] = out.faceTriStart[f] + fc.nt;
    }
    out.faceVertStart[nF] = static_cast<uint32_t>(nextVert);

    const size_t nv = static_cast<size_t>(nextVert);
    // Sized, not zeroed (NoInitVector): phases A and D write every vertex
    // and index exactly once (each is created by one face, above).
    out.P.resize(nv); out.N.resize(nv); out.T.resize(nv); out.UV.resize(nv); out.uvScale.resize(nv); out.face.resize(nv);
    out.param.resize(nv); out.offset.resize(nv); out.posId.resize(nv);
    out.indices.resize(3 * static_cast<size_t>(out.faceTriStart[nF]));
    out.numPositions = nextPos;
    // The streams' pointers held in locals: through out.X[i] every store
    // could move the other vectors' data pointers, so each would be reloaded.
    glm::dvec3* const oP = out.P.data();
    glm::vec3* const oN = out.N.data();
    glm::vec4* const oT = out.T.data();
    glm::vec2* const oUV = out.UV.data();
    glm::vec2* const oUVScale = out.uvScale.data();
    int32_t* const oFace = out.face.data();
    glm::vec2* const oParam = out.param.data();
    float* const oOffset = out.offset.data();
    int32_t* const oPos = out.posId.data();
    auto put = [=](int32_t i, const VertexData& d, int32_t pos) {
        oP[i] = d.P;
        oN[i] = d.N;
        oT[i] = d.T;
        oUV[i] = d.UV;
        oUVScale[i] = d.uvScale;
        oFace[i] = d.face;
        oParam[i] = d.param;
        oOffset[i] = d.offset;
        oPos[i] = pos;
    };
    const Impl::Streams streams{oP, oN, oT, oUV, oUVScale, oFace, oParam, oOffset, oPos};

    // Output vertex of each point of face f's boundary ring (Bfr's order:
    // corner i, then edge i's points from corner i on), into map[0, nb).
    auto boundaryMap = [&](int f, int32_t* map) {
        auto fe = L.GetFaceEdges(f);
        auto fv = L.GetFaceVertices(f);
        const int n = fe.size();
        const int* sig = newSig.data() + I.sigOff(f);
        int b = 0;
        for (int i = 0; i < n; ++i) {
            map[b] = keyOut[I.faceKey[I.cornerOff[f] + i]];
            const int e = fe[i], r = sig[i];
            if (r > 1) {
                const int32_t side = I.faceEdgeSide[I.cornerOff[f] + i];
                const int32_t start = side >= 0 ? sideOut[side] : ownerOut[e];
                const bool forward = fv[i] == L.GetEdgeVertices(e)[0];
                for (int j = 1; j < r; ++j) map[b + j] = start + ((forward ? j : r - j) - 1);
            }
            b += r;
        }
    };

    lap(st.msNumber);
    // ---- phase A: primary corners, owner edge blocks, interiors ----
    auto phaseA = [&](int f) {
        FaceEvaluator* ev = I.evaluator(f);
        if (!ev) return;
        int64_t& count = evaluated.local();
        auto fe = L.GetFaceEdges(f);
        auto fv = L.GetFaceVertices(f);
        const int n = fe.size();
        const int* sig = newSig.data() + I.sigOff(f);
        // A one-shot run (which shares no patterns) makes the face's
        // coordinates here and has Bfr write its facets straight into the
        // output later (oneShotTess).
        std::optional<Bfr::Tessellation> oneShotTess;
        const Pattern* patp;
        if (I.oneShot) {
            assert(I.facePattern[f] < 0);
            oneShotTess.emplace(ev->parameterization(), newLen[f], sig, topts);
            Pattern& own = ownPattern.local();
            patternCoords(*oneShotTess, own);
            patp = &own;
        } else {
            patp = &patternOf(f, *ev);
        }
        const Pattern& pat = *patp;
        const int nb = pat.nb;
        const double* coords = pat.coords.data();
        int b = 0;
        // The primary corners and owned edge points this face evaluates, in
        // ring order, as one batch.
        std::vector<double>& rc = ringCoords.local();
        std::vector<VertexData*>& rd = ringDst.local();
        rc.clear();
        rd.clear();
        bool folds = false;  // an owned self-edge among them
        for (int i = 0; i < n; ++i) {
            int32_t k = I.faceKey[I.cornerOff[f] + i];
            if (!I.keyValid[k] && I.keys[k].face == f && I.keys[k].primary == k) {
                rc.push_back(coords[2 * b]);
                rc.push_back(coords[2 * b + 1]);
                rd.push_back(&I.keyData[k]);
            }
            const int e = fe[i], r = sig[i];
            if (I.edgeOwner[e] == f && I.ownerRate[e] != r) {
                folds |= I.selfEdge[e] != 0;
                VertexData* pts = I.points.at(I.ownerPts[e]);
                const bool forward = fv[i] == L.GetEdgeVertices(e)[0];
                rc.insert(rc.end(), coords + 2 * (b + 1), coords + 2 * (b + r));
                for (int j = 0; j < r - 1; ++j) rd.push_back(&pts[forward ? j : r - 2 - j]);
            }
            b += r;
        }
        Impl::evalPoints(*ev, f, rc.data(), static_cast<int>(rd.size()), I.disp, opts.batch,
                         [&](int j) -> VertexData& { return *rd[j]; });
        count += static_cast<int64_t>(rd.size());
        // A self-edge's two halves are one curve: the far half takes the
        // near half's positions (as a seam side takes its owner's), so the
        // fold closes to the bit; phase C gives them one position id.
        for (int i = 0; folds && i < n; ++i) {
            const int e = fe[i], r = sig[i];
            if (!I.selfEdge[e] || I.edgeOwner[e] != f || I.ownerRate[e] == r) continue;
            VertexData* pts = I.points.at(I.ownerPts[e]);
            for (int j = r / 2 + 1; j < r; ++j) {
                pts[j - 1].P = pts[r - j - 1].P;
                pts[j - 1].offset = pts[r - j - 1].offset;
            }
        }
        Impl::FaceCache& fc = I.faces[f];
        if (interiorWork[f]) {
            std::copy(sig, sig + newLen[f], I.cachedSig.data() + I.sigOff(f));
            I.sigLen[f] = newLen[f];
            assert(fc.nb == nb && fc.ni == pat.ni && fc.nt == pat.nt);
            VertexData* interior = I.oneShot ? nullptr : I.points.at(I.interiorPts[f]);
            // Cached, or (one-shot) straight into the output, in the
            // pattern's (Bfr's) order: it depends only on the rates, so
            // every path (batch or not, cached or one-shot) numbers alike.
            const double* pts = coords + 2 * nb;
            if (I.oneShot)
                Impl::evalPointsToStreams(*ev, f, pts, fc.ni, I.disp, opts.batch, streams, interiorStart[f],
                                          interiorPos[f]);
            else
                Impl::evalPoints(*ev, f, pts, fc.ni, I.disp, opts.batch,
                                 [&](int c) -> VertexData& { return interior[c]; });
            // Facets: the pattern's (ring index, or nb + Bfr's interior index) are
            // the cached numbering as they are; a one-shot run, which made
            // no facets for its pattern, maps Bfr's straight to the output's
            // vertex indices through one table per face (phase D then has
            // nothing to do for this face's triangles): a lookup per index,
            // not a branch on boundary vs interior.
            const int nidx = 3 * fc.nt;
            if (I.oneShot) {
                // Bfr's facets (ring index, or nb + Bfr's interior index)
                // written into the output and renumbered there.
                std::vector<int32_t>& map = slotBuf.local();
                map.resize(static_cast<size_t>(nb) + fc.ni);
                boundaryMap(f, map.data());
                for (int c = 0; c < fc.ni; ++c) map[nb + c] = interiorStart[f] + c;
                uint32_t* const dst = out.indices.data() + 3 * static_cast<size_t>(out.faceTriStart[f]);
                // The block was sized by the counts; Bfr writes its own.
                if (oneShotTess->GetNumFacets() != fc.nt)
                    throw std::logic_error("tessellate: face " + std::to_string(f) + " has " +
                                           std::to_string(oneShotTess->GetNumFacets()) + " triangles, " +
                                           std::to_string(fc.nt) + " counted");
                int* const idx = reinterpret_cast<int*>(dst);  // (int and uint32_t may alias)
                oneShotTess->GetFacets(idx);
                I.flipEars(f, idx, fc.nt, sig);
                for (int k = 0; k < nidx; ++k) dst[k] = static_cast<uint32_t>(map[idx[k]]);
            } else {
                int* const own = I.facetPool.at(I.facetBlocks[f]);
                std::copy(pat.facets.begin(), pat.facets.begin() + nidx, own);
                I.flipEars(f, own, fc.nt, sig);
            }
            count += fc.ni;
            fc.valid = true;
        }
    };
    // ---- phase B: seam duplicates (their own UV frame, the primary's position) ----
    auto phaseB = [&](int f) {
        FaceEvaluator* ev = I.evaluator(f);
        if (!ev) return;
        int64_t& count = evaluated.local();
        const double* coords = ringOf(f, *ev);
        auto fe = L.GetFaceEdges(f);
        auto fv = L.GetFaceVertices(f);
        const int n = fe.size();
        const int* sig = newSig.data() + I.sigOff(f);
        int b = 0;
        for (int i = 0; i < n; ++i) {
            int32_t k = I.faceKey[I.cornerOff[f] + i];
            if (!I.keyValid[k] && I.keys[k].face == f && I.keys[k].primary != k) {
                VertexData& d = I.keyData[k];
                Impl::evalPoint(*ev, f, coords[2 * b], coords[2 * b + 1], I.disp, d);
                d.P = I.keyData[I.keys[k].primary].P;
                d.offset = I.keyData[I.keys[k].primary].offset;
                ++count;
            }
            const int e = fe[i], r = sig[i];
            int32_t side = I.faceEdgeSide[I.cornerOff[f] + i];
            if (side >= 0 && I.sideRate[side] != r) {
                VertexData* pts = I.points.at(I.sidePts[side]);
                const VertexData* owner = I.points.at(I.ownerPts[e]);
                const bool forward = fv[i] == L.GetEdgeVertices(e)[0];
                for (int j = 1; j < r; ++j) {
                    int c = b + j, kk = forward ? j : r - j;
                    VertexData& d = pts[kk - 1];
                    Impl::evalPoint(*ev, f, coords[2 * c], coords[2 * c + 1], I.disp, d);
                    d.P = owner[kk - 1].P;
                    d.offset = owner[kk - 1].offset;
                }
                count += r - 1;
            }
            b += r;
        }
    };
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<int>(0, nF, 1), [&](const tbb::blocked_range<int>& r) {
            for (int f = r.begin(); f != r.end(); ++f)
                if (work[f]) phaseA(f);
        });
    });
    // Primary keys and owner blocks are now current.
    for (int f = 0; f < nF; ++f)
        if (work[f]) {
            auto fe = L.GetFaceEdges(f);
            for (int i = 0; i < fe.size(); ++i) {
                int32_t k = I.faceKey[I.cornerOff[f] + i];
                if (I.keys[k].face == f && I.keys[k].primary == k) I.keyValid[k] = 1;
                if (I.edgeOwner[fe[i]] == f) I.ownerRate[fe[i]] = rates.edge[fe[i]];
            }
            if (!dropped(f)) ++st.facesEvaluated;
        }
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<int>(0, nF, 1), [&](const tbb::blocked_range<int>& r) {
            for (int f = r.begin(); f != r.end(); ++f)
                if (sideWork[f]) phaseB(f);
        });
    });
    for (int f = 0; f < nF; ++f)
        if (sideWork[f]) {
            auto fe = L.GetFaceEdges(f);
            for (int i = 0; i < fe.size(); ++i) {
                int32_t k = I.faceKey[I.cornerOff[f] + i];
                if (I.keys[k].face == f) I.keyValid[k] = 1;
                int32_t side = I.faceEdgeSide[I.cornerOff[f] + i];
                if (side >= 0) I.sideRate[side] = rates.edge[fe[i]];
            }
        }
    for (int64_t c : evaluated) st.pointsEvaluated += c;

    lap(st.msEvaluate);
    // ---- phase D: each face writes the vertices it created (but a one-shot
    // run's interiors, written in phase A) and its triangles ----
    tbb::enumerable_thread_specific<std::vector<int32_t>> ringBuf;
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<int>(0, nF, 8), [&](const tbb::blocked_range<int>& range) {
            std::vector<int32_t>& bm = ringBuf.local();
            for (int f = range.begin(); f != range.end(); ++f) {
                if (!sd.faceHasLimit(f) || dropped(f)) continue;
                const Impl::FaceCache& fc = I.faces[f];
                auto fe = L.GetFaceEdges(f);
                const int n = fe.size();
                const int* sig = newSig.data() + I.sigOff(f);
                for (int i = 0; i < n; ++i) {
                    int32_t k = I.faceKey[I.cornerOff[f] + i];
                    if (keyMaker[k] == f) put(keyOut[k], I.keyData[k], keyPos[k]);
                    const int e = fe[i], r = sig[i];
                    if (r > 1) {
                        int32_t side = I.faceEdgeSide[I.cornerOff[f] + i];
                        const int32_t start = side >= 0 ? sideOut[side] : ownerOut[e];
                        if ((side >= 0 ? sideMaker[side] : ownerMaker[e]) == f) {
                            const VertexData* pts = I.points.at(side >= 0 ? I.sidePts[side] : I.ownerPts[e]);
                            const bool self = I.selfEdge[e] != 0;
                            for (int kk = 1; kk < r; ++kk)
                                put(start + kk - 1, pts[kk - 1], edgePos[e] + Impl::foldedPoint(self, r, kk) - 1);
                        }
                    }
                }
                if (I.oneShot) continue;  // interiors and triangles were written in phase A
                const VertexData* interior = I.points.at(I.interiorPts[f]);
                for (int c = 0; c < fc.ni; ++c) put(interiorStart[f] + c, interior[c], interiorPos[f] + c);
                bm.resize(static_cast<size_t>(fc.nb) + fc.ni);
                boundaryMap(f, bm.data());
                for (int c = 0; c < fc.ni; ++c) bm[fc.nb + c] = interiorStart[f] + c;
                const int* facets = I.facetPool.at(I.facetBlocks[f]);
                uint32_t* dst = out.indices.data() + 3 * static_cast<size_t>(out.faceTriStart[f]);
                for (int k = 0; k < 3 * fc.nt; ++k) dst[k] = static_cast<uint32_t>(bm[facets[k]]);
            }
        });
    });
    if (I.oneShot) {  // nothing of the interiors is cached: a later run evaluates them
        for (Impl::FaceCache& fc : I.faces) fc.valid = false;
        I.oneShot = false;
    }
    // The streams keep their capacity from run to run (no fresh pages for a
    // camera move), but not four times what a view needs any more.
    auto trim = [](auto& v) {
        if (v.capacity() > 4 * v.size() + 4096) v.shrink_to_fit();
    };
    trim(out.P); trim(out.N); trim(out.T); trim(out.UV); trim(out.uvScale); trim(out.face); trim(out.param);
    trim(out.posId); trim(out.offset); trim(out.indices);
    lap(st.msWrite);
    lastEvaluated_ = st.pointsEvaluated;
    st.milliseconds = std::chrono::duration<double, std::milli>(lastLap - t0).count();
    if (stats) *stats = st;
    return mesh_;
}

TessMesh tessellate(const Subdivision& sd, const TessRates& rates, const Displacement& disp, const TessOptions& opts,
                    TessStats* stats) {
    Tessellator t(sd, disp);
    t.impl_->oneShot = true;
    t.run(rates, opts, stats);
    return t.takeMesh();
}

int64_t countBoundaryEdges(const TessMesh& m, int64_t* overShared) {
    // Every triangle side as (lo, hi) position ids, bucketed by lo with a
    // counting sort, each bucket's hi values then sorted (a handful: a
    // vertex's valence); a side found once is on the boundary. Linear, with
    // 4 B a side and 8 B a position, where sorting 64-bit keys took 0.5 s
    // of CPU and 92 MB for the 3.8 M triangles of a 0.25 px tessellation.
    int32_t nP = m.numPositions;
    for (int32_t p : m.posId) nP = std::max(nP, p + 1);
    std::vector<uint32_t> start(static_cast<size_t>(nP) + 1, 0);
    auto forEachSide = [&](auto&& visit) {
        for (size_t t = 0; t + 2 < m.indices.size(); t += 3)
            for (int k = 0; k < 3; ++k) {
                const uint32_t a = static_cast<uint32_t>(m.posId[m.indices[t + k]]);
                const uint32_t b = static_cast<uint32_t>(m.posId[m.indices[t + (k + 1) % 3]]);
                if (a != b) visit(std::min(a, b), std::max(a, b));  // (a == b: a degenerate side)
            }
    };
    forEachSide([&](uint32_t lo, uint32_t) { ++start[lo + 1]; });
    for (size_t p = 0; p < static_cast<size_t>(nP); ++p) start[p + 1] += start[p];
    std::vector<uint32_t> hi(start[nP]);
    {
        std::vector<uint32_t> fill(start.begin(), start.end() - 1);
        forEachSide([&](uint32_t lo, uint32_t h) { hi[fill[lo]++] = h; });
    }
    int64_t boundary = 0, over = 0;
    for (size_t p = 0; p < static_cast<size_t>(nP); ++p) {
        uint32_t* b = hi.data() + start[p];
        uint32_t* e = hi.data() + start[p + 1];
        std::sort(b, e);
        for (uint32_t* i = b; i != e;) {
            uint32_t* j = i;
            while (j != e && *j == *i) ++j;
            boundary += j - i == 1;
            over += j - i > 2;
            i = j;
        }
    }
    if (overShared) *overShared = over;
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
    // The UV scale, where the mesh has one (a hand-built mesh may not).
    if (m.uvScale.size() == m.P.size())
        for (const glm::vec2& s : m.uvScale)
            if (!fin(s) || !(s.x > 0 && s.y > 0)) return false;
    for (uint32_t i : m.indices)
        if (i >= m.P.size()) return false;
    return true;
}

std::vector<glm::vec2> uvScalesFromTriangles(const TessMesh& m) {
    size_t nv = m.numVertices();
    std::vector<glm::dvec2> sum(nv, glm::dvec2(0));
    std::vector<double> weight(nv, 0);
    glm::dvec2 total(0);
    double totalW = 0;
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        uint32_t i0 = m.indices[t], i1 = m.indices[t + 1], i2 = m.indices[t + 2];
        glm::dvec3 e1 = m.P[i1] - m.P[i0], e2 = m.P[i2] - m.P[i0];
        glm::dvec2 d1 = glm::dvec2(m.UV[i1] - m.UV[i0]), d2 = glm::dvec2(m.UV[i2] - m.UV[i0]);
        double det = d1.x * d2.y - d2.x * d1.y;
        double area = 0.5 * glm::length(glm::cross(e1, e2));
        if (!(std::abs(det) > 1e-14) || !(area > 0)) continue;
        glm::dvec3 dPds = (e1 * d2.y - e2 * d1.y) / det;
        glm::dvec3 dPdt = (e2 * d1.x - e1 * d2.x) / det;
        glm::dvec2 s(glm::length(dPds), glm::length(dPdt));
        if (!std::isfinite(s.x) || !std::isfinite(s.y)) continue;
        for (uint32_t i : {i0, i1, i2}) {
            sum[i] += area * s;
            weight[i] += area;
        }
        total += area * s;
        totalW += area;
    }
    glm::dvec2 fallback = totalW > 0 ? total / totalW : glm::dvec2(1);
    std::vector<glm::vec2> out(nv);
    for (size_t i = 0; i < nv; ++i) out[i] = glm::vec2(weight[i] > 0 ? sum[i] / weight[i] : fallback);
    return out;
}

}  // namespace subdisp
