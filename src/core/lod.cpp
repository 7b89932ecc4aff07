// PLACEHOLDER rule (replaced by the error-driven estimator in the adaptive
// tessellation work): rate = projected control-edge length / (4 * tolerance).
#include "core/lod.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <glm/geometric.hpp>

namespace subdisp {

const char* cullModeName(CullMode m) {
    switch (m) {
        case CullMode::None: return "none";
        case CullMode::Reduce: return "reduce";
        case CullMode::Drop: return "drop";
    }
    return "?";
}

AdaptiveResult tessellateAdaptive(const Subdivision& sd, const Displacement& disp, const Camera& cam,
                                  const LodOptions& opts) {
    AdaptiveResult r;
    auto t0 = std::chrono::steady_clock::now();
    const Far::TopologyLevel& L = sd.base();
    Projector proj(cam);
    r.rates.edge.assign(sd.numEdges(), 1);
    for (int e = 0; e < sd.numEdges(); ++e) {
        auto ev = L.GetEdgeVertices(e);
        glm::dvec2 a, b;
        const auto& P = sd.mesh().positions;
        if (!proj.project(P[ev[0]], a) || !proj.project(P[ev[1]], b)) { r.rates.edge[e] = 1; continue; }
        double len = glm::length(a - b);
        r.rates.edge[e] = std::clamp(static_cast<int>(std::ceil(len / (4.0 * opts.tolerancePx))), 1, opts.maxRate);
    }
    r.faceErrorPx.assign(sd.numFaces(), 0.f);
    r.faceCulled.assign(sd.numFaces(), 0);
    r.lod.rateMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    TessOptions to;
    to.threads = opts.threads;
    TessStats ts;
    r.mesh = tessellate(sd, r.rates, disp, to, &ts);
    r.lod.tessellateMs = ts.milliseconds;
    r.lod.facesVisible = ts.facesTessellated;
    return r;
}

}  // namespace subdisp
