// Internals of the viewer (viewer.cpp: window, frame loop, GPU state;
// viewer_panel.cpp: the ImGui panel and HUD). Not a public interface.
#pragma once

#include <array>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <epoxy/gl.h>

#include "core/pipeline.h"
#include "lod_worker.h"
#include "orbit_camera.h"
#include "render/context.h"
#include "render/gpu_patches.h"
#include "render/offscreen.h"
#include "render/overlays.h"
#include "render/renderer.h"
#include "viewer_options.h"

namespace subdisp::view {

enum class Compare { None, Split, AB };
enum class Heat { None, Rates, Error };

// Everything the panel edits. Plain values: the frame loop reads them.
struct ViewState {
    RenderMode mode = RenderMode::Displaced;
    ParallaxKind parallax = ParallaxKind::Occlusion;
    Compare compare = Compare::None;
    bool abShowsParallax = false;       // A/B: which side is on screen
    // Maps.
    bool albedo = true, specular = true, ao = true, environment = true;
    int normalMap = 0;                  // 0 auto (the mode's default), 1 on, 2 off
    EnvironmentType envType = EnvironmentType::None;
    double heightScale = 0, midlevel = 0;  // double: the scene's values exactly (same LOD as subdisp render)
    float lightAzimuth = 0, lightElevation = 45;  // degrees; direction toward the light
    float exposure = 1;
    bool shadows = true;
    // LOD.
    double tolerance = 1;  // px
    int maxRate = 64;
    int cull = 1;                       // CullMode index: 0 none, 1 reduce, 2 drop
    bool measure = true, preview = true;
    int patchLevel = -1, threads = 0;
    BaseRates baseRates = BaseRates::Adaptive;
    bool freeze = false;
    // Displaced surface drawn by the hardware-tessellation backend (GPU
    // patches of the LOD's cage) instead of the CPU tessellation.
    bool gpuBackend = false;
    float gpuEdgePx = 2;
    // Overlays.
    bool wireframe = false, edges = false, culledTint = false, normals = false, frames = false;
    Heat heat = Heat::None;
    float glyphLength = 0.02f;
    bool showPanel = true;
};

// One surface on the GPU with the CPU build it came from.
struct GpuSurface {
    std::shared_ptr<const SurfaceBuild> build;
    GpuMesh mesh;
    TriangleTint culled;
    GpuLines edges, glyphs;
    Heat valuesShown = Heat::None;      // what mesh's triangle values hold
    bool valuesValid = false;
    bool glyphsValid = false;
    double glyphLength = 0;
    bool glyphTangents = false;
    // What the mesh depends on besides the rates (to skip identical uploads).
    const PreparedScene* scene = nullptr;
    double heightScale = 0, midlevel = 0;
    bool displaced = true;
};

struct JobRecord {
    uint64_t id = 0;
    bool measured = false, incremental = false, uploaded = false;
    double totalMs = 0, displacedMs = 0, undisplacedMs = 0, rateMs = 0, tessMs = 0, measureMs = 0, uploadMs = 0;
    size_t triangles = 0;
    int iterations = 0;
    double maxErrorPx = 0;
    int64_t pointsEvaluated = -1;
};

class Viewer {
public:
    explicit Viewer(const ViewerArgs& args) : args_(args) {}
    int run();

