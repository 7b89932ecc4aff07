#include "lod_worker.h"

#include <chrono>
#include <exception>

#include "render/debug_values.h"
#include "render/gpu_mesh.h"

namespace subdisp::view {

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// The per-triangle values every heatmap/tint needs, from per-patch data.
void fillTriangleValues(const Subdivision& sd, int maxRate, SurfaceBuild& b) {
    TriangleValues tv = rateValues(sd, b.rates, b.mesh, maxRate);
    b.rateTri = std::move(tv.values);
    b.rateMax = tv.max;
    b.errorTri = perTriangle(b.mesh, b.faceErrorPx);
    std::vector<float> culled(b.faceCulled.begin(), b.faceCulled.end());
    b.culledTri = perTriangle(b.mesh, culled);
}
}  // namespace

SurfaceBuild buildSurface(const Subdivision& sd, const Displacement& disp, const Camera& cam, const LodOptions& lod,
                          bool displaced) {
    auto t0 = Clock::now();
    AdaptiveResult r = tessellateAdaptive(sd, displaced ? disp : Displacement{}, cam, lod);
    SurfaceBuild b;
    b.displaced = displaced;
    b.mesh = std::move(r.mesh);
    b.rates = std::move(r.rates);
    b.lod = r.lod;
    b.error = r.error;
    b.measured = lod.measure;
    b.faceErrorPx = std::move(r.faceErrorPx);
    b.faceCulled = std::move(r.faceCulled);
    fillTriangleValues(sd, lod.maxRate, b);
    b.packed = packVertices(b.mesh, lod.threads);
    b.ms = msSince(t0);
    return b;
}

SurfaceBuild buildFromRates(Tessellator& base, const Subdivision& sd, const TessRates& rates, const LodOptions& lod) {
    auto t0 = Clock::now();
    SurfaceBuild b;
    b.displaced = false;
    b.rates = rates;
    TessOptions to;
    to.threads = lod.threads;
    TessStats st;
    b.mesh = base.run(rates, to, &st);  // a copy: the Tessellator keeps its own for the next run
    b.lod.tessellateMs = st.milliseconds;
    b.incremental = true;
    b.pointsEvaluated = st.pointsEvaluated;
    b.faceErrorPx.assign(sd.numFaces(), 0.0f);
    b.faceCulled.assign(sd.numFaces(), 0);
    fillTriangleValues(sd, lod.maxRate, b);
    b.packed = packVertices(b.mesh, lod.threads);
    b.ms = msSince(t0);
    return b;
}

LodWorker::LodWorker(std::shared_ptr<const PreparedScene> scene) : scene_(std::move(scene)) {
    thread_ = std::thread([this] { loop(); });
}

LodWorker::~LodWorker() {
    {
        std::lock_guard<std::mutex> lock(m_);
        stop_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
}

uint64_t LodWorker::submit(LodRequest r) {
    std::lock_guard<std::mutex> lock(m_);
    if (pending_ && pending_->load && !r.load) r.load = std::move(pending_->load);
    pending_ = std::move(r);
    pendingId_ = ++submitted_;
    cv_.notify_all();
    return pendingId_;
}

std::unique_ptr<LodResult> LodWorker::take() {
    std::lock_guard<std::mutex> lock(m_);
    return std::move(ready_);
}

bool LodWorker::busy() const {
    std::lock_guard<std::mutex> lock(m_);
    return pending_.has_value() || running_;
}

bool LodWorker::waitIdle(double timeoutMs) {
    std::unique_lock<std::mutex> lock(m_);
    return cv_.wait_for(lock, std::chrono::duration<double, std::milli>(timeoutMs),
                        [&] { return !pending_ && !running_; });
}

uint64_t LodWorker::lastSubmitted() const {
    std::lock_guard<std::mutex> lock(m_);
    return submitted_;
}

uint64_t LodWorker::lastFinished() const {
    std::lock_guard<std::mutex> lock(m_);
    return finished_;
}

void LodWorker::loop() {
    for (;;) {
        LodRequest req;
        uint64_t id = 0;
        {
            std::unique_lock<std::mutex> lock(m_);
            cv_.wait(lock, [&] { return stop_ || pending_.has_value(); });
            if (stop_) return;
            req = std::move(*pending_);
            pending_.reset();
            id = pendingId_;
            running_ = true;
        }
        std::unique_ptr<LodResult> res;
        try {
            res = compute(std::move(req), id);
        } catch (const std::exception& e) {
            // Out of memory on an extreme tolerance/rate, say: report, keep running.
            res = std::make_unique<LodResult>();
            res->id = id;
            res->scene = scene_;
            res->errors.push_back(std::string("tessellation failed: ") + e.what());
        }
        {
            std::lock_guard<std::mutex> lock(m_);
            if (ready_) res->errors.insert(res->errors.begin(), ready_->errors.begin(), ready_->errors.end());
            ready_ = std::move(res);
            running_ = false;
            finished_ = id;
        }
        cv_.notify_all();
    }
}

std::unique_ptr<LodResult> LodWorker::compute(LodRequest req, uint64_t id) {
    auto t0 = Clock::now();
    auto res = std::make_unique<LodResult>();
    res->id = id;
    if (req.load) {
        auto ps = prepareScene(*req.load);
        if (!ps) {
            res->errors.push_back(ps.error().message);
            res->scene = scene_;
            req.load.reset();
            res->request = std::move(req);
            return res;
        }
        scene_ = std::make_shared<const PreparedScene>(std::move(ps.value()));
        baseTess_.reset();
        baseTessFor_ = nullptr;
        res->sceneChanged = true;
        req.load.reset();
    }
    res->scene = scene_;
    res->request = req;
    const PreparedScene& ps = *scene_;
    int level = req.lod.patchLevel >= 0 ? req.lod.patchLevel : autoPatchLevel(*ps.subdivision);
    auto patches = ps.patches(level);
    if (!patches) {
        res->errors.push_back(patches.error().message);
        return res;
    }
    const Subdivision& sd = *patches.value();
    res->patchLevel = level;
    res->patches = sd.numFaces();
    res->cage = &sd;
    Displacement disp;
    disp.map = ps.height.get();
    disp.scale = req.heightScale;
    disp.midlevel = req.midlevel;
    const bool displaces = disp.active();
    const bool wantUndisplaced = req.undisplaced && displaces;
    const bool needDisplacedRates = wantUndisplaced && req.baseRates == BaseRates::SameAsDisplaced;
    if (req.displaced || !wantUndisplaced || needDisplacedRates)
        res->displaced = buildSurface(sd, disp, req.camera, req.lod, displaces);
    if (wantUndisplaced) {
        if (req.baseRates == BaseRates::SameAsDisplaced) {
            if (!baseTess_ || baseTessFor_ != &sd) {
                baseTess_ = std::make_unique<Tessellator>(sd, Displacement{});
                baseTessFor_ = &sd;
            }
            res->undisplaced = buildFromRates(*baseTess_, sd, res->displaced->rates, req.lod);
        } else {
            res->undisplaced = buildSurface(sd, disp, req.camera, req.lod, false);
        }
    }
    if (req.edgeSegments > 0)
        for (auto* b : {&res->displaced, &res->undisplaced})
            if (*b)
                (*b)->edgeLines = edgeRateLines(sd, (*b)->rates, (*b)->displaced ? disp : Displacement{},
                                                req.edgeSegments, req.lod.maxRate);
    res->totalMs = msSince(t0);
    return res;
}

}  // namespace subdisp::view
