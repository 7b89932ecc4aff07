// Re-tessellation off the render thread: one worker thread takes LOD
// requests (dicing camera, tolerance, displacement, which surfaces) and
// produces finished, GPU-ready CPU results; the render thread keeps drawing
// the previous result meanwhile and swaps when a new one is ready.
//
// Queueing: one pending slot and one ready slot ("latest wins" double
// buffering). A request submitted while another is pending replaces it (a
// camera that moved on does not need the old view); a pending scene load is
// carried into the replacing request so it is never lost. A result not yet
// taken is replaced by a newer one, which inherits its error messages.
//
// Incremental work: tessellateAdaptive keeps one Tessellator across its
// refinement passes (only faces whose rates a pass changed are evaluated
// again). The worker also keeps a persistent Tessellator of the UNDISPLACED
// surface for BaseRates::SameAsDisplaced, so across camera moves only the
// faces whose rates changed are evaluated for it.
//
// Threading contract: the worker owns the current PreparedScene and is the
// only thread that calls PreparedScene::patches() (it builds refined cages
// lazily). Other threads may read a scene they got from a result (scene,
// bounds, height map) and the result's cage (a Subdivision that is never
// changed once built), nothing else. No GL here.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/gpu_vertex.h"
#include "core/lod.h"
#include "core/pipeline.h"
#include "core/scene.h"
#include "core/tessellate.h"
#include "overlay_geometry.h"

namespace subdisp::view {

// The undisplaced tessellation (parallax / normal-map / flat modes): its own
// adaptive rates for the undisplaced surface (as `subdisp render`), or the
// displaced surface's rates (the same triangles as the displaced side, so a
// comparison differs only in shading; built by the persistent Tessellator).
enum class BaseRates { Adaptive, SameAsDisplaced };

struct LodRequest {
    Camera camera;                         // dicing camera: its pixel grid is the tolerance's
    LodOptions lod;
    double heightScale = 0, midlevel = 0;  // applied to the scene's height map
    bool displaced = true;                 // build the displaced surface
    bool undisplaced = false;              // build the undisplaced surface (when the scene displaces)
    BaseRates baseRates = BaseRates::Adaptive;
    int edgeSegments = 6;                  // edge-rate curve pieces per edge (0 = no curves)
    std::optional<Scene> load;             // prepare this scene first; it replaces the current one on success
};

struct SurfaceBuild {
    bool displaced = true;
    TessMesh mesh;
    PackedVertices packed;                 // mesh's vertices as the GPU takes them (freed once uploaded)
    TessRates rates;
    LodStats lod;
    ErrorStats error;
    bool measured = false;                 // error stats from the full measurement (LodOptions::measure)
    std::vector<float> faceErrorPx;        // per patch
    std::vector<uint8_t> faceCulled;       // per patch: 0 visible, 1 frustum, 2 back-facing
    // Per triangle: log2 of the face's rate (range [0, rateMax]), the face's
    // measured error in px, the face's culled state (0/1/2).
    std::vector<float> rateTri, errorTri, culledTri;
    float rateMax = 1;
    LineSet edgeLines;                     // the patches' base edges on this surface, coloured by edge rate
    double ms = 0;                         // wall time of this build
    bool incremental = false;              // from the persistent Tessellator
    int64_t pointsEvaluated = -1;          // incremental builds: points evaluated (the rest were cached)
};

struct LodResult {
    uint64_t id = 0;
    LodRequest request;                    // as submitted (load emptied)
    std::shared_ptr<const PreparedScene> scene;  // the scene used (the new one after a load)
    bool sceneChanged = false;             // request.load succeeded (compare `scene` to notice a load
                                           // made by an earlier request whose result was replaced)
    int patchLevel = 0, patches = 0;       // of the tessellated cage
    // That cage (owned by `scene`, which keeps it alive and never changes
    // it): what the GPU backend builds its patch table from. Read-only.
    const Subdivision* cage = nullptr;
    // displaced: the displaced surface, or the only one when the scene does
    // not displace (then it serves the undisplaced modes too and
    // `undisplaced` stays empty).
    std::optional<SurfaceBuild> displaced, undisplaced;
    double totalMs = 0;
    // One-line failures: this request's (a load that failed: the scene
    // stays; a cage that failed: no builds) and those of earlier results
    // that were replaced before anyone took them, oldest first.
    std::vector<std::string> errors;
    bool ok() const { return displaced.has_value(); }
};

class LodWorker {
public:
    explicit LodWorker(std::shared_ptr<const PreparedScene> scene);
    ~LodWorker();  // stops after the running request and joins
    LodWorker(const LodWorker&) = delete;
    LodWorker& operator=(const LodWorker&) = delete;

    // Queues r (replacing a pending request) and returns its id (1, 2, ...).
    uint64_t submit(LodRequest r);
    // The newest finished result not taken yet, or null.
    std::unique_ptr<LodResult> take();
    // A request pending or running.
    bool busy() const;
    // Blocks until nothing is pending or running; false on timeout.
    bool waitIdle(double timeoutMs);
    uint64_t lastSubmitted() const;
    uint64_t lastFinished() const;

private:
    void loop();
    std::unique_ptr<LodResult> compute(LodRequest req, uint64_t id);

    mutable std::mutex m_;
    std::condition_variable cv_;
    std::optional<LodRequest> pending_;
    uint64_t pendingId_ = 0, submitted_ = 0, finished_ = 0;
    bool running_ = false, stop_ = false;
    std::unique_ptr<LodResult> ready_;

    // Worker-thread state.
    std::shared_ptr<const PreparedScene> scene_;
    std::unique_ptr<Tessellator> baseTess_;
    const Subdivision* baseTessFor_ = nullptr;

    std::thread thread_;  // last: starts after everything above exists
};

// One surface of a request, synchronously (what the worker runs; tests and
// benchmarks call it directly): the adaptive tessellation of the displaced
// (displaced = true) or undisplaced surface; buildFromRates: the undisplaced
// surface at given rates through a persistent Tessellator `base` (no LOD
// selection, no measurement: faceErrorPx and faceCulled are zero).
SurfaceBuild buildSurface(const Subdivision& sd, const Displacement& disp, const Camera& cam, const LodOptions& lod,
                          bool displaced);
SurfaceBuild buildFromRates(Tessellator& base, const Subdivision& sd, const TessRates& rates, const LodOptions& lod);

}  // namespace subdisp::view