    // viewer_panel.cpp
    void drawPanel();
    bool drawHud();
    void drawHudLines();
    void drawLabels();

private:
    int setup();
    void frame(bool waitForWorker, bool settle);
    bool handleInput(double dt);
    void handleDrop(const std::string& path);
    LodRequest desiredRequest(bool interacting) const;
    void maybeSubmit(bool interacting);
    void integrate(std::unique_ptr<LodResult> res);
    void uploadSurface(GpuSurface& g, std::optional<SurfaceBuild>& b, const LodResult& res, JobRecord& rec);
    Status drawScene(glm::ivec2 fb);
    Status drawView(int x0, int width, int height, bool parallaxSide, bool first);
    const GpuPatches* ensureGpuPatches();
    void refreshValues(GpuSurface& g);
    Status takeScreenshot(const std::string& path);
    bool writeStats();
    void message(const std::string& m, bool error = false);
    Camera viewCamera(int width, int height) const;
    Bounds3 clipBounds() const;
    glm::ivec2 viewSize(glm::ivec2 fb) const;
    const Environment* environment() const;
    bool scriptMode() const { return args_.frames > 0; }
    bool displaces() const;

public:
    // Shared with the panel.
    ViewerArgs args_;
    bool errorShown_ = false;  // message(..., true) was called
    ViewState st_;
    Scene scene_;                                  // as loaded (paths, light, material, ...)
    std::shared_ptr<const PreparedScene> ps_;      // read-only here (see lod_worker.h)
    std::unique_ptr<GLContext> ctx_;
    std::optional<Renderer> renderer_;
    std::optional<OverlayRenderer> overlays_;
    Material material_;
    std::array<std::optional<Environment>, 4> envs_;  // by EnvironmentType
    std::string envSource_[4];                     // what each was loaded from
    std::optional<HeightTexture> heightTex_;
    std::unique_ptr<LodWorker> worker_;
    OrbitCamera orbit_, home_;
    std::optional<Camera> frozen_;
    GpuLines frustum_;
    GpuSurface displacedGpu_, undisplacedGpu_;
    // The GPU backend: the patch table of `cage_` (the cage of the last LOD
    // result, owned by ps_; built on first use, dropped when it changes)
    // and what it drew.
    std::optional<GpuPatches> gpuPatches_;
    const Subdivision* cage_ = nullptr;
    bool gpuFailed_ = false;                       // for this cage: not retried every frame
    int64_t gpuPrimitives_ = -1;
    double gpuBuildMs_ = 0;
    bool gpuDrawn_ = false;                        // the last frame drew the displaced surface with patches
    bool haveSurface_ = false;
    std::optional<LodRequest> lastRequest_;
    std::deque<JobRecord> jobs_;
    std::deque<std::pair<std::string, bool>> messages_;  // text, is error
    std::vector<std::string> drops_;
    std::vector<int> keyPresses_;  // GLFW keys pressed since the last frame (keyCallback)
    bool refreshRequested_ = false;  // the window was exposed (refreshCallback)
    uint64_t idleSkipped_ = 0;       // idle wake-ups that drew nothing
    std::optional<Scene> pendingLoad_;             // the scene the loads submitted so far will give
    int patchLevel_ = 0, patches_ = 0;
    float panelRect_[4] = {0, 0, 0, 0};            // x, y, w, h (pixels, top-left origin)
    float hudRect_[4] = {0, 0, 0, 0};             // zero while the HUD is in the panel
    bool hudInPanel_ = false;                      // the last frame found no room beside the panel
    float hudNoFit_[2] = {-1, -1};                 // room and height where the wrapped HUD was too tall
    // Timing.
    std::array<GLuint, 4> queries_{};
    uint64_t frameIndex_ = 0;
    double gpuMs_ = -1, cpuFrameMs_ = 0, lastUploadMs_ = 0, waitMs_ = 0;
    double sumCpuMs_ = 0, sumGpuMs_ = 0;
    int countCpu_ = 0, countGpu_ = 0;
    bool screenshotRequested_ = false, screenshotFailed_ = false;
    int screenshotCounter_ = 0;
    glm::ivec2 lastFb_{0, 0}, prevFb_{0, 0};
    int quietFrames_ = 0;                          // frames in a row without any change
    glm::ivec2 resizeTo_{0, 0};                    // --resize
    Camera shownDicing_;                           // dicing camera of the meshes on screen
    bool dragging_ = false;
    double baseDiag_ = 1;
};

}  // namespace subdisp::view
