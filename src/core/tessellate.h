// Watertight tessellation of the (displaced) limit surface with per-edge
// rates, in the manner of Bfr tutorials 2_1 (per-edge rates) and 2_2 (shared
// edge points):
//
// * rates.edge[e] is the number of segments on base edge e; both faces of an
//   edge use it, so their boundary points coincide.
// * Every corner and edge point is EVALUATED ONCE, by the first face (in face
//   order) that uses it, and the other faces index it. Positions shared by
//   faces are therefore bit-identical and a closed input gives a closed output.
// * UV seams: where the faces of an edge disagree on UVs, each side gets its
//   own output vertices for the edge (its own UV, normal and tangent), but
//   their position is copied from the owner's, so the surface stays closed.
//   With displacement the owner's height is used for the shared position
//   (the "owner face" seam rule). posId[] names the welded position.
// * Output order and values do not depend on the number of threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "core/displace.h"
#include "core/no_init.h"
#include "core/subdivision.h"

namespace subdisp {

struct TessRates {
    std::vector<int32_t> edge;   // per base edge, >= 1
    // Per face, 2 inner rates (u, v). For non-quads only [0] is used.
    // 0 lets Bfr infer the inner rate from the edge rates.
    std::vector<int32_t> inner;
    std::vector<uint8_t> drop;   // per face: 1 = emit nothing (may be empty)
};

// Every edge and inner rate = `rate` (uniform level L is rate 2^L).
TessRates uniformRates(const Subdivision& sd, int rate);

struct TessMesh {
    // Per output vertex. (NoInitVector: the tessellator sizes the streams
    // without zeroing them, then writes every element; otherwise these are
    // std::vectors.)
    NoInitVector<glm::dvec3> P;    // object space (double: far-from-origin meshes)
    NoInitVector<glm::vec3> N;     // unit shading normal
    NoInitVector<glm::vec4> T;     // unit tangent + handedness sign in w
    NoInitVector<glm::vec2> UV;    // texture coordinates (0 without UVs)
    // Object units per unit of s and of t, (|dS/ds|, |dS/dt|) of the
    // tessellated surface, analytic (displace.h; (1, 1) without UVs): what
    // the renderer's parallax turns offsets into UV offsets with.
    NoInitVector<glm::vec2> uvScale;
    NoInitVector<int32_t> face;    // base face the vertex was evaluated in
    NoInitVector<glm::vec2> param; // Bfr (u, v) in that face
    NoInitVector<int32_t> posId;   // welded position id (seam duplicates share it)
    NoInitVector<float> offset;    // displacement s*(h-m) applied (0 undisplaced)
    // Triangles, counter-clockwise seen from outside.
    NoInitVector<uint32_t> indices;
    // Triangles of base face f are [faceTriStart[f], faceTriStart[f+1]);
    // vertices it created are [faceVertStart[f], faceVertStart[f+1]).
    std::vector<uint32_t> faceTriStart, faceVertStart;
    int32_t numPositions = 0;

