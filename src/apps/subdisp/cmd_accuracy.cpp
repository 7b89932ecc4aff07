// subdisp accuracy: error against vertices against time, for subdisp's
// adaptive rule, uniform Bfr rates, edge-length dicing (Cycles/Arnold style)
// and OpenSubdiv's classic Far uniform refinement + limit, on a suite of
// scenes x views. Writes results.csv / results.json (+ plots via
// scripts/plot_accuracy.py when asked).
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <span>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/accuracy.h"
#include "core/baselines.h"
#include "core/hausdorff.h"
#include "core/io_write.h"
#include "core/json_reader.h"
#include "core/lod.h"
#include "core/pipeline.h"
#include "options.h"

namespace subdisp::cli {

namespace {
// Runs argv[0] with these arguments, no shell between; its exit code, or -1
// when it could not be started or was killed.
int runProgram(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid;
    if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

namespace fs = std::filesystem;
using json = nlohmann::json;

// A CSV field (RFC 4180): quoted, with its quotes doubled, when it holds a
// comma, a quote or a line break (scene and view names are the user's).
std::string csvField(const std::string& s) {
    if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}
using Clock = std::chrono::steady_clock;

struct AccuracyArgs {
    std::string suite, out = "out/accuracy";
    SceneArgs scene;
    CameraArgs camera;
    int threads = 0, reps = 5;
    bool quick = false, plots = false;
    double maxVertices = 4e6;
    double farMaxVertices = 2e6;
    double referenceVertices = 8e6;
    int64_t hausdorffSamples = 200000;
    int referenceApproxLevel = Subdivision::kApproxLevelExact;
    std::vector<double> tolerances{0.25, 0.5, 1, 2, 4, 8};
    std::vector<double> dicing{0.5, 1, 2, 4};
};

struct ViewSpec {
    std::string name;
    bool hasCamera = false;
    glm::dvec3 eye{0}, target{0}, up{0, 1, 0};
    std::optional<double> fov;  // else the scene's (or --fov)
};

struct SceneSpec {
    std::string name, path;
    std::vector<ViewSpec> views;
};

double peakRssMb() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss / 1024.0;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

size_t meshBytes(const TessMesh& m) {
    return m.P.size() * sizeof(m.P[0]) + m.N.size() * sizeof(m.N[0]) + m.T.size() * sizeof(m.T[0]) +
           m.UV.size() * sizeof(m.UV[0]) + m.uvScale.size() * sizeof(m.uvScale[0]) + m.face.size() * 4 + m.param.size() * 8 + m.posId.size() * 4 +
           m.offset.size() * 4 + m.indices.size() * 4;
}

Result<std::vector<SceneSpec>> readSuite(const std::string& path) {
    auto parsed = parseJsonFile(path);
    if (!parsed) return parsed.error();
    const json& j = parsed.value();
    // Every field by its type, and no unknown key (a misspelt "eyes" would
    // otherwise fall back to the default camera without a word).
    JsonReader r{path, directoryOf(path), std::nullopt, "suite"};
    if (!r.keys(j, "", {"scenes", "description"})) return *r.err;
    if (!j.contains("scenes") || !j["scenes"].is_array() || j["scenes"].empty())
        return makeError(path, "suite needs a non-empty 'scenes' array");
    std::vector<SceneSpec> out;
    for (size_t si = 0; si < j["scenes"].size(); ++si) {
        const json& s = j["scenes"][si];
        const std::string where = "scenes[" + std::to_string(si) + "]";
        if (!r.keys(s, where, {"name", "scene", "views"})) return *r.err;
        SceneSpec sc;
        if (!s.contains("scene") || !s["scene"].is_string()) return makeError(path, where + " needs a 'scene' path");
        r.pathOf(s, "scene", sc.path, where + ".");
        sc.name = fs::path(sc.path).stem().string();
        if (!r.string(s, "name", sc.name, where + ".")) return *r.err;
        if (!s.contains("views") || !s["views"].is_array() || s["views"].empty())
            return makeError(path, "scene '" + sc.name + "' needs a non-empty 'views' array");
        for (size_t vi = 0; vi < s["views"].size(); ++vi) {
            const json& v = s["views"][vi];
            const std::string vw = where + ".views[" + std::to_string(vi) + "]";
            if (!r.keys(v, vw, {"name", "eye", "target", "up", "fov"})) return *r.err;
            ViewSpec vs;
            vs.name = "view" + std::to_string(sc.views.size());
            if (!r.string(v, "name", vs.name, vw + ".")) return *r.err;
            if (v.contains("eye") || v.contains("target") || v.contains("up")) {
                if (!v.contains("eye") || !v.contains("target"))
                    return makeError(path, "view '" + vs.name + "' needs both 'eye' and 'target'" +
                                               (v.contains("up") ? " with its 'up'" : ""));
                const double M = kMaxCameraCoordinate;
                if (!r.vec<3>(v, "eye", vs.eye, vw + ".", -M, M) || !r.vec<3>(v, "target", vs.target, vw + ".", -M, M) ||
                    !r.vec<3>(v, "up", vs.up, vw + ".", -M, M))
                    return *r.err;
                vs.hasCamera = true;
            }
            // The field of view applies to every view, framed or placed (it
            // was read for placed views only, and 40 replaced the scene's).
            if (v.contains("fov")) {
                double fov = 0;
                if (!r.number(v, "fov", fov, vw + ".")) return *r.err;
                vs.fov = fov;
            }
            // The view's camera (a framed view: its field of view) is checked
            // here, before any work: it was found when the suite reached the
            // view, minutes in, and blamed on the scene file.
            const bool placed = vs.hasCamera;
            if (auto cam = Camera::make(placed ? vs.eye : glm::dvec3(0, 0, 1), placed ? vs.target : glm::dvec3(0),
                                        placed ? vs.up : glm::dvec3(0, 1, 0), vs.fov.value_or(40.0), 16, 16);
                !cam)
                return makeError(path, vw + " ('" + vs.name + "'): " + cam.error().message);
            for (const ViewSpec& other : sc.views)
                if (other.name == vs.name)
                    return makeError(path, vw + ": scene '" + sc.name + "' has two views named '" + vs.name +
                                               "' (their rows could not be told apart)");
            sc.views.push_back(vs);
        }
        for (const SceneSpec& other : out)
            if (other.name == sc.name)
                return makeError(path, where + ": two scenes are named '" + sc.name +
                                           "' (their rows could not be told apart; give each a 'name')");
        out.push_back(sc);
    }
    return out;
}

struct Row {
    std::string scene, view, method;
    double param = 0;
    size_t vertices = 0, triangles = 0;
    double tessMs = 0, ruleMs = 0, meshMb = 0, rssMb = 0;
    ErrorStats err;
    double hausdorff = -1, hausdorffInView = -1;
    int culled = 0, atCap = 0;
    Camera camera;  // the view's
};

json rowJson(const Row& r, int threads) {
    return {{"scene", r.scene},
            {"view", r.view},
            {"method", r.method},
            {"param", r.param},
            {"vertices", r.vertices},
            {"triangles", r.triangles},
            {"tess_ms", r.tessMs},
            {"rule_ms", r.ruleMs},
            {"threads", threads},
            {"mesh_mb", r.meshMb},
            {"peak_rss_mb", r.rssMb},
            {"max_error_px", r.err.maxPx},
            {"mean_error_px", r.err.meanPx},
            {"p99_error_px", r.err.p99Px},
            {"seam_max_error_px", r.err.seamMaxPx},
            {"hausdorff_rel", r.hausdorff},
            {"hausdorff_in_view_rel", r.hausdorffInView},
            {"faces_culled", r.culled},
            {"faces_at_max_rate", r.atCap},
            {"camera",
             {{"eye", {r.camera.eye.x, r.camera.eye.y, r.camera.eye.z}},
              {"target", {r.camera.target.x, r.camera.target.y, r.camera.target.z}},
              {"up", {r.camera.up.x, r.camera.up.y, r.camera.up.z}},
              {"fov", r.camera.fovyDeg},
              {"size", {r.camera.width, r.camera.height}}}}};
}

}  // namespace

Runner addAccuracy(CLI::App& app) {
    auto a = std::make_shared<AccuracyArgs>();
    app.description(
        "Benchmark: measured screen-space error (px, against the exact displaced surface), vertices and time,\n"
        "for subdisp's adaptive rule at tolerances --tolerances, uniform Bfr rates 2^L (L = 0.. until\n"
        "--max-vertices), edge-length dicing on the undisplaced limit (Cycles/Arnold style) at --dicing px,\n"
        "and OpenSubdiv's Far uniform refinement + PrimvarRefiner::Limit. Also the symmetric object-space\n"
        "Hausdorff distance to a dense uniform reference (relative to the bounding-box diagonal), over the\n"
        "whole surface and over the part that lands in the image. Times are medians of --reps runs.");
    app.add_option("--suite", a->suite,
                   "Suite file: scenes x views (see benchmarks/accuracy_suite.json); not with --scene, --mesh or "
                   "the camera flags but --size, which the suite names itself");
    addSceneOptions(app, a->scene);
    addCameraOptions(app, a->camera);
    app.add_option("--out", a->out,
                   "Output directory for results.csv / results.json (rewritten after every view: a run that fails "
                   "part way keeps the views it finished)")->check(nonEmpty())->capture_default_str();
    app.add_option("--threads", a->threads, "Worker threads (0 = all cores)")->check(CLI::Range(0, 1024));
    app.add_option("--reps", a->reps, "Repetitions per timing (median reported)")->check(CLI::Range(1, 100))->capture_default_str();
    app.add_option("--max-vertices", a->maxVertices,
                   "Leave out uniform levels, edge-length dicings and Far levels beyond this many vertices (with a "
                   "warning where a method has none left)")
        ->check(finitePositive(1e12))
        ->capture_default_str();
    app.add_option("--far-max-vertices", a->farMaxVertices,
                   "Stop Far uniform + Limit levels beyond this many vertices (they are there for speed)")
        ->check(finitePositive(1e12))
        ->capture_default_str();
    app.add_option("--reference-approx-level", a->referenceApproxLevel,
                   "Bfr approximation level near extraordinary vertices of the surface every method's error is "
                   "measured against (and the Hausdorff reference's). The default, the most Bfr allows, is the limit "
                   "to within 1e-6 of the diagonal next to an extraordinary vertex; " + std::to_string(Subdivision::kApproxLevelSmooth) +
                       " is the tessellator's own surface, where the Bfr methods' approximation there does not "
                       "show (docs/benchmarks.md, \"What exact means\")")
        ->check(CLI::Range(0, Subdivision::kApproxLevelMax))
        ->capture_default_str();
    app.add_option("--reference-vertices", a->referenceVertices,
                   "Vertex budget of the dense uniform reference for the Hausdorff distance")
        ->check(finitePositive(1e12))
        ->capture_default_str();
    app.add_option("--hausdorff-samples", a->hausdorffSamples,
                   "Random surface samples per Hausdorff direction (0 = skip). The hausdorff columns are -1 where "
                   "not measured: skipped, or a run more than half as dense as the reference (see "
                   "--reference-vertices)")
        ->check(CLI::Range(int64_t(0), int64_t(1000000000)))
        ->capture_default_str();
    app.add_option("--tolerances", a->tolerances, "Adaptive tolerances in px")->delimiter(',')->check(finitePositive(1e6));
    app.add_option("--dicing", a->dicing, "Edge-length dicing rates in px (at least 0.01)")
        ->delimiter(',')
        ->check(finiteRange(0.01, 1e6));
    app.add_flag("--quick", a->quick,
                 "Small, fast configuration (for the test suite): 1 repetition, --tolerances 1,4, --dicing 2, at most "
                 "2e5 vertices and reference vertices, 5000 Hausdorff samples, at most 320x180; flags given stay");
    app.add_flag("--plots", a->plots, "Also draw PNG plots with scripts/plot_accuracy.py (matplotlib)");
    return [a, &app]() -> int {
        std::vector<SceneSpec> suite;
        if (!a->suite.empty()) {
            // The suite names its scenes and each view's camera: these flags
            // were ignored (a view's camera won; --scene lost to the suite's
            // paths). --size and the scene overrides (--height, --uv-scale,
            // ...) apply to every scene of the suite.
            for (const char* flag : {"--scene", "--mesh", "--eye", "--target", "--up", "--fov"})
                if (app.count(flag))
                    return fail(std::string(flag) + " cannot be combined with --suite: the suite names its scenes and "
                                                    "their views' cameras (" + a->suite + ")");
            currentInput() = a->suite;
            auto s = readSuite(a->suite);
            if (!s) return fail(s.error().message);
            suite = s.value();
        } else {
            if (a->scene.scene.empty() && a->scene.mesh.empty()) return fail("accuracy: give --suite FILE or --scene FILE");
            SceneSpec sc;
            sc.name = fs::path(a->scene.scene.empty() ? a->scene.mesh : a->scene.scene).stem().string();
            ViewSpec v;
            v.name = "view";  // the scene's own camera
            sc.views.push_back(v);
            suite.push_back(sc);
        }
        if (a->referenceApproxLevel < Subdivision::kApproxLevelSmooth)
            warn("--reference-approx-level " + std::to_string(a->referenceApproxLevel) +
                 " is below the tessellator's own level (" + std::to_string(Subdivision::kApproxLevelSmooth) +
                 "): the reference is further from the limit than the surfaces it measures, and the errors "
                 "include its own");
        if (a->quick) {  // what is given explicitly stays (it was replaced silently)
            if (!app.count("--reps")) a->reps = 1;
            if (!app.count("--max-vertices")) a->maxVertices = std::min(a->maxVertices, 2e5);
            if (!app.count("--reference-vertices")) a->referenceVertices = std::min(a->referenceVertices, 2e5);
            if (!app.count("--hausdorff-samples")) a->hausdorffSamples = std::min<int64_t>(a->hausdorffSamples, 5000);
            if (!app.count("--tolerances")) a->tolerances = {1, 4};
            if (!app.count("--dicing")) a->dicing = {2};
        }
        std::error_code ec;
        fs::create_directories(a->out, ec);
        if (ec) return fail(a->out + ": cannot create directory (" + ec.message() + ")");
        std::vector<Row> rows;
        int threads = a->threads;
        size_t totalViews = 0, doneViews = 0;
        // ---- write results (after every view too: a run that fails part
        // way keeps the views it finished) ----
        const std::string csvPath = (fs::path(a->out) / "results.csv").string();
        const std::string jsonPath = (fs::path(a->out) / "results.json").string();
        auto writeResults = [&]() -> Status {
            std::string csv;
            csv += "scene,view,method,param,vertices,triangles,tess_ms,rule_ms,threads,mesh_mb,peak_rss_mb,max_error_px,"
                   "mean_error_px,p99_error_px,seam_max_error_px,hausdorff_rel,hausdorff_in_view_rel,faces_culled,"
                   "faces_at_max_rate\n";
            json all = json::array();
            for (const Row& r : rows) {
                char numbers[512];
                std::snprintf(numbers, sizeof numbers,
                              "%g,%zu,%zu,%.3f,%.3f,%d,%.3f,%.1f,%.5f,%.5f,%.5f,%.5f,%.3e,%.3e,%d,%d\n", r.param,
                              r.vertices, r.triangles, r.tessMs, r.ruleMs, threads, r.meshMb, r.rssMb, r.err.maxPx,
                              r.err.meanPx, r.err.p99Px, r.err.seamMaxPx, r.hausdorff, r.hausdorffInView, r.culled,
                              r.atCap);
                csv += csvField(r.scene) + "," + csvField(r.view) + "," + r.method + "," + numbers;
                all.push_back(rowJson(r, threads));
            }
            if (Status s = writeFile(csvPath, csv); !s) return s;
            return writeFile(jsonPath, json{{"threads", threads}, {"reps", a->reps}, {"rows", all}}.dump(1) + "\n");
        };
        for (auto& s : suite) totalViews += s.views.size();
        for (const SceneSpec& spec : suite) {
            if (!rows.empty())  // the scenes so far
                if (Status s = writeResults(); !s) return fail(s.error().message);
            SceneArgs sa = a->scene;
            if (!spec.path.empty()) sa.scene = spec.path;
            auto scene = buildScene(sa, a->camera);
            if (!scene) return fail(scene.error().message);
            if (a->quick && !app.count("--size")) {
                scene->width = std::min(scene->width, 320);
                scene->height_px = std::min(scene->height_px, 180);
            }
            auto ps = prepareScene(scene.value());
            if (!ps) return fail(ps.error().message);
            const Subdivision& base = *ps->subdivision;
            const Displacement disp = ps->displacement();
            int level = autoPatchLevel(base);
            auto patches = ps->patches(level);
            if (!patches) return fail(patches.error().message);
            const Subdivision& sd = *patches.value();
            // The surface every method is measured against: the same cage
            // and faces at the reference's approximation level (the same
            // Subdivisions where that is the tessellator's own). The fixed
            // rules (uniform, edge-length) tessellate it too for their
            // measured meshes, so their errors are their rates' and not
            // Bfr's approximation on the base cage (up to 0.7 px at 1280x720
            // next to the cube's corners), while their times are the
            // tessellator's; the adaptive rule keeps the tessellator's
            // level, on its refined cage, and is measured against it.
            std::unique_ptr<Subdivision> exactBaseOwned, exactSdOwned;
            const Subdivision* exactBase = &base;
            const Subdivision* exactSd = &sd;
            if (a->referenceApproxLevel != base.approxLevelSmooth()) {
                auto eb = Subdivision::create(base.mesh(), nullptr, a->referenceApproxLevel);
                if (!eb) return fail(eb.error().message);
                exactBaseOwned = std::move(eb.value());
                exactBase = exactBaseOwned.get();
                if (level > 0) {
                    auto es = Subdivision::refined(*exactBase, level);
                    if (!es) return fail(es.error().message);
                    exactSdOwned = std::move(es.value());
                    exactSd = exactSdOwned.get();
                } else {
                    exactSd = exactBase;
                }
            }
            const double diag = ps->displacedBounds.diagonal();
            const glm::dvec3 center = ps->displacedBounds.center();

            // Dense uniform reference for the object-space distance.
            std::unique_ptr<ClosestPointQuery> refQuery;
            TessMesh ref;
            if (a->hausdorffSamples > 0) {
                int L = 0;
                while (L < 10 && static_cast<double>(base.numFaces()) * std::pow(4.0, L + 1) * 1.1 <= a->referenceVertices) ++L;
                clearProgress();
                std::printf("subdisp: %s: reference = uniform L%d\n", spec.name.c_str(), L);
                if (L == 0)
                    warn(spec.name + ": --reference-vertices " + std::to_string(static_cast<int64_t>(a->referenceVertices)) +
                         " allows no refinement of the " + std::to_string(base.numFaces()) +
                         " faces: the reference is the coarsest tessellation, and the hausdorff columns will be -1 "
                         "for every run at least half as dense");
                ref = tessellate(*exactBase, uniformRates(*exactBase, 1 << L), disp);
                refQuery = std::make_unique<ClosestPointQuery>(ref.P, ref.indices, center);
            }

            for (const ViewSpec& vs : spec.views) {
                if (!rows.empty())  // the views so far
                    if (Status s = writeResults(); !s) return fail(s.error().message);
                ++doneViews;
                Scene sv = ps->scene;
                if (vs.hasCamera) {
                    sv.camera.given = true;
                    sv.camera.eye = vs.eye;
                    sv.camera.target = vs.target;
                    sv.camera.up = vs.up;
                }
                if (vs.fov) sv.camera.fov = *vs.fov;
                PreparedScene tmp;
                tmp.scene = sv;
                tmp.displacedBounds = ps->displacedBounds;
                auto cam = sceneCamera(tmp);
                if (!cam) return fail(spec.name + "/" + vs.name + ": " + cam.error().message);
                const Camera& C = cam.value();
                const Projector proj(C);
                // What the view models: in the image and facing the camera
                // (the rest is culled by every screen-space rule).
                auto inView = [&](const glm::dvec3& p, const glm::dvec3& n) {
                    glm::dvec2 px;
                    return glm::dot(n, C.eye - p) > 0 && proj.project(p, px) && proj.inImage(px);
                };
                auto step = [&](const std::string& what) {
                    progress("[" + std::to_string(doneViews) + "/" + std::to_string(totalViews) + "] " + spec.name +
                             "/" + vs.name + " " + what);
                };
                auto finish = [&](Row r, std::span<const glm::dvec3> P, std::span<const uint32_t> idx) {
                    r.scene = spec.name;
                    r.view = vs.name;
                    r.camera = C;
                    // Against a reference at least twice as dense as the run
                    // (a run as dense as the reference has no meaningful distance to it).
                    if (refQuery && static_cast<double>(P.size()) * 2 <= static_cast<double>(ref.P.size())) {
                        ClosestPointQuery q(P, idx, center);
                        DistanceStats ab = sampleDistance(P, idx, *refQuery, a->hausdorffSamples, 1);
                        DistanceStats ba = sampleDistance(ref.P, ref.indices, q, a->hausdorffSamples, 2);
                        r.hausdorff = std::max(ab.max, ba.max) / diag;
                        DistanceStats abv = sampleDistance(P, idx, *refQuery, a->hausdorffSamples, 3, inView);
                        DistanceStats bav = sampleDistance(ref.P, ref.indices, q, a->hausdorffSamples, 4, inView);
                        r.hausdorffInView = std::max(abv.max, bav.max) / diag;
                    }
                    r.rssMb = peakRssMb();
                    rows.push_back(r);
                    // One stable line per case on stdout as it is done (STYLE.md
                    // §10; a log's progress, where stderr has no progress line).
                    clearProgress();
                    std::printf("%-8s %-10s %-12s %6g %10zu vertices %10.3f px max %9.2f ms\n", r.scene.c_str(),
                                r.view.c_str(), r.method.c_str(), r.param, r.vertices, r.err.maxPx, r.tessMs);
                    std::fflush(stdout);
                };
                auto timeTess = [&](const Subdivision& s, const TessRates& rates, TessMesh& outMesh) {
                    std::vector<double> t;
                    TessOptions to;
                    to.threads = threads;
                    for (int k = 0; k < a->reps; ++k) {
                        TessStats ts;
                        outMesh = tessellate(s, rates, disp, to, &ts);
                        t.push_back(ts.milliseconds);
                    }
                    return median(t);
                };
                // The fixed rules are timed on the tessellator's surface (what
                // `subdisp tessellate --uniform` runs) and measured on the
                // reference's: the same rates, so the same vertices and
                // triangles, tessellated once more where the two differ.
                auto timeThenReference = [&](const TessRates& rates, TessMesh& outMesh) {
                    const double ms = timeTess(base, rates, outMesh);
                    if (exactBase != &base) {
                        TessOptions to;
                        to.threads = threads;
                        outMesh = TessMesh{};  // (not two meshes at once: uniform L8 of spot is 1.3 GB)
                        outMesh = tessellate(*exactBase, rates, disp, to);
                    }
                    return ms;
                };
                MeasureOptions mo;
                mo.threads = threads;

                // subdisp adaptive.
                for (double tol : a->tolerances) {
                    step("adaptive " + std::to_string(tol).substr(0, 4) + " px");
                    LodOptions lo;
                    lo.tolerancePx = tol;
                    lo.maxRate = ps->scene.maxRate;
                    lo.threads = threads;
                    auto t0 = Clock::now();
                    AdaptiveResult res = tessellateAdaptive(sd, disp, C, lo);
                    if (std::string w = memoryLimitWarning(res, tol); !w.empty()) warn(w);
                    if (tol == a->tolerances.front())
                        if (std::string w = nothingInViewWarning(res); !w.empty()) warn(spec.name + "/" + vs.name + ": " + w);
                    Row r;
                    r.method = "adaptive";
                    r.param = tol;
                    r.ruleMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
                    TessMesh m;
                    r.tessMs = timeTess(sd, res.rates, m);
                    r.vertices = m.numVertices();
                    r.triangles = m.numTriangles();
                    r.meshMb = meshBytes(m) / 1048576.0;
                    // The rule's own measurement is against the tessellator's
                    // surface: where the reference is another, measured again
                    // against it, over the visible faces, as the rule sums them.
                    r.err = res.error;
                    if (exactSd != &sd) {
                        std::vector<uint8_t> visible(res.faceCulled.size());
                        for (size_t f = 0; f < visible.size(); ++f)
                            visible[f] = res.faceCulled[f] == 0 && sd.faceHasLimit(static_cast<int>(f));
                        mo.tolerancePx = tol;
                        r.err = measureError(*exactSd, disp, C, m, res.rates, mo, nullptr, visible);
                    }
                    r.culled = res.lod.facesCulledFrustum + res.lod.facesCulledBackfacing;
                    r.atCap = res.lod.facesAtMaxRate;
                    finish(r, m.P, m.indices);
                }
                // Uniform Bfr rates 2^L (level 0 over the cap: none at all, said).
                if (static_cast<double>(base.numFaces()) > a->maxVertices) {
                    clearProgress();
                    warn(spec.name + "/" + vs.name + ": uniform left out: its level 0 has about " +
                         std::to_string(base.numFaces()) + " vertices, more than --max-vertices");
                }
                for (int L = 0; L <= 10; ++L) {
                    if (static_cast<double>(base.numFaces()) * std::pow(4.0, L) > a->maxVertices) break;
                    step("uniform L" + std::to_string(L));
                    TessRates rates = uniformRates(base, 1 << L);
                    Row r;
                    r.method = "uniform";
                    r.param = L;
                    TessMesh m;
                    r.tessMs = timeThenReference(rates, m);
                    r.vertices = m.numVertices();
                    r.triangles = m.numTriangles();
                    r.meshMb = meshBytes(m) / 1048576.0;
                    mo.tolerancePx = 1.0;  // (the over-tolerance counts of the fixed rules are at 1 px)
                    r.err = measureError(*exactBase, disp, C, m, rates, mo);
                    finish(r, m.P, m.indices);
                }
                // Edge-length dicing on the undisplaced limit, per control face.
                for (double px : a->dicing) {
                    step("edge-length " + std::to_string(px).substr(0, 4) + " px");
                    auto t0 = Clock::now();
                    // The same cap as the adaptive rule's, in base-edge segments:
                    // its patches are base faces split 2^level times per edge.
                    TessRates rates = edgeLengthRates(base, C, px, ps->scene.maxRate << level);
                    double estimate = 0;  // vertices, from the mean edge rate of each face
                    for (int f = 0; f < base.numFaces(); ++f) {
                        auto fe = base.base().GetFaceEdges(f);
                        double mean = 0;
                        for (int e : fe) mean += rates.edge[e];
                        mean /= std::max(1, static_cast<int>(fe.size()));
                        estimate += mean * mean;
                    }
                    if (estimate > a->maxVertices) {  // (said, not only shown in the progress line)
                        char msg[200];
                        std::snprintf(msg, sizeof msg, ": edge-length %g px left out: about %.3g vertices, more than --max-vertices %.3g",
                                      px, estimate, a->maxVertices);
                        clearProgress();
                        warn(spec.name + "/" + vs.name + msg);
                        continue;
                    }
                    Row r;
                    r.method = "edge_length";
                    r.param = px;
                    r.ruleMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
                    TessMesh m;
                    r.tessMs = timeThenReference(rates, m);
                    r.vertices = m.numVertices();
                    r.triangles = m.numTriangles();
                    r.meshMb = meshBytes(m) / 1048576.0;
                    mo.tolerancePx = 1.0;
                    r.err = measureError(*exactBase, disp, C, m, rates, mo);
                    finish(r, m.P, m.indices);
                }
                // OpenSubdiv classic: Far uniform refinement + limit.
                const double farCap = std::min(a->maxVertices, a->farMaxVertices);
                if (static_cast<double>(base.numFaces()) * 4.0 > farCap) {
                    clearProgress();
                    warn(spec.name + "/" + vs.name + ": far_uniform left out: its first level has about " +
                         std::to_string(base.numFaces() * 4) + " vertices, more than --max-vertices / --far-max-vertices");
                }
                for (int L = 1; L <= 8; ++L) {
                    if (static_cast<double>(base.numFaces()) * std::pow(4.0, L) > farCap) break;
                    step("far L" + std::to_string(L));
                    auto cage = ps->patches(L);
                    if (!cage) return fail(cage.error().message);
                    std::vector<double> t;
                    FarUniformMesh fm;
                    for (int k = 0; k < a->reps; ++k) {
                        fm = farUniform(base, *cage.value(), disp, L);
                        t.push_back(fm.milliseconds);
                    }
                    Row r;
                    r.method = "far_uniform";
                    r.param = L;
                    r.tessMs = median(t);
                    r.vertices = fm.P.size();
                    r.triangles = fm.indices.size() / 3;
                    r.meshMb = (fm.P.size() * 24 + fm.indices.size() * 4) / 1048576.0;
                    mo.tolerancePx = 1.0;
                    r.err = measureTriangles(*exactBase, disp, C, fm.P, fm.indices, fm.triFace, fm.cornerParam, fm.triSeam, mo);
                    finish(r, fm.P, fm.indices);
                    // The refined cages are only needed for the parameter map.
                    if (L >= 2 && L != level) ps->refinedCages[L - 1].reset();
                }
            }
        }
        clearProgress();

        if (Status s = writeResults(); !s) return fail(s.error().message);
        std::printf("subdisp: wrote %s and %s (%zu rows)\n", csvPath.c_str(), jsonPath.c_str(), rows.size());
        if (a->plots) {
            fs::path script = fs::path(SUBDISP_SOURCE_DIR_STR) / "scripts" / "plot_accuracy.py";
            // Run without a shell: the paths go to the program as they are
            // (a quote in --out ran what followed it as a command).
            const int rc = runProgram({"/usr/bin/python3", script.string(), csvPath, a->out});
            if (rc != 0)
                return fail(script.string() + ": plotting failed (" +
                            (rc < 0 ? std::string("cannot run /usr/bin/python3") : "exit code " + std::to_string(rc)) +
                            "; is python3-matplotlib installed?)");
        }
        return 0;
    };
}

}  // namespace subdisp::cli
