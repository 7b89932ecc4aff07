// Measured screen-space error of a tessellation, independent of the rule
// that chose its rates.
//
// For every triangle of base face f, points are sampled on a barycentric
// grid of n subdivisions per side, n = clamp(ceil(2 * texels spanned by the
// triangle's longest UV edge), 4, 16) -- at least 4x denser than the
// triangle and at least two samples per height-map texel where that fits.
// At each sample the exact displaced surface S (displace.h, full-resolution
// bilinear height) and the triangle's linear interpolant L are projected;
// the error is |px(S) - px(L)| in pixels. Samples whose S does not land in
// the image (or lies behind the eye) do not count. The correspondence
// between triangle points and surface points is linear in the face's
// ParamSpace (param_space.h).
//
// UV seams: a triangle with a vertex on a UV seam across which the height
// jumps (a position shared by output vertices whose UVs give heights that
// differ by more than 1e-4 of the map's range) is a seam triangle; its error
// is reported separately (seamMaxPx), because with the owner-face rule the
// shared position carries the other side's height. Seams where the texture
// wraps continuously (e.g. a tiling map over a torus) are ordinary.
#pragma once

#include <cstdint>
#include <vector>

#include "core/camera.h"
#include "core/displace.h"
#include "core/lod.h"
#include "core/subdivision.h"
#include "core/tessellate.h"

namespace subdisp {

struct FaceError {
    float maxPx = 0;        // non-seam triangles of the face
    float interiorPx = 0;   // non-seam triangles with no vertex on the face boundary
    float seamPx = 0;       // seam triangles
    float silhouettePx = 0; // non-seam triangles on the contour (the undisplaced surface changes facing inside)
    double sumPx = 0;       // over counted non-seam samples
    int64_t samples = 0;
    int64_t trianglesOver = 0;  // non-seam triangles whose error exceeds `tolerance`
};

struct MeasureOptions {
    int threads = 0;
    int minSubdiv = 4, maxSubdiv = 16;
    double tolerancePx = 1.0;   // for trianglesOver / edge flags
    // Contour triangles' errors enter the per-edge maxima multiplied by this
    // (the LOD rule's silhouette tolerance); 1 = plain errors.
    double contourWeight = 1.0;
    // Evaluate and measure the samples 64 at a time (evalSurfacePositionBatch
    // and a vectorised error kernel); false: one evalSurfacePosition call and
    // one projection each (the same errors to rounding; the "before" of the
    // benchmarks and the tests' reference).
    bool batch = true;
};

// Bytes a measurement keeps per triangle at least: the error of each sample
// of a subdivision-minSubdiv triangle (4 B; for the p99), and a seam flag
// per vertex. For memory budgets (TessOptions::callerBytesPerTriangle).
inline double measureBytesPerTriangle(const MeasureOptions& mo = {}) {
    const int m = mo.minSubdiv;
    return 4.0 * (m + 1) * (m + 2) / 2 + 1;
}

// Per-vertex flag: the vertex shares its position with a vertex whose UV
// gives a different height (a discontinuous seam; see above). Without
// displacement no vertex is flagged.
std::vector<uint8_t> seamVertices(const TessMesh& mesh, const Displacement& disp);

// Measures the faces listed (all faces with triangles when `faces` is null).
// faceOut[f] and, for each face edge k, edgeOut[edgeOffset[f] + k] (max
// error of non-seam triangles touching that edge) are written for measured
// faces only; so is (*faceSamples)[f], the non-seam sample errors of face f,
// when faceSamples is given (sized to the face count by the call).
void measureFaces(const Subdivision& sd, const Displacement& disp, const Camera& cam, const TessMesh& mesh,
                  const TessRates& rates, const std::vector<uint8_t>& seam, const MeasureOptions& opts,
                  const std::vector<int>* faces, std::vector<FaceError>& faceOut,
                  const std::vector<uint32_t>& edgeOffset, std::vector<float>& edgeOut,
                  std::vector<std::vector<float>>* faceSamples);

// Offsets of each face's edge list in the flat per-face-edge arrays.
std::vector<uint32_t> faceEdgeOffsets(const Subdivision& sd);

// Aggregates per-face results (faces with faceMask[f] == 0 are skipped;
// an empty mask keeps all). The p99 comes from faceSamples when given.
ErrorStats summarize(const std::vector<FaceError>& faces, const std::vector<uint8_t>& faceMask,
                     const std::vector<std::vector<float>>* faceSamples);

// Whole-mesh convenience: measure everything, summarize (the faces with a
// non-zero faceMask entry where one is given, as the adaptive rule sums its
// visible faces).
ErrorStats measureError(const Subdivision& sd, const Displacement& disp, const Camera& cam, const TessMesh& mesh,
                        const TessRates& rates, const MeasureOptions& opts = {},
                        std::vector<float>* faceMaxPx = nullptr, const std::vector<uint8_t>& faceMask = {});

// Any triangle mesh whose triangles each lie in one base face: the
// triangle's corners are at cornerParam[3t..3t+2] of face triFace[t] of `sd`
// (evaluated in that face's ParamSpace). Same sampling and projection as
// above; triangles with triSeam[t] != 0 (may be empty) count as seam triangles.
ErrorStats measureTriangles(const Subdivision& sd, const Displacement& disp, const Camera& cam,
                            const std::vector<glm::dvec3>& P, const std::vector<uint32_t>& indices,
                            const std::vector<int32_t>& triFace, const std::vector<glm::dvec2>& cornerParam,
                            const std::vector<uint8_t>& triSeam, const MeasureOptions& opts = {});

}  // namespace subdisp
