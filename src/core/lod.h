// Level of detail: tessellation rates from a camera and a screen-space
// tolerance, and the adaptive tessellation they give.
//
// Contract: the tolerance is the maximum screen-space distance, in pixels,
// between the tessellated triangles and the exact displaced limit surface
// (displace.h), measured parametrically: for a point (u,v) inside a
// triangle, |proj(S(u,v)) - proj(linear interpolant of the triangle's
// vertices at (u,v))|. Only points that land in the image count. See lod.cpp
// for the estimator and the refinement loop; accuracy.h for the measurement.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/displace.h"
#include "core/subdivision.h"
#include "core/tessellate.h"

namespace subdisp {

enum class CullMode {
    None,    // every face is tessellated for the tolerance
    Reduce,  // off-screen / back-facing faces get rate 1 (default)
    Drop     // off-screen / back-facing faces emit nothing
};
const char* cullModeName(CullMode m);

struct LodOptions {
    double tolerancePx = 1.0;
    int maxRate = 64;         // cap per edge/inner rate; faces that need more are counted
    CullMode cull = CullMode::Reduce;
    int threads = 0;          // 0 = all cores
    int maxIterations = 8;    // cap on the raise passes of each loop (estimate, verify); lod.cpp
    bool measure = true;      // verify with the independent measurement (and report it)
    int patchLevel = -1;      // cage refinement for per-patch rates; -1 = autoPatchLevel()
    // Contour triangles (where the undisplaced surface changes facing) must meet
    // tolerancePx * silhouetteFactor: there an error moves coverage, not
    // just shading. 1 = no special treatment.
    double silhouetteFactor = 0.5;
    // The most memory the rule may use for its meshes, cache and sample
    // errors (0 = half of this machine's; TessOptions::memoryLimitBytes). A
    // raise pass whose rates would need more is undone and the refinement
    // stops there (LodStats::memoryLimited), short of the tolerance rather
    // than killed by the kernel part way.
    uint64_t memoryLimitBytes = 0;
};

struct ErrorStats {
    double maxPx = 0, meanPx = 0, p99Px = 0;  // away from UV seams, in the image
    double seamMaxPx = 0;                     // triangles touching a UV seam
    double silhouetteMaxPx = 0;               // contour triangles (also in maxPx)
    int64_t samples = 0;                      // surface points that counted
    int64_t trianglesOverTolerance = 0;
};

struct LodStats {
    int facesVisible = 0;
    int facesCulledFrustum = 0, facesCulledBackfacing = 0;
    int facesAtMaxRate = 0;   // where the tolerance cannot be promised
    // Of the other faces over the tolerance at the end (verified runs):
    // those whose error stopped falling as their rates rose (the exact
    // surface tears there: an infinitely sharp crease under displacement),
    // and those still over when the verify passes ran out.
    int facesNotConverging = 0, facesOverAtPassLimit = 0;
    int iterations = 0;       // refinement passes that raised rates
    // The refinement stopped because its next rates would not fit in
    // LodOptions::memoryLimitBytes (memoryLimited), or in the mesh's 32-bit
    // indices or the cache's offsets (indexLimited); memoryMessage says
    // what they needed.
    bool memoryLimited = false, indexLimited = false;
    std::string memoryMessage;
    bool limited() const { return memoryLimited || indexLimited; }
    double rateMs = 0, tessellateMs = 0, measureMs = 0;
};

struct AdaptiveResult {
    TessRates rates;
    TessMesh mesh;
    LodStats lod;
    ErrorStats error;
    std::vector<float> faceErrorPx;    // per base face, measured max (0 if culled)
    std::vector<uint8_t> faceCulled;   // per base face: 0 visible, 1 frustum, 2 back-facing
};

AdaptiveResult tessellateAdaptive(const Subdivision& sd, const Displacement& disp, const Camera& cam,
                                  const LodOptions& opts);

// One line for a result whose refinement a limit stopped (LodStats::
// memoryLimited or indexLimited: "refinement stopped at N vertices, short of
// the 1 px tolerance: ..."), empty otherwise.
std::string memoryLimitWarning(const AdaptiveResult& r, double tolerancePx);

// One line where the camera sees none of the surface (every face off screen
// or facing away): its errors are then 0 px over nothing, which reads as a
// perfect result. Empty otherwise.
std::string nothingInViewWarning(const AdaptiveResult& r);
// The same for a measured tessellation that no rule culled (uniform): no
// sample of it landed in the image. Empty otherwise.
std::string nothingMeasuredWarning(const ErrorStats& e, const TessMesh& m);

// One line for a verified result whose measured error exceeds the tolerance
// with no memory limit to explain it, saying which faces and why (the max
// rate, no convergence, the pass limit); empty otherwise.
std::string toleranceWarning(const AdaptiveResult& r, double tolerancePx);

}  // namespace subdisp
