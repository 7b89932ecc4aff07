// subdisp tessellate: control mesh (+ height map, camera) -> watertight
// (displaced) tessellation, uniform or adaptive, with statistics.
#include <chrono>
#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/accuracy.h"
#include "core/io_write.h"
#include "core/lod.h"
#include "core/pipeline.h"
#include "options.h"

namespace subdisp::cli {

namespace {
struct TessellateArgs {
    SceneArgs scene;
    CameraArgs camera;
    LodArgs lod;
    std::string out, stats;
    int uniform = -1;
};

nlohmann::json vec3(const glm::dvec3& v) { return {v.x, v.y, v.z}; }
}  // namespace

Runner addTessellate(CLI::App& app) {
    auto a = std::make_shared<TessellateArgs>();
    app.description(
        "Tessellate a control mesh: adaptive by screen-space error (default) or uniform, displaced by a height map.\n"
        "Without --height the limit surface itself is tessellated. Without camera flags a camera frames the\n"
        "model's bounding box from the front (+Z) with a 10% margin.");
    addSceneOptions(app, a->scene);
    addCameraOptions(app, a->camera);
    addLodOptions(app, a->lod);
    app.get_option("--tolerance")
        ->description("Maximum screen-space error in pixels between the triangles and the exact displaced surface "
                      "(default 1); with --uniform, the threshold of the measured triangles_over_tolerance");
    app.add_option("--uniform", a->uniform,
                   "Uniform tessellation instead of adaptive: every edge and inner rate is 2^L")
        ->check(CLI::Range(0, 10));
    app.add_option("--out", a->out, "Write the tessellation (.ply binary little-endian, or .obj)")->check(nonEmpty());
    app.add_option("--stats", a->stats, "Write statistics as JSON")->check(nonEmpty());
    return [a, &app]() -> int {
        if (a->uniform >= 0)
            for (const char* flag : {"--max-rate", "--cull", "--patch-level", "--silhouette-factor"})
                if (app.count(flag)) warn(std::string(flag) + " applies to the adaptive rule: ignored with --uniform");
        auto scene = buildScene(a->scene, a->camera);
        if (!scene) return fail(scene.error().message);
        if (Status s = checkOutputs({{"--out", a->out}, {"--stats", a->stats}}, sceneInputs(scene.value())); !s)
            return fail(s.error().message);
        if (!a->out.empty())
            if (Status s = checkMeshFormat(a->out); !s) return fail(s.error().message);
        auto ps = prepareScene(scene.value());
        if (!ps) return fail(ps.error().message);
        for (const auto& w : ps->warnings) warn(w);
        auto cam = sceneCamera(ps.value());
        if (!cam) return fail(cam.error().message);
        const Displacement disp = ps->displacement();
        LodOptions lo = lodOptions(a->lod, ps->scene);
        bool uniform = a->uniform >= 0;
        // Uniform rates apply to the control faces; the adaptive rule works on
        // patches of a refined cage (same surface, finer rate granularity).
        int level = uniform ? 0 : (lo.patchLevel >= 0 ? lo.patchLevel : autoPatchLevel(*ps->subdivision));
        auto patches = ps->patches(level);
        if (!patches) return fail(patches.error().message);
        const Subdivision& sd = *patches.value();

        AdaptiveResult res;
        auto t0 = std::chrono::steady_clock::now();
        if (uniform) {
            res.rates = uniformRates(sd, 1 << a->uniform);
            TessOptions to;
            to.threads = lo.threads;
            to.memoryLimitBytes = lo.memoryLimitBytes;
            if (lo.measure) to.callerBytesPerTriangle = measureBytesPerTriangle();
            TessStats ts;
            res.mesh = tessellate(sd, res.rates, disp, to, &ts);
            res.lod.tessellateMs = ts.milliseconds;
            res.lod.facesVisible = ts.facesTessellated;
            if (lo.measure) {
                auto tm = std::chrono::steady_clock::now();
                MeasureOptions mo;
                mo.threads = lo.threads;
                mo.tolerancePx = lo.tolerancePx;
                res.error = measureError(sd, disp, cam.value(), res.mesh, res.rates, mo, &res.faceErrorPx);
                res.lod.measureMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tm).count();
                if (std::string w = nothingMeasuredWarning(res.error, res.mesh); !w.empty()) warn(w);
            }
        } else {
            res = tessellateAdaptive(sd, disp, cam.value(), lo);
            warnLodResult(res, lo.tolerancePx);
        }
        double totalMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        const TessMesh& tm = res.mesh;
        int64_t overShared = 0;
        int64_t boundary = countBoundaryEdges(tm, &overShared);
        // Watertight: no crack (no edge of one triangle). Edges of more than
        // two triangles are counted apart: a non-manifold cage makes them
        // (and a valence-2 corner's doubled ear did: docs/hard_cases.md).
        // An empty mesh (every face culled or dropped) is not called
        // watertight: it has no surface to be closed.
        const bool watertight = boundary == 0 && tm.numTriangles() > 0;
        bool finite = allFinite(tm);
        if (!finite) return fail(ps->scene.mesh + ": tessellation produced non-finite values or a non-positive UV scale (please report this input)");
        if (!a->out.empty()) {
            Status s = writeMesh(tm, a->out, &sd);
            if (!s) return fail(s.error().message);
        }
        const Camera& c = cam.value();
        nlohmann::json j;
        j["mesh"] = ps->scene.mesh;
        j["scheme"] = schemeName(sd.mesh().scheme);
        j["mode"] = uniform ? "uniform" : "adaptive";
        if (uniform) j["uniform_level"] = a->uniform;
        j["base_faces"] = sd.numBaseFaces();
        j["patch_level"] = sd.patchLevel();
        j["patches"] = sd.numFaces();
        j["vertices"] = tm.numVertices();
        j["positions"] = tm.numPositions;
        j["triangles"] = tm.numTriangles();
        j["boundary_edges"] = boundary;
        j["non_manifold_edges"] = overShared;  // output edges of more than 2 triangles
        j["watertight"] = watertight;
        j["finite"] = finite;
        j["tessellate_ms"] = res.lod.tessellateMs;
        j["rate_ms"] = res.lod.rateMs;
        j["measure_ms"] = res.lod.measureMs;
        j["total_ms"] = totalMs;
        j["threads"] = lo.threads;
        j["tolerance_px"] = lo.tolerancePx;
        if (!uniform) {  // the adaptive rule's settings; --uniform ignores them
            j["max_rate"] = lo.maxRate;
            j["cull"] = cullModeName(lo.cull);
        }
        j["faces_visible"] = res.lod.facesVisible;
        j["faces_culled"] = res.lod.facesCulledFrustum + res.lod.facesCulledBackfacing;
        j["faces_culled_frustum"] = res.lod.facesCulledFrustum;
        j["faces_culled_backfacing"] = res.lod.facesCulledBackfacing;
        j["faces_at_max_rate"] = res.lod.facesAtMaxRate;
        if (!uniform && lo.measure) {
            j["faces_not_converging"] = res.lod.facesNotConverging;
            j["faces_over_at_pass_limit"] = res.lod.facesOverAtPassLimit;
        }
        j["refine_iterations"] = res.lod.iterations;
        if (!uniform) {
            j["memory_limited"] = res.lod.memoryLimited;
            j["index_limited"] = res.lod.indexLimited;
        }
        j["measured"] = lo.measure;
        if (lo.measure) {
            j["max_error_px"] = res.error.maxPx;
            j["mean_error_px"] = res.error.meanPx;
            j["p99_error_px"] = res.error.p99Px;
            j["seam_max_error_px"] = res.error.seamMaxPx;
            j["silhouette_max_error_px"] = res.error.silhouetteMaxPx;
            j["error_samples"] = res.error.samples;
            j["triangles_over_tolerance"] = res.error.trianglesOverTolerance;
        }
        int maxEdge = 0;
        for (int r : res.rates.edge) maxEdge = std::max(maxEdge, r);
        j["max_edge_rate"] = maxEdge;
        j["camera"] = {{"eye", vec3(c.eye)}, {"target", vec3(c.target)}, {"up", vec3(c.up)}, {"fov", c.fovyDeg},
                       {"size", {c.width, c.height}}};
        if (disp.active())
            j["displacement"] = {{"height", ps->scene.height.map}, {"scale", disp.scale}, {"midlevel", disp.midlevel},
                                 {"min_offset", disp.minOffset()}, {"max_offset", disp.maxOffset()}};
        const Subdivision& base = *ps->subdivision;
        const TopologySummary& S = base.summary();
        j["control"] = {{"vertices", base.numVertices()}, {"edges", base.numEdges()},
                        {"boundary_edges", S.boundaryEdges}, {"non_manifold_edges", S.nonManifoldEdges},
                        {"non_manifold_vertices", S.nonManifoldVertices}, {"holes", S.holes},
                        {"faces_without_limit", S.facesWithoutLimit}, {"uv_seam_edges", S.uvSeamEdges},
                        {"max_valence", S.maxValence}};
        if (!a->stats.empty()) {
            if (Status s = writeFile(a->stats, j.dump(2) + "\n"); !s) return fail(s.error().message);
        }
        std::printf("%s: %s, %zu vertices, %zu triangles, %lld boundary edges (%s)", ps->scene.mesh.c_str(),
                    uniform ? ("uniform L" + std::to_string(a->uniform)).c_str() : "adaptive", tm.numVertices(),
                    tm.numTriangles(), static_cast<long long>(boundary),
                    tm.numTriangles() == 0 ? "empty" : watertight ? "watertight" : "open");
        if (overShared) std::printf(", %lld edges of more than 2 triangles", static_cast<long long>(overShared));
        if (lo.measure)
            std::printf(", max error %.3f px (mean %.3f, p99 %.3f, seams %.3f)", res.error.maxPx, res.error.meanPx,
                        res.error.p99Px, res.error.seamMaxPx);
        std::printf(", %d faces culled, %d at max rate, %.1f ms\n",
                    res.lod.facesCulledFrustum + res.lod.facesCulledBackfacing, res.lod.facesAtMaxRate, totalMs);
        return 0;
    };
}

}  // namespace subdisp::cli