    size_t numVertices() const { return P.size(); }
    size_t numTriangles() const { return indices.size() / 3; }
    // Bytes of the per-vertex streams above (P through offset), per vertex;
    // the indices are 12 B per triangle besides.
    static constexpr size_t kBytesPerVertex = sizeof(glm::dvec3) + sizeof(glm::vec3) + sizeof(glm::vec4) +
                                              3 * sizeof(glm::vec2) + 2 * sizeof(int32_t) + sizeof(float);
};

struct TessOptions {
    int threads = 0;  // 0 = all hardware threads
    // Evaluate edge and interior points in batches (evalSurfaceBatch);
    // false: one evalSurface call per point, the "before" of the
    // benchmarks. The same mesh either way, its values equal to rounding
    // (the batch kernels evaluate B-spline patches in power form in v, and
    // fuse multiply-adds where the CPU can).
    bool batch = true;
    // A Tessellator that is run again keeps the tessellation patterns it
    // met (Bfr::Tessellation's coordinates and facets, per parameterization
    // and rates), shared by the faces with the same rates, up to
    // patternBudgetBytes (then cleared); false: one per face and run, the
    // "before" of the benchmarks, and what a one-shot tessellate() does.
    // The same mesh either way.
    bool patterns = true;
    size_t patternBudgetBytes = size_t(16) << 20;
    // The most memory a run's output and cache may take (0 = half of this
    // machine's: its physical memory, or its cgroup's limit where that is
    // lower; the measurement and the writers need the rest). Rates
    // that need more throw TessellationTooLarge before anything is placed or
    // allocated, instead of the kernel killing the process part way.
    uint64_t memoryLimitBytes = 0;
    // Bytes the caller keeps per output triangle besides the mesh (the
    // adaptive rule's sample errors), counted against the limit too.
    double callerBytesPerTriangle = 0;
};

struct TessStats {
    int facesTessellated = 0, facesDropped = 0, facesWithoutLimit = 0;
    int facesEvaluated = 0;    // faces whose interior points were (re)evaluated
    int64_t pointsEvaluated = 0;  // surface evaluations done (the rest were cached)
    // Tessellation patterns (TessOptions::patterns) made and kept by this
    // run, and the faces it visited that made their own (a one-shot run,
    // patterns off, or no room in the budget).
    int patternsMade = 0, facesWithOwnPattern = 0;
    double milliseconds = 0;
    // Where run()'s time went (wall clock, milliseconds): change detection
    // and block placement; binding faces (Bfr surfaces, patch points);
    // numbering and sizing the output; evaluating (phases A and B: corners,
    // edges, interiors, a one-shot run's interiors and triangles written);
    // writing the rest of the output (phase D); tear-down is outside run().
    double msPrepare = 0, msBind = 0, msNumber = 0, msEvaluate = 0, msWrite = 0;
};

// Contract: rates.edge.size() == sd.numEdges(), rates.inner.size() is 0 or
// 2 * sd.numFaces(), rates.drop.size() is 0 or sd.numFaces(); rates >= 1.
TessMesh tessellate(const Subdivision& sd, const TessRates& rates, const Displacement& disp,
                    const TessOptions& opts = {}, TessStats* stats = nullptr);

// The same tessellation, incremental: a Tessellator keeps every evaluated
// point (corner points, the points of each edge at its rate, each face's
// interior points and facets at its rates) and each face's Bfr surfaces and
// patch points, so a later run() evaluates only what the new rates change
// -- e.g. the faces whose rates a camera move or a refinement pass altered.
// The output is bit-identical to tessellate() with the same rates (and
// TessOptions::batch: a run with the other one starts afresh).
// Not thread-safe; run() itself uses opts.threads workers.
// Thrown by Tessellator::run() and tessellate() for rates whose mesh cannot
// be indexed (more than kMaxTessVertices vertices or triangles; 32-bit
// indices) -- before anything is placed or allocated for it: a Tessellator
// that threw is as it was before the call.
constexpr int64_t kMaxTessVertices = INT32_MAX;
// what(): "tessellation too large: " + detail + " (lower the rates)".
struct TessellationTooLarge : std::length_error {
    TessellationTooLarge(int64_t vertices, int64_t triangles);
    TessellationTooLarge(std::string detail, int64_t vertices, int64_t triangles, bool memory = false)
        : std::length_error("tessellation too large: " + detail + " (lower the rates)"),
          detail(std::move(detail)),
          vertices(vertices),
          triangles(triangles),
          memory(memory) {}
    std::string detail;                   // "about N vertices and M triangles need X GiB, more than ..."
    int64_t vertices = 0, triangles = 0;  // about what the rates would make
    bool memory = false;                  // over the memory limit (else over 32-bit indices or offsets)
};

class Tessellator {
public:
    Tessellator(const Subdivision& sd, const Displacement& disp);
    ~Tessellator();
    Tessellator(const Tessellator&) = delete;
    Tessellator& operator=(const Tessellator&) = delete;

