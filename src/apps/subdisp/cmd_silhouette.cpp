// subdisp silhouette: what parallax-only shading loses and adaptive
// displacement keeps. For each view, renders headless (a) a reference: the
// displaced surface tessellated at tolerance / --reference-factor, (b) the
// displaced adaptive tessellation at the tolerance, (c) parallax variants
// (pom, steep, offset) and (d) normal mapping on the undisplaced limit
// surface, then compares each with the reference: masks from coverage, IoU,
// symmetric difference, contour Hausdorff (px), colour MAE / PSNR inside the
// common mask. Writes report.json, report.csv, one side-by-side PNG per view.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/io_write.h"
#include "core/pipeline.h"
#include "core/silhouette.h"
#include "options.h"
#include "render/context.h"
#include "render/offscreen.h"
#include "render/render_target.h"
#include "render/renderer.h"

namespace subdisp::cli {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

struct SilhouetteArgs {
    SceneArgs scene;
    CameraArgs camera;
    LodArgs lod;
    std::optional<int> views;
    std::string out = "out/silhouette";
    double referenceFactor = 4.0;
    std::vector<std::string> methods{"displaced", "pom", "steep", "offset", "normal"};
    std::optional<int> msaa;
    bool noExtraViews = false;
    double gpuEdgePx = 2.0;
    int gpuIsolation = 3;
    std::optional<int> gpuLevel;
};

struct View {
    std::string name;
    Camera camera;
};

struct Method {
    std::string name;
    RenderMode mode;
    ParallaxKind parallax = ParallaxKind::Occlusion;
    bool displacedGeometry;
    bool gpu = false;  // the hardware-tessellation backend (OpenSubdiv patches)
};

struct Rendered {
    Image display;  // sRGB 8-bit-range floats in [0,1], 3 channels
    Mask mask;
    double drawMs = 0;
    size_t vertices = 0, triangles = 0;
    double tessMs = 0;
    int samples = 0;  // MSAA samples the driver used
};

// Orbit of the base camera around its target about the up axis.
Camera orbit(const Camera& base, double degrees, double distanceScale, double elevationDeg = NAN) {
    Camera c = base;
    glm::dvec3 up = glm::normalize(base.up);
    glm::dvec3 d = base.eye - base.target;
    double h = glm::dot(d, up);
    glm::dvec3 flat = d - h * up;
    double r = glm::length(flat);
    if (r < 1e-12) {  // looking straight down the up axis: pick any horizontal direction
        flat = glm::normalize(glm::cross(up, std::abs(up.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 0, 1))) * 1e-6;
        r = 1e-6;
    }
    glm::dvec3 ax = flat / r, ay = glm::cross(up, ax);
    double a = glm::radians(degrees);
    glm::dvec3 dir = std::cos(a) * ax + std::sin(a) * ay;
    double dist = glm::length(d) * distanceScale;
    double elev = std::isnan(elevationDeg) ? std::atan2(h, r) : glm::radians(elevationDeg);
    c.eye = base.target + dist * (std::cos(elev) * dir + std::sin(elev) * up);
    return c;
}

// Colour ramp (black -> purple -> orange -> yellow) for the heat map, t in [0,1].
glm::vec3 heat(float t) {
    t = std::clamp(t, 0.f, 1.f);
    const glm::vec3 k[4] = {{0.0f, 0.0f, 0.02f}, {0.45f, 0.05f, 0.55f}, {0.95f, 0.45f, 0.1f}, {1.0f, 0.98f, 0.6f}};
    float x = t * 3.0f;
    int i = std::min(2, static_cast<int>(x));
    return glm::mix(k[i], k[i + 1], x - i);
}

// One panel of the side-by-side picture, downscaled by `f` (box filter).
void blit(Image& dst, int x0, const Image& src, int f) {
    for (int y = 0; y < dst.height; ++y)
        for (int x = 0; x < src.width / f; ++x)
            for (int c = 0; c < 3; ++c) {
                float s = 0;
                for (int dy = 0; dy < f; ++dy)
                    for (int dx = 0; dx < f; ++dx)
                        s += src.texels[((static_cast<size_t>(y) * f + dy) * src.width + x * f + dx) * src.channels + c];
                dst.texels[(static_cast<size_t>(y) * dst.width + x0 + x) * 3 + c] = s / (f * f);
            }
}

std::string fmt(double v, int prec = 4) {
    std::ostringstream o;
    o.precision(prec);
    o << std::fixed << v;
    return o.str();
}

// A colour metric as the reports give it: none where it is undefined (NaN:
// the masks share no pixel), 999 for identical colours (PSNR +inf).
std::optional<double> reported(double v) {
    if (std::isnan(v)) return std::nullopt;
    return std::isfinite(v) ? v : 999.0;
}
json measured(double v) { return reported(v) ? json(*reported(v)) : json(nullptr); }
std::string csvMeasured(double v, int prec) { return reported(v) ? fmt(*reported(v), prec) : std::string(); }

}  // namespace

