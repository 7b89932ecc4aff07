#include "viewer_options.h"

namespace subdisp::view {

void addViewerOptions(CLI::App& app, ViewerArgs& a) {
    cli::addSceneOptions(app, a.scene);
    cli::addCameraOptions(app, a.camera);
    cli::addLodOptions(app, a.lod);
    app.add_option("--mode", a.mode,
                   "Initial mode: displaced | parallax | normal (normal map only) | flat. Default: the scene's "
                   "render.mode")
        ->check(CLI::IsMember({"displaced", "parallax", "normal", "flat"}));
    app.add_option("--parallax", a.parallax, "Parallax variant: offset | steep | pom (default: the scene's, else pom)")
        ->check(CLI::IsMember({"offset", "steep", "pom"}));
    app.add_option("--compare", a.compare,
                   "Displaced vs parallax: none, split (displaced left, parallax right), ab (Space swaps)")
        ->check(CLI::IsMember({"none", "split", "ab"}));
    app.add_option("--normal-map", a.normalMap, "Normal map on top of the surface normal: auto | on | off")
        ->check(CLI::IsMember({"auto", "on", "off"}));
    app.add_option("--overlay", a.overlays,
                   "Overlays, comma separated: wireframe, rates (per-face rate heatmap), error (measured error "
                   "heatmap), edges (per-edge rate curves), culled (culled-faces tint), normals, frames (normal + "
                   "tangent + bitangent glyphs)")
        ->delimiter(',')
        ->check(CLI::IsMember({"wireframe", "rates", "error", "edges", "culled", "normals", "frames"}));
    app.add_option("--base-rates", a.baseRates,
                   "Undisplaced tessellation for parallax/normal/flat: adaptive (its own rates, as subdisp render) "
                   "or same (the displaced surface's rates, incremental Tessellator)")
        ->check(CLI::IsMember({"adaptive", "same"}));
    app.add_option("--msaa", a.msaa,
                   "Window multisampling samples (default 1 = off: llvmpipe draws 4x about 5x slower; the scene's "
                   "render.msaa is for subdisp render)")
        ->check(CLI::Range(1, 64));  // (as render; the driver may give fewer: a warning)
    app.add_option("--backend", a.backend,
                   "Displaced surface: cpu (the adaptive tessellation, error-bounded; default) or gpu (OpenSubdiv "
                   "patches tessellated and displaced in the tessellation shaders; T toggles)")
        ->check(CLI::IsMember({"cpu", "gpu"}));
    app.add_option("--gpu-edge-px", a.gpuEdgePx,
                   "gpu backend: target length of the tessellated edges in pixels (default 2)")
        ->check(cli::finiteRange(0.25, 256.0));  // (as render and silhouette)
    app.add_flag("--freeze", a.freeze, "Freeze the LOD at the initial camera (the view can move; the frustum is drawn)");
    app.add_flag("--no-preview", a.noPreview,
                 "While the camera moves, still run the full error measurement (default: an unmeasured estimate "
                 "while moving, measured once the camera rests)");
    app.add_option("--env-sphere", a.envSphere, "Also load a sphere (mirror-ball) environment map");
    app.add_option("--env-equirect", a.envEquirect, "Also load an equirectangular environment map");
    app.add_option("--env-cube", a.envCube, "Also load a cube environment map: +X,-X,+Y,-Y,+Z,-Z")
        ->delimiter(',')
        ->expected(6);
    app.add_option("--frames", a.frames,
                   "Scripted mode: draw N frames and exit (the last one waits for the tessellation of its camera; "
                   "one more with the same camera settles the panel and is the screenshot's: the stats count N + 1)")
        ->check(CLI::Range(1, 100000));
    app.add_option("--orbit", a.orbit, "Scripted mode: orbit by DEG degrees of yaw per frame")->check(cli::finiteRange(-360, 360));
    app.add_option("--zoom", a.zoom, "Scripted mode: multiply the camera distance by F per frame (> 1 moves away)")
        ->check(cli::finitePositive(1e3));
    app.add_option("--resize", a.resize, "Scripted mode: resize the window to WxH after the first frame");
    app.add_flag("--sync", a.sync,
                 "Scripted mode: every frame waits for the tessellation of its camera (to measure each camera "
                 "step; without it the worker skips cameras that are already outdated)");
    app.add_option("--screenshot", a.screenshot,
                   "Scripted mode: save the last frame (with the panel) in the format its extension names "
                   "(.png, .jpg, .exr, ...; checked before the first frame)")
        ->check(cli::nonEmpty());
    app.add_option("--stats", a.stats, "Write the final state and timings as JSON when the viewer exits")
        ->check(cli::nonEmpty());
    app.add_option("--screenshot-dir", a.screenshotDir, "Folder for screenshots taken with the P key (default .)");
    app.add_flag("--no-panel", a.noPanel, "Start with the panel and HUD hidden (H shows them)");
    app.add_option("--drop", a.drops, "Handle FILE as if dropped on the window in the first frame (mesh or height map)");
}

}  // namespace subdisp::view