    const TessMesh& run(const TessRates& rates, const TessOptions& opts = {}, TessStats* stats = nullptr);
    const TessMesh& mesh() const { return mesh_; }
    TessMesh takeMesh() { return std::move(mesh_); }
    // Points evaluated by the last run() (the rest came from the cache).
    int64_t lastEvaluated() const { return lastEvaluated_; }
    // Points the cache's pool holds (live blocks and space abandoned by
    // blocks that grew, which a run compacts once it is more than a third).
    size_t cachedPoints() const;
    // The tessellation patterns kept (TessOptions::patterns) and their size
    // in bytes as the budget counts them.
    size_t cachedPatterns() const;
    size_t cachedPatternBytes() const;
    // Forgets every cached point and facet and frees their memory (the
    // next run evaluates everything). A run that throws anything but
    // TessellationTooLarge does the same, and leaves mesh() empty.
    void clearCache();

private:
    const TessMesh& runOnce(const TessRates& rates, const TessOptions& opts, TessStats* stats);
    friend TessMesh tessellate(const Subdivision&, const TessRates&, const Displacement&, const TessOptions&,
                               TessStats*);
    struct Impl;
    std::unique_ptr<Impl> impl_;
    TessMesh mesh_;
    int64_t lastEvaluated_ = 0;
};

// Undirected edges (on welded positions) used by exactly one triangle; and
// in *overShared those used by more than two (a non-manifold output: a
// non-manifold cage, or triangles emitted twice), which a watertight mesh
// has none of either.
int64_t countBoundaryEdges(const TessMesh& mesh, int64_t* overShared = nullptr);
// Per vertex, |dP/ds| and |dP/dt| estimated from the triangles around it
// (area-weighted; triangles with degenerate UVs are skipped; vertices
// without any valid triangle get the mesh average, or 1): what
// TessMesh::uvScale holds analytically. For meshes without that stream, and
// as the tests' independent estimate of it.
std::vector<glm::vec2> uvScalesFromTriangles(const TessMesh& mesh);
// Triangles with an index out of range, or a non-finite attribute (or a UV
// scale that is not positive).
bool allFinite(const TessMesh& mesh);

// Corners whose two edges are both shared with one other face: an interior
// vertex of valence 2 (OpenSubdiv's catmark_val2_interior has them). The
// two faces meet there at 180 degrees each, and Bfr may cut such a corner
// off with an "ear", the triangle of the corner and its two neighbours on
// the boundary ring. The other face's ear at the same vertex is then the
// same triangle wound the other way: a fin of no volume whose edges have 4
// triangles each. twinEdgeCorners() finds the corners (corner i of a face
// lies between its edges i - 1 and i; of two faces that share all their
// edges, a closed "pillow", only the first face's corners count, so that
// the two end on different diagonals); flipCornerEars() replaces each ear
// and the triangle across its third edge by the two triangles of the
// quad's other diagonal, so the face's triangles keep their count and
// their outline and meet the corner at a point of their own face.
// Both the tessellator and the error measurement apply it to Bfr's facets,
// so triangle t of a face is the same triangle in both.
// corners[i] = 1 for each such corner i of the face (n = its size), else
// 0; returns whether there is any.
bool twinEdgeCorners(const Far::TopologyLevel& L, int face, uint8_t* corners);
// facets: Bfr's, 3 per triangle (a ring point as its ring index, an
// interior point as ring size + its index); rates: the face's n edge rates
// (Bfr's layout); corners[i] != 0: flip at corner i. Returns the number of
// ears flipped. A corner is left as it is where it has no ear, where the
// far point of the ear's neighbour lies on one of the corner's two edges
// (the new triangles would be flat in the parameter plane), or where either
// triangle was made by an earlier flip of the same face (a face whose
// corners all flip would otherwise turn its diagonal back and forth).
int flipCornerEars(int* facets, int nt, const int* rates, int n, const uint8_t* corners);

}  // namespace subdisp
