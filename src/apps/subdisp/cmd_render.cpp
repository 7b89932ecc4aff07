// subdisp render: scene (or mesh + height flags) -> picture, headless (EGL).
// docs/renderer.md describes the modes and conventions.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/input_file.h"
#include "core/io_write.h"
#include "core/lod.h"
#include "core/pipeline.h"
#include "options.h"
#include "render/context.h"
#include "render/debug_values.h"
#include "render/offscreen.h"
#include "render/render_target.h"
#include "render/renderer.h"

namespace subdisp::cli {

namespace {

struct RenderArgs {
    SceneArgs scene;
    CameraArgs camera;
    LodArgs lod;
    std::string mode, parallax, normalMap, out, depth, mask, stats;
    std::optional<int> msaa, baseRate;
    std::optional<double> exposure;
    bool wireframe = false, noBackground = false, noShadows = false;
    std::vector<int> steps;
    std::string backend = "cpu";
    double gpuEdgePx = 2.0;
};

// The mode names of --mode: the four shading modes, then the debug views
// (drawn on the displaced tessellation).
bool modeFromName(const std::string& name, RenderMode& mode, DebugView& debug) {
    debug = DebugView::None;
    if (parseRenderMode(name, mode)) return true;
    if (name != "none" && parseDebugView(name, debug)) {
        mode = RenderMode::Displaced;
        return true;
    }
    return false;
}

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Runner addRender(CLI::App& app) {
    auto a = std::make_shared<RenderArgs>();
    app.footer(
        "Renders headless through EGL (Mesa llvmpipe without a GPU). The displaced modes draw the adaptive "
        "tessellation of the displaced surface; parallax, normal and flat draw the undisplaced surface. "
        "See docs/renderer.md.");
    addSceneOptions(app, a->scene);
    addCameraOptions(app, a->camera);
    addLodOptions(app, a->lod);
    app.add_option("--mode", a->mode,
                   "displaced (displaced tessellation, analytic normals) | parallax (height field traced on the "
                   "undisplaced surface) | normal (normal map only) | flat (no maps) | debug views on the "
                   "displaced tessellation: normals | tangents | uv | rates (tessellation-rate heatmap). "
                   "Default: the scene's render.mode, else displaced")
        ->check(CLI::IsMember({"displaced", "parallax", "normal", "flat", "normals", "tangents", "uv", "rates"}));
    app.add_option("--parallax", a->parallax,
                   "Parallax variant: offset (offset-limited), steep (linear search), pom (occlusion mapping: "
                   "linear search + secant refinement + self-shadowing). Default pom")
        ->check(CLI::IsMember({"offset", "steep", "pom"}));
    app.add_option("--out", a->out, "Output picture: .png (8-bit sRGB) or .exr (linear float)")->required()->check(nonEmpty());
    app.add_option("--msaa", a->msaa, "Multisample anti-aliasing samples (1 = off; default: scene, else 4)")
        ->check(CLI::Range(1, 64));
    app.add_option("--depth", a->depth,
                   "Also write view-space depth (object units along the view axis; 0 = background) as .exr")
        ->check(nonEmpty());
    app.add_option("--mask", a->mask, "Also write the coverage mask (255 = surface; MSAA gives fractions) as .png")
        ->check(nonEmpty());
    app.add_option("--normal-map", a->normalMap,
                   "Normal map on top of the surface's own normal: auto (on in normal mode only), on, off")
        ->check(CLI::IsMember({"auto", "on", "off"}));
    app.add_flag("--wireframe", a->wireframe, "Overlay the triangle edges");
    app.add_flag("--no-background", a->noBackground, "Do not draw the environment behind the surface");
    app.add_flag("--no-shadows", a->noShadows, "POM without self-shadowing");
    app.add_option("--parallax-steps", a->steps,
                   "Parallax linear-search steps MIN,MAX (head-on, grazing; default 8,48)")
        ->delimiter(',')
        ->expected(2);
    app.add_option("--base-rate", a->baseRate,
                   "Undisplaced surface for parallax/normal/flat: uniform rate N per edge (default: adaptive "
                   "with the same tolerance)")
        ->check(CLI::Range(1, 4096));
    app.add_option("--exposure", a->exposure, "Multiplies the linear colour before encoding (default 1)")
        ->check(finitePositive(1e6));
    app.add_option("--stats", a->stats, "Write timings and counts as JSON")->check(nonEmpty());
    app.add_option("--backend", a->backend,
                   "cpu: subdisp's adaptive tessellation (default); gpu: hardware tessellation of OpenSubdiv's\n"
                   "GLSL patches with screen-space factors, displaced in the evaluation shader (modes\n"
                   "displaced, flat, normal, parallax and the normals/tangents/uv views; no wireframe)")
        ->check(CLI::IsMember({"cpu", "gpu"}))
        ->capture_default_str();
    app.add_option("--gpu-edge-px", a->gpuEdgePx, "gpu backend: target tessellated edge length on screen, pixels")
        ->check(finiteRange(0.25, 256.0))
        ->capture_default_str();

    return [a, &app]() -> int {
        auto total0 = std::chrono::steady_clock::now();
        // ---- settings --------------------------------------------------
        std::string outExt = lowerExtension(a->out);
        if (outExt != ".png" && outExt != ".exr")
            return fail(a->out + ": unknown picture format (use .png or .exr)");
        if (!a->depth.empty() && lowerExtension(a->depth) != ".exr")
            return fail(a->depth + ": depth needs a float format (use .exr)");
        if (!a->mask.empty() && lowerExtension(a->mask) != ".png") return fail(a->mask + ": the mask is written as .png");
        auto built = buildScene(a->scene, a->camera);
        if (!built) return fail(built.error().message);
        Scene scene = built.value();
        if (Status s = checkOutputs({{"--out", a->out}, {"--depth", a->depth}, {"--mask", a->mask}, {"--stats", a->stats}},
                                     sceneInputs(scene));
            !s)
            return fail(s.error().message);
        std::string where = scene.path.empty() ? "render" : scene.path;
        std::string modeName = a->mode.empty() ? scene.mode : a->mode;
        RenderSettings rs;
        if (!modeFromName(modeName, rs.mode, rs.debug))
            return fail(where + ": unknown render mode '" + modeName +
                        "' (displaced, parallax, normal, flat, normals, tangents, uv, rates)");
        std::string parallaxName = a->parallax.empty() ? scene.parallax : a->parallax;
        if (!parseParallaxKind(parallaxName, rs.parallax))
            return fail(where + ": unknown parallax variant '" + parallaxName + "' (offset, steep, pom)");
        std::string nm = a->normalMap.empty() ? scene.normalMap : a->normalMap;
        if (nm == "on") rs.normalMap = true;
        if (nm == "off") rs.normalMap = false;
        rs.wireframe = a->wireframe;
        rs.background = !a->noBackground;
        rs.parallaxShadows = scene.parallaxShadows && !a->noShadows;
        rs.exposure = static_cast<float>(a->exposure ? *a->exposure : scene.exposure);
        if (a->steps.size() == 2) {
            if (a->steps[0] < 1 || a->steps[1] < a->steps[0] || a->steps[1] > 1024)
                return fail("--parallax-steps: want 1 <= MIN <= MAX <= 1024");
            rs.minSteps = a->steps[0];
            rs.maxSteps = a->steps[1];
        }
        int msaa = a->msaa ? *a->msaa : std::max(1, scene.msaa);
        const bool gpu = a->backend == "gpu";
        // Flags this mode or backend does not use: said, not silently ignored.
        if (a->baseRate && rs.mode == RenderMode::Displaced)
            warn("--base-rate applies to the undisplaced modes (parallax, normal, flat): ignored in displaced mode");
        if (!a->parallax.empty() && rs.mode != RenderMode::Parallax)
            warn("--parallax applies to parallax mode: ignored in " + std::string(renderModeName(rs.mode)) + " mode");
        if (app.count("--gpu-edge-px") && !gpu) warn("--gpu-edge-px applies to --backend gpu: ignored on the cpu backend");
        if (gpu && (rs.wireframe || rs.debug == DebugView::Rates))
            return fail("--backend gpu: no wireframe or rates view (the triangles are the GPU's)");
        rs.tessEdgePx = static_cast<float>(a->gpuEdgePx);
        rs.countPrimitives = gpu;

        // ---- GL context, shaders (fail before the slow work) -------------
        auto ctx = createHeadlessContext();
        if (!ctx) return fail("cannot create a headless OpenGL context: " + ctx.error().message);
        auto renderer = Renderer::create();
        if (!renderer) return fail(renderer.error().message);

        // ---- scene: mesh, height map, textures --------------------------
        auto prepared = prepareScene(scene);
        if (!prepared) return fail(prepared.error().message);
        PreparedScene& ps = prepared.value();
        for (const auto& w : ps.warnings) warn(w);
        if (rs.mode == RenderMode::Parallax && !ps.height)
            return fail(where + ": parallax mode needs a height map (give --height FILE or a scene with height.map)");
        auto assets = SceneAssets::load(ps);
        if (!assets) return fail(assets.error().message);
        auto cam = sceneCamera(ps);
        if (!cam) return fail(cam.error().message);
        LodOptions lo = lodOptions(a->lod, ps.scene);
        bool displacedGeometry = rs.mode == RenderMode::Displaced;
        bool uniform = !displacedGeometry && a->baseRate;
        auto tess0 = std::chrono::steady_clock::now();
        // As `subdisp tessellate`: adaptive rates per patch of a refined cage
        // (the same limit surface, finer rate granularity).
        int level = uniform ? 0 : (lo.patchLevel >= 0 ? lo.patchLevel : autoPatchLevel(*ps.subdivision));
        auto patches = ps.patches(level);
        if (!patches) return fail(patches.error().message);
        const Subdivision& sd = *patches.value();
        AdaptiveResult geo;
        std::optional<GpuPatches> gpuPatches;
        if (gpu) {
            auto g = GpuPatches::create(sd);
            if (!g) return fail(where + ": " + g.error().message);
            gpuPatches = std::move(g.value());
        } else if (!uniform) {
            geo = tessellateAdaptive(sd, displacedGeometry ? ps.displacement() : Displacement{}, cam.value(), lo);
            warnLodResult(geo, lo.tolerancePx);
        } else {
            geo.rates = uniformRates(sd, *a->baseRate);
            TessOptions to;
            to.threads = lo.threads;
            to.memoryLimitBytes = lo.memoryLimitBytes;
            to.callerBytesPerTriangle = kUploadBytesPerTriangle;  // refused before the work, not at the upload
            try {
                geo.mesh = tessellate(sd, geo.rates, Displacement{}, to);
            } catch (const TessellationTooLarge& e) {
                return fail(scene.mesh + ": --base-rate " + std::to_string(*a->baseRate) + " is too fine: " + e.detail +
                            (e.memory ? " (lower --base-rate or raise --memory-limit)" : " (lower --base-rate)"));
            }
        }
        double tessMs = msSince(tess0);
        if (!allFinite(geo.mesh)) return fail(scene.mesh + ": tessellation produced non-finite values or a non-positive UV scale");

        // ---- draw ----------------------------------------------------------
        auto mesh = GpuMesh::upload(geo.mesh);
        if (!mesh) return fail(mesh.error().message);
        if (rs.debug == DebugView::Rates) {
            TriangleValues tv = rateValues(sd, geo.rates, geo.mesh, lo.maxRate);
            if (Status s = mesh->setTriangleValues(tv.values); !s) return fail(s.error().message);
            rs.rateMin = tv.min;
            rs.rateMax = tv.max;
        }
        DrawInputs in;
        in.mesh = &mesh.value();
        in.patches = gpu ? &*gpuPatches : nullptr;
        in.material = &assets->material;
        in.environment = &assets->environment;
        in.height = assets->height ? &*assets->height : nullptr;
        in.camera = cam.value();
        in.lights = Lights::fromScene(ps.scene.light);
        OffscreenOptions oo;
        oo.width = cam->width;
        oo.height = cam->height;
        oo.samples = msaa;
        oo.depth = !a->depth.empty();
        oo.coverage = true;  // for --mask, and to tell an empty image
        auto images = renderOffscreen(renderer.value(), in, rs, oo);
        if (!images) return fail(images.error().message);
        warnMsaa(msaa, images->samples);

        // An image with no surface in it is almost always a mistake (a
        // camera looking away, a height scale that throws the surface out of
        // view): said, not an error, since an empty view is a valid render.
        if (std::none_of(images->coverage.texels.begin(), images->coverage.texels.end(), [](float c) { return c > 0; })) {
            std::string hint = "the camera's position and direction";
            if (displacedGeometry && ps.height)
                hint += ", and the height scale (" + formatNumber(ps.scene.height.scale) + ")";
            warn(a->out + ": the surface covers no pixel of the image; check " + hint);
        }

        // ---- output --------------------------------------------------------
        bool data = rs.debug != DebugView::None;
        Image color;
        if (outExt == ".exr") {
            color = images->color;
            color.channels = 3;
            color.texels.resize(static_cast<size_t>(color.width) * color.height * 3);
            float k = data ? 1.0f : rs.exposure;
            for (size_t p = 0; p < color.texels.size() / 3; ++p)
                for (int c = 0; c < 3; ++c) color.texels[p * 3 + c] = images->color.texels[p * 4 + c] * k;
        } else {
            color = toDisplay(images->color, !data, rs.exposure);
        }
        if (Status s = saveImage(color, a->out); !s) return fail(s.error().message);
        if (!a->depth.empty())
            if (Status s = saveImage(images->depth, a->depth); !s) return fail(s.error().message);
        if (!a->mask.empty())
            if (Status s = saveImage(images->coverage, a->mask); !s) return fail(s.error().message);

        double totalMs = msSince(total0);
        std::string modeLabel = rs.debug != DebugView::None ? debugViewName(rs.debug)
                                : rs.mode == RenderMode::Parallax
                                    ? std::string("parallax/") + parallaxKindName(rs.parallax)
                                    : renderModeName(rs.mode);
        const size_t triangles =
            gpu ? static_cast<size_t>(std::max<int64_t>(0, renderer->lastPrimitives())) : geo.mesh.numTriangles();
        std::printf("render %s %dx%d msaa %d: %zu triangles, tessellate %.0f ms, draw %.0f ms, total %.0f ms -> %s%s\n",
                    modeLabel.c_str(), oo.width, oo.height, images->samples, triangles, tessMs, images->drawMs, totalMs,
                    a->out.c_str(), gpu ? " (gpu backend: tessellated while drawing)" : "");
        if (!a->stats.empty()) {
            nlohmann::json j;
            j["scene"] = scene.path;
            j["mesh"] = scene.mesh;
            j["mode"] = modeLabel;
            j["width"] = oo.width;
            j["height"] = oo.height;
            j["msaa"] = images->samples;
            j["patch_level"] = sd.patchLevel();
            j["backend"] = a->backend;
            // (The gpu backend tessellates while drawing: no vertex count, and
            // its triangles are the primitives the GPU generated.)
            if (gpu) j["vertices"] = nullptr;
            else j["vertices"] = geo.mesh.numVertices();
            j["triangles"] = triangles;
            j["tessellate_ms"] = tessMs;
            j["draw_ms"] = images->drawMs;
            j["total_ms"] = totalMs;
            j["gl_renderer"] = (*ctx)->info().renderer;
            j["out"] = a->out;
            if (Status s = writeFile(a->stats, j.dump(2) + "\n"); !s) return fail(s.error().message);
        }
        return 0;
    };
}

}  // namespace subdisp::cli