Runner addSilhouette(CLI::App& app) {
    auto a = std::make_shared<SilhouetteArgs>();
    app.description(
        "Silhouette comparison: true displacement vs parallax-only shading vs a dense reference.\n\n"
        "Per view, five renderings are compared with the REFERENCE (the displaced surface tessellated by\n"
        "subdisp's adaptive rule at tolerance / --reference-factor, default 1/4 px at --tolerance 1):\n"
        "  displaced  the adaptive displaced tessellation at --tolerance, analytic normals\n"
        "  pom        parallax occlusion mapping on the undisplaced limit surface (same height map)\n"
        "  steep      steep parallax mapping;  offset: offset-limited parallax mapping\n"
        "  normal     normal mapping only\n"
        "  gpu        (not by default) hardware tessellation: OpenSubdiv's GLSL B-spline patches with\n"
        "             screen-space factors (--gpu-edge-px) displaced in the evaluation shader\n\n"
        "Metrics (per view and method, against the reference):\n"
        "  iou            |A and B| / |A or B| of the coverage masks (coverage >= 0.5)\n"
        "  sym_diff_px    pixels covered by exactly one of the two\n"
        "  hausdorff_px   symmetric Hausdorff distance between the two CONTOURS (covered pixels with an\n"
        "                 uncovered 4-neighbour), exact Euclidean distance transform; hausdorff95_px: the\n"
        "                 95th percentile of both directed distance sets\n"
        "  color_mae      mean |a - b| of display sRGB in [0,1] inside both masks; psnr_db: 10 log10(1/MSE)\n"
        "                 (999 for identical colours; null in JSON, empty in CSV, n/a in the table where\n"
        "                 the masks share no pixel)\n"
        "  vertices, triangles, tessellate_ms, draw_ms\n\n"
        "Views: a turntable of --views N views around the scene camera's target (same elevation and\n"
        "distance), plus a grazing view (8 degrees above the target's horizon) and a close-up (half the\n"
        "distance); with camera flags, just that camera (with --views N, the camera and N - 1 more of\n"
        "the turntable).");
    addSceneOptions(app, a->scene);
    addCameraOptions(app, a->camera);
    addLodOptions(app, a->lod);
    app.add_option("--views", a->views, "Turntable views (default 5; 0 = none)")->check(CLI::Range(0, 360));
    app.add_flag("--no-extra-views", a->noExtraViews, "Without the grazing and close-up views");
    app.add_option("--reference-factor", a->referenceFactor,
                   "Reference tolerance = tolerance / this factor (default 4)")
        ->check(finiteRange(1.0, 64.0));
    app.add_option("--methods", a->methods, "Methods to compare (displaced, pom, steep, offset, normal, gpu)")
        ->delimiter(',')
        ->check(CLI::IsMember({"displaced", "pom", "steep", "offset", "normal", "gpu"}));
    app.add_option("--gpu-edge-px", a->gpuEdgePx, "gpu method: target tessellated edge length on screen, pixels")
        ->check(finiteRange(0.25, 256.0))
        ->capture_default_str();
    app.add_option("--gpu-isolation", a->gpuIsolation, "gpu method: adaptive isolation level of the patches")
        ->check(CLI::Range(1, 10))
        ->capture_default_str();
    app.add_option("--gpu-level", a->gpuLevel,
                   "gpu method: cage refinement levels before the patches are built (smaller patches, so the\n"
                   "GPU's cap of gl_MaxTessGenLevel/2 segments per patch edge is not reached; default: the\n"
                   "adaptive rule's patch level, at least 2048 patches)")
        ->check(CLI::Range(0, 4));
    app.add_option("--msaa", a->msaa, "MSAA samples (default: the scene's, else 4)")->check(CLI::Range(1, 64));
    app.add_option("--out", a->out, "Output directory")->check(nonEmpty())->capture_default_str();

    return [a]() -> int {
        auto t0 = Clock::now();
        auto built = buildScene(a->scene, a->camera);
        if (!built) return fail(built.error().message);
        const bool explicitCamera = !a->camera.eye.empty();
        const int turntable = a->views ? *a->views : (explicitCamera ? 0 : 5);
        const bool extras = !a->noExtraViews && !explicitCamera;
        if (turntable == 0 && !explicitCamera && !extras) return fail("silhouette: no views (give --views N >= 1 or a camera)");
        auto ctx = createHeadlessContext();
        if (!ctx) return fail("cannot create a headless OpenGL context: " + ctx.error().message);
        auto renderer = Renderer::create();
        if (!renderer) return fail(renderer.error().message);
        auto prepared = prepareScene(built.value());
        if (!prepared) return fail(prepared.error().message);
        PreparedScene& ps = prepared.value();
        for (const auto& w : ps.warnings) warn(w);
        const std::string where = ps.scene.path.empty() ? ps.scene.mesh : ps.scene.path;
        if (!ps.height || !ps.displacement().active())
            return fail(where + ": the silhouette comparison needs a height map with a non-zero scale");
        auto assets = SceneAssets::load(ps);
        if (!assets) return fail(assets.error().message);
        auto base = sceneCamera(ps);
        if (!base) return fail(base.error().message);
        std::error_code ec;
        fs::create_directories(a->out, ec);
        if (ec) return fail(a->out + ": cannot create directory (" + ec.message() + ")");

        std::vector<View> views;
        if (explicitCamera) views.push_back({"camera", base.value()});
        // (turn000 is the camera itself: with a camera given it is "camera", once)
        for (int k = explicitCamera ? 1 : 0; k < turntable; ++k) {
            char name[32];
            std::snprintf(name, sizeof name, "turn%03d", static_cast<int>(std::lround(360.0 * k / turntable)));
            views.push_back({name, orbit(base.value(), 360.0 * k / turntable, 1.0)});
        }
        if (extras) {
            views.push_back({"grazing", orbit(base.value(), 30.0, 1.0, 8.0)});
            views.push_back({"closeup", orbit(base.value(), -20.0, 0.5)});
        }
        for (View& v : views) v.camera.fitClipPlanes(ps.displacedBounds, &ps.controlBounds);

        LodOptions lo = lodOptions(a->lod, ps.scene);
        LodOptions refLo = lo;
        refLo.tolerancePx = lo.tolerancePx / a->referenceFactor;
        refLo.maxRate = std::max(lo.maxRate, static_cast<int>(lo.maxRate * std::sqrt(a->referenceFactor)));
        refLo.measure = false;  // sparse estimate only: the reference is not itself measured

        std::vector<Method> methods;
        for (const std::string& m : a->methods) {
            if (std::any_of(methods.begin(), methods.end(), [&](const Method& k) { return k.name == m; })) {
                warn("--methods names '" + m + "' more than once: it is compared once");
                continue;
            }
            if (m == "displaced") methods.push_back({m, RenderMode::Displaced, ParallaxKind::Occlusion, true});
            if (m == "pom") methods.push_back({m, RenderMode::Parallax, ParallaxKind::Occlusion, false});
            if (m == "steep") methods.push_back({m, RenderMode::Parallax, ParallaxKind::Steep, false});
            if (m == "offset") methods.push_back({m, RenderMode::Parallax, ParallaxKind::Offset, false});
            if (m == "normal") methods.push_back({m, RenderMode::NormalMap, ParallaxKind::Occlusion, false});
            if (m == "gpu") methods.push_back({m, RenderMode::Displaced, ParallaxKind::Occlusion, false, true});
        }
        std::optional<GpuPatches> gpuPatches;
        for (const Method& m : methods)
            if (m.gpu && !gpuPatches) {
                GpuPatchesOptions po;
                po.isolation = a->gpuIsolation;
                auto cage = ps.patches(a->gpuLevel ? *a->gpuLevel : autoPatchLevel(*ps.subdivision));
                if (!cage) return fail(where + ": " + cage.error().message);
                auto g = GpuPatches::create(*cage.value(), po);
                if (!g) return fail(where + ": " + g.error().message);
                gpuPatches = std::move(g.value());
            }
        const int msaa = a->msaa ? *a->msaa : std::max(1, ps.scene.msaa);
        RenderSettings baseSettings;
        baseSettings.parallaxShadows = ps.scene.parallaxShadows;
        baseSettings.exposure = static_cast<float>(ps.scene.exposure);
        if (ps.scene.normalMap == "on") baseSettings.normalMap = true;
        if (ps.scene.normalMap == "off") baseSettings.normalMap = false;

        auto draw = [&](const TessMesh& mesh, const Camera& cam, RenderSettings rs,
                        const GpuPatches* patches = nullptr) -> Result<Rendered> {
            static const TessMesh none;  // the gpu method draws patches, no mesh (and copies none)
            auto gm = GpuMesh::upload(patches ? none : mesh);
            if (!gm) return gm.error();
            DrawInputs in;
            in.mesh = &gm.value();
            in.patches = patches;
            if (patches) {
                rs.tessEdgePx = static_cast<float>(a->gpuEdgePx);
                rs.countPrimitives = true;
            }
            in.material = &assets->material;
            in.environment = &assets->environment;
            in.height = assets->height ? &*assets->height : nullptr;
            in.camera = cam;
            in.lights = Lights::fromScene(ps.scene.light);
            OffscreenOptions oo;
            oo.width = cam.width;
            oo.height = cam.height;
            oo.samples = msaa;
            oo.coverage = true;
            auto img = renderOffscreen(renderer.value(), in, rs, oo);
            if (!img) return img.error();
            Rendered r;
            r.display = toDisplay(img->color, true, rs.exposure);
            r.mask = maskFromCoverage(img->coverage);
            r.drawMs = img->drawMs;
            r.samples = img->samples;
            r.vertices = patches ? 0 : mesh.numVertices();  // the GPU's vertices are not shared: not counted
            r.triangles = patches ? static_cast<size_t>(std::max<int64_t>(0, renderer->lastPrimitives()))
                                  : mesh.numTriangles();
            return r;
        };

        json report = json::object();
        report["scene"] = where;
        report["tolerance_px"] = lo.tolerancePx;
        report["reference"] = {{"method", "subdisp adaptive, sparse estimate only"},
                               {"tolerance_px", refLo.tolerancePx},
                               {"max_rate", refLo.maxRate}};
        report["size"] = {base->width, base->height};
        report["msaa"] = msaa;
        report["gl_renderer"] = (*ctx)->info().renderer;
        json rows = json::array();
        std::string csv =
            "view,method,iou,sym_diff_px,hausdorff_px,hausdorff95_px,color_mae,psnr_db,vertices,triangles,"
            "tessellate_ms,draw_ms,max_error_px\n";
        for (size_t vi = 0; vi < views.size(); ++vi) {
            const View& view = views[vi];
            auto step = [&](const std::string& what) {
                progress("[" + std::to_string(vi + 1) + "/" + std::to_string(views.size()) + "] " + view.name + " " + what);
            };
            step("reference tessellation");
            auto tr = Clock::now();
            auto ref = tessellateScene(ps, view.camera, refLo, true);
            if (!ref) return fail(ref.error().message);
            if (std::string w = memoryLimitWarning(ref->result, refLo.tolerancePx); !w.empty())
                warn(view.name + ": the reference's " + w);
            double refTessMs = msSince(tr);
            step("reference render");
            RenderSettings rs = baseSettings;
            rs.mode = RenderMode::Displaced;
            auto refImg = draw(ref->result.mesh, view.camera, rs);
            if (!refImg) return fail(refImg.error().message);
            refImg->tessMs = refTessMs;
            // The report gives the samples rendered with (the driver's most,
            // where --msaa asked for more), said once as render says it.
            if (vi == 0) warnMsaa(msaa, refImg->samples);
            report["msaa"] = refImg->samples;
            // With nothing in view there is no silhouette to compare: every
            // method would score an IoU of 1 against the empty reference.
            if (refImg->mask.count() == 0)
                return fail(where + ": view '" + view.name +
                            "': the surface covers no pixel of the image, so there is no silhouette to compare "
                            "(check the camera's position and direction)");
            ref->result.mesh = TessMesh{};  // free the big mesh early

            step("displaced tessellation");
            auto td = Clock::now();
            auto disp = tessellateScene(ps, view.camera, lo, true);
            if (!disp) return fail(disp.error().message);
            warnLodResult(disp->result, lo.tolerancePx, view.name + ": ");
            double dispMs = msSince(td);
            step("base tessellation");
            auto tb = Clock::now();
            auto undisp = tessellateScene(ps, view.camera, lo, false);
            if (!undisp) return fail(undisp.error().message);
            double baseMs = msSince(tb);

            std::map<std::string, Rendered> images;
            json vrow = json::object();
            vrow["view"] = view.name;
            vrow["eye"] = {view.camera.eye.x, view.camera.eye.y, view.camera.eye.z};
            vrow["target"] = {view.camera.target.x, view.camera.target.y, view.camera.target.z};
            vrow["reference"] = {{"vertices", refImg->vertices}, {"triangles", refImg->triangles},
                                 {"tessellate_ms", refImg->tessMs}, {"draw_ms", refImg->drawMs}};
            json mrows = json::array();
            for (const Method& m : methods) {
                step(m.name);
                RenderSettings s = baseSettings;
                s.mode = m.mode;
                s.parallax = m.parallax;
                const SceneTessellation& geo = m.displacedGeometry ? disp.value() : undisp.value();
                auto img = draw(geo.result.mesh, view.camera, s, m.gpu ? &*gpuPatches : nullptr);
                if (!img) return fail(img.error().message);
                img->tessMs = m.gpu ? 0.0 : m.displacedGeometry ? dispMs : baseMs;  // gpu: inside draw_ms
                SilhouetteMetrics sm = compareSilhouettes(img->mask, refImg->mask, &img->display, &refImg->display);
                json r = {{"method", m.name},
                          {"iou", sm.iou},
                          {"sym_diff_px", sm.symmetricDifference},
                          {"hausdorff_px", sm.hausdorffMaxPx},
                          {"hausdorff95_px", sm.hausdorff95Px},
                          {"color_mae", measured(sm.meanAbsColor)},
                          {"psnr_db", measured(sm.psnrDb)},
                          {"vertices", img->vertices},
                          {"triangles", img->triangles},
                          {"tessellate_ms", img->tessMs},
                          {"draw_ms", img->drawMs}};
                if (m.displacedGeometry) r["max_error_px"] = geo.result.error.maxPx;
                mrows.push_back(r);
                csv += view.name + "," + m.name + "," + fmt(sm.iou, 6) + "," + std::to_string(sm.symmetricDifference) +
                       "," + fmt(sm.hausdorffMaxPx, 3) + "," + fmt(sm.hausdorff95Px, 3) + "," + csvMeasured(sm.meanAbsColor, 5) +
                       "," + csvMeasured(sm.psnrDb, 2) + "," + std::to_string(img->vertices) +
                       "," + std::to_string(img->triangles) + "," + fmt(img->tessMs, 1) + "," + fmt(img->drawMs, 1) +
                       "," + (m.displacedGeometry ? fmt(geo.result.error.maxPx, 4) : "") + "\n";
                images[m.name] = std::move(img.value());
            }
            vrow["methods"] = mrows;
            rows.push_back(vrow);

            // Side-by-side: reference | displaced | pom (or the first parallax) | gpu (when asked) | heat map.
            std::string parallaxName = images.count("pom") ? "pom" : images.count("steep") ? "steep" : "offset";
            const int f = base->width > 800 ? 2 : 1;
            const int pw = base->width / f, ph = base->height / f;
            std::vector<const Image*> panels{&refImg->display};
            if (images.count("displaced")) panels.push_back(&images["displaced"].display);
            if (images.count(parallaxName)) panels.push_back(&images[parallaxName].display);
            if (images.count("gpu")) panels.push_back(&images["gpu"].display);
            Image side;
            side.width = pw * static_cast<int>(panels.size() + 1);
            side.height = ph;
            side.channels = 3;
            side.texels.assign(static_cast<size_t>(side.width) * side.height * 3, 0.f);
            for (size_t k = 0; k < panels.size(); ++k) blit(side, static_cast<int>(k) * pw, *panels[k], f);
            if (images.count(parallaxName)) {
                const Rendered& p = images[parallaxName];
                Image h;
                h.width = base->width;
                h.height = base->height;
                h.channels = 3;
                h.texels.resize(static_cast<size_t>(h.width) * h.height * 3);
                for (size_t i = 0; i < static_cast<size_t>(h.width) * h.height; ++i) {
                    float d = 0;
                    for (int c = 0; c < 3; ++c) d += std::abs(p.display.texels[i * 3 + c] - refImg->display.texels[i * 3 + c]);
                    if (p.mask.v[i] != refImg->mask.v[i]) d = 3.0f;  // silhouette mismatch: full scale
                    glm::vec3 col = heat(d / 3.0f * 2.0f);
                    for (int c = 0; c < 3; ++c) h.texels[i * 3 + c] = col[c];
                }
                auto paint = [&](const Mask& m, glm::vec3 col) {
                    for (const glm::ivec2& q : contourPixels(m))
                        for (int c = 0; c < 3; ++c) h.texels[(static_cast<size_t>(q.y) * h.width + q.x) * 3 + c] = col[c];
                };
                paint(p.mask, {1.0f, 0.2f, 0.9f});           // parallax contour: magenta
                if (images.count("displaced")) paint(images["displaced"].mask, {0.2f, 1.0f, 0.3f});  // green
                paint(refImg->mask, {1.0f, 1.0f, 1.0f});     // reference contour: white
                blit(side, static_cast<int>(panels.size()) * pw, h, f);
            }
            std::string png = (fs::path(a->out) / ("side_by_side_" + view.name + ".png")).string();
            if (Status s = saveImage(side, png); !s) return fail(s.error().message);
            // A line per view on stdout as it is done (a log's progress).
            clearProgress();
            std::printf("[%zu/%zu] %s done (reference %zu triangles; %.1f s so far)\n", vi + 1, views.size(), view.name.c_str(),
                        refImg->triangles, msSince(t0) / 1000.0);
            std::fflush(stdout);
        }
        clearProgress();
        report["views"] = rows;
        report["total_ms"] = msSince(t0);
        {
            if (Status s = writeFile((fs::path(a->out) / "report.json").string(), report.dump(2) + "\n"); !s)
                return fail(s.error().message);
            if (Status s = writeFile((fs::path(a->out) / "report.csv").string(), csv); !s) return fail(s.error().message);
        }
        // Summary table.
        std::printf("%-10s %-10s %9s %9s %9s %9s %9s %10s\n", "view", "method", "IoU", "symdiff", "haus px", "haus95",
                    "PSNR dB", "vertices");
        for (const json& v : rows)
            for (const json& m : v["methods"]) {
                const std::string psnr = m["psnr_db"].is_null() ? "n/a" : fmt(m["psnr_db"].get<double>(), 2);
                std::printf("%-10s %-10s %9.5f %9lld %9.2f %9.2f %9s %10zu\n", v["view"].get<std::string>().c_str(),
                            m["method"].get<std::string>().c_str(), m["iou"].get<double>(),
                            static_cast<long long>(m["sym_diff_px"].get<int64_t>()), m["hausdorff_px"].get<double>(),
                            m["hausdorff95_px"].get<double>(), psnr.c_str(), m["vertices"].get<size_t>());
            }
        std::printf("subdisp: wrote %s/report.json, report.csv and %zu side-by-side pictures (%.1f s)\n", a->out.c_str(),
                    views.size(), msSince(t0) / 1000.0);
        // Pictures of an earlier run into the same directory (other views)
        // are not this report's: say so rather than delete a user's files.
        {
            std::set<std::string> ours;
            for (const View& v : views) ours.insert("side_by_side_" + v.name + ".png");
            std::vector<std::string> stale;
            std::error_code dec;
            for (fs::directory_iterator it(a->out, dec), end; !dec && it != end; it.increment(dec)) {
                const std::string name = it->path().filename().string();
                if (name.rfind("side_by_side_", 0) == 0 && it->path().extension() == ".png" && !ours.count(name))
                    stale.push_back(name);
            }
            std::sort(stale.begin(), stale.end());
            if (!stale.empty()) {
                std::string list;
                for (size_t k = 0; k < stale.size() && k < 4; ++k) list += (k ? ", " : "") + stale[k];
                if (stale.size() > 4) list += ", ...";
                warn(a->out + ": " + std::to_string(stale.size()) + " side-by-side picture" + (stale.size() > 1 ? "s" : "") +
                     " from an earlier run, not in this report (" + list + ")");
            }
        }
        return 0;
    };
}

}  // namespace subdisp::cli
