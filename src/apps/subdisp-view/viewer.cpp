#include "viewer.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#include <epoxy/gl.h>
// After epoxy: GLFW must not include a GL header of its own.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <imgui.h>
#include <nlohmann/json.hpp>

#include "core/image.h"
#include "core/io_write.h"
#include "core/parse_number.h"
#include "scene_edit.h"
#include "viewer_impl.h"

namespace subdisp::view {

int fail(const std::string& message) {
    std::fprintf(stderr, "subdisp-view: %s\n", message.c_str());
    return 1;
}

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// Files dropped on the window, collected by the GLFW callback (main thread,
// inside glfwPollEvents) and handled by the frame loop.
std::vector<std::string>* g_dropped = nullptr;
void dropCallback(GLFWwindow*, int count, const char** paths) {
    if (!g_dropped) return;
    for (int i = 0; i < count; ++i)
        if (paths[i]) g_dropped->push_back(paths[i]);
}

// Key presses, in order, as GLFW delivers them (installed before Dear
// ImGui's backend, which calls it first): Dear ImGui 1.86 (Debian's) sees
// only the state at a frame's start, so a tap that went down and up within
// one slow frame (120-250 ms on llvmpipe's GPU path) was lost.
std::vector<int>* g_keyPresses = nullptr;
void keyCallback(GLFWwindow*, int key, int /*scancode*/, int action, int /*mods*/) {
    if (g_keyPresses && action == GLFW_PRESS) g_keyPresses->push_back(key);
}
// The window needs its contents again (exposed, resized): an idle frame is
// drawn, not skipped.
bool* g_refresh = nullptr;
void refreshCallback(GLFWwindow*) {
    if (g_refresh) *g_refresh = true;
}

bool sameCamera(const Camera& a, const Camera& b) {
    return a.eye == b.eye && a.target == b.target && a.up == b.up && a.fovyDeg == b.fovyDeg && a.width == b.width &&
           a.height == b.height;
}

bool sameRequest(const LodRequest& a, const LodRequest& b) {
    const LodOptions &x = a.lod, &y = b.lod;
    return sameCamera(a.camera, b.camera) && x.tolerancePx == y.tolerancePx && x.maxRate == y.maxRate &&
           x.cull == y.cull && x.threads == y.threads && x.maxIterations == y.maxIterations && x.measure == y.measure &&
           x.patchLevel == y.patchLevel && a.heightScale == b.heightScale && a.midlevel == b.midlevel &&
           a.displaced == b.displaced && a.undisplaced == b.undisplaced && a.baseRates == b.baseRates &&
           a.edgeSegments == b.edgeSegments;
}

bool sameRates(const TessRates& a, const TessRates& b) {
    return a.edge == b.edge && a.inner == b.inner && a.drop == b.drop;
}

EnvironmentType envTypeOf(const std::string& t) {
    if (t == "sphere") return EnvironmentType::Sphere;
    if (t == "cube") return EnvironmentType::Cube;
    if (t == "equirect") return EnvironmentType::Equirect;
    return EnvironmentType::None;
}

nlohmann::json vec3(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

}  // namespace

// ---- setup ------------------------------------------------------------------

bool Viewer::displaces() const { return ps_ && ps_->height && st_.heightScale != 0.0; }

Bounds3 Viewer::clipBounds() const {
    Bounds3 b = ps_->controlBounds;
    Displacement d;
    d.map = ps_->height.get();
    d.scale = st_.heightScale;
    d.midlevel = st_.midlevel;
    double off = d.active() ? d.maxAbsOffset() : 0.0;
    b.lo -= glm::dvec3(off);
    b.hi += glm::dvec3(off);
    return b;
}

glm::ivec2 Viewer::viewSize(glm::ivec2 fb) const {
    glm::ivec2 v = glm::max(fb, glm::ivec2(1));
    if (st_.compare == Compare::Split) v.x = std::max(1, v.x / 2);
    return v;
}

Camera Viewer::viewCamera(int width, int height) const {
    return orbit_.camera(width, height, clipBounds(), &ps_->controlBounds);
}

const Environment* Viewer::environment() const {
    if (!st_.environment) return nullptr;
    const auto& e = envs_[static_cast<int>(st_.envType)];
    return e ? &*e : nullptr;
}

void Viewer::message(const std::string& m, bool error) {
    messages_.emplace_back(m, error);
    while (messages_.size() > 8) messages_.pop_front();
    if (error) std::fprintf(stderr, "subdisp-view: %s\n", m.c_str());
    errorShown_ |= error;
}

int Viewer::setup() {
    auto built = cli::buildScene(args_.scene, args_.camera);
    if (!built) return fail(built.error().message);
    scene_ = built.value();
    std::vector<cli::NamedPath> inputs = cli::sceneInputs(scene_);
    inputs.push_back({"the --env-sphere map", args_.envSphere});
    inputs.push_back({"the --env-equirect map", args_.envEquirect});
    for (const std::string& face : args_.envCube) inputs.push_back({"an --env-cube face", face});
    if (Status s = cli::checkOutputs({{"--screenshot", args_.screenshot}, {"--stats", args_.stats}}, inputs); !s)
        return fail(s.error().message);
    if (!args_.screenshot.empty())
        if (Status s = checkImageWritable(args_.screenshot); !s) return fail(s.error().message);
    // (fail() says "subdisp-view: "; a scene file's messages name it.)
    const std::string where = scene_.path.empty() ? std::string() : scene_.path + ": ";
    const bool modeFromFlag = !args_.mode.empty();
    const std::string modeName = modeFromFlag ? args_.mode : scene_.mode;
    if (!modeName.empty() && !parseRenderMode(modeName, st_.mode)) {
        // A scene's render.mode may name one of render's debug views: the
        // rate heat map is an overlay here; the others are not in the viewer.
        DebugView dv = DebugView::None;
        if (modeFromFlag || modeName == "none" || !parseDebugView(modeName, dv))
            return fail((modeFromFlag ? std::string() : where) + "unknown render mode '" + modeName +
                        "' (displaced, parallax, normal, flat)");
        st_.mode = RenderMode::Displaced;
        if (dv == DebugView::Rates) st_.heat = Heat::Rates;
        else
            std::fprintf(stderr, "subdisp-view: warning: %srender mode '%s' is one of render's debug views, not the "
                                 "viewer's: showing displaced\n", where.c_str(), modeName.c_str());
    }
    std::string pk = args_.parallax.empty() ? scene_.parallax : args_.parallax;
    if (!parseParallaxKind(pk, st_.parallax))
        return fail(where + "unknown parallax variant '" + pk + "' (offset, steep, pom)");
    std::string nm = args_.normalMap.empty() ? scene_.normalMap : args_.normalMap;
    st_.normalMap = nm == "on" ? 1 : nm == "off" ? 2 : 0;
    st_.compare = args_.compare == "split" ? Compare::Split : args_.compare == "ab" ? Compare::AB : Compare::None;
    st_.baseRates = args_.baseRates == "same" ? BaseRates::SameAsDisplaced : BaseRates::Adaptive;
    for (const std::string& o : args_.overlays) {
        if (o == "wireframe") st_.wireframe = true;
        if (o == "rates") st_.heat = Heat::Rates;
        if (o == "error") st_.heat = Heat::Error;
        if (o == "edges") st_.edges = true;
        if (o == "culled") st_.culledTint = true;
        if (o == "normals") st_.normals = true;
        if (o == "frames") st_.frames = true;
    }
    st_.freeze = args_.freeze;
    st_.gpuBackend = args_.backend == "gpu";
    st_.gpuEdgePx = static_cast<float>(args_.gpuEdgePx);
    st_.preview = !args_.noPreview;
    st_.showPanel = !args_.noPanel;
    LodOptions lo = cli::lodOptions(args_.lod, scene_);
    st_.tolerance = lo.tolerancePx;
    st_.maxRate = lo.maxRate;
    st_.cull = static_cast<int>(lo.cull);
    st_.measure = lo.measure;
    st_.patchLevel = lo.patchLevel;
    st_.threads = lo.threads;
    st_.heightScale = scene_.height.scale;
    st_.midlevel = scene_.height.midlevel;
    st_.exposure = static_cast<float>(scene_.exposure);
    st_.shadows = scene_.parallaxShadows;
    glm::dvec3 ld = scene_.light.direction;
    if (glm::length(ld) > 0) {
        ld = glm::normalize(ld);
        st_.lightElevation = static_cast<float>(glm::degrees(std::asin(std::clamp(ld.y, -1.0, 1.0))));
        st_.lightAzimuth = static_cast<float>(glm::degrees(std::atan2(ld.x, ld.z)));
    }

    // The scene before the window: a bad file is one line, display or not.
    auto prepared = prepareScene(scene_);
    if (!prepared) return fail(prepared.error().message);
    ps_ = std::make_shared<const PreparedScene>(std::move(prepared.value()));
    for (const auto& w : ps_->warnings) std::fprintf(stderr, "subdisp-view: warning: %s\n", w.c_str());
    auto cam = sceneCamera(*ps_);
    if (!cam) return fail(cam.error().message);
    if (st_.mode == RenderMode::Parallax && !ps_->height)
        return fail(where + "parallax mode needs a height map (give --height FILE or a scene with height.map)");
    baseDiag_ = std::max(ps_->controlBounds.diagonal(), 1e-9);

    // ---- window, GL ----
    WindowOptions wo;
    wo.title = "subdisp-view - " + (scene_.path.empty() ? scene_.mesh : scene_.path);
    wo.width = scene_.width;
    wo.height = scene_.height_px;
    // Not the scene's render.msaa (that is for offscreen pictures): llvmpipe
    // draws a 4x MSAA window about 5x slower (docs/viewer.md).
    int msaa = args_.msaa ? *args_.msaa : 1;
    wo.samples = msaa > 1 ? msaa : 0;
    wo.vsync = !scriptMode();
    auto ctx = createWindowContext(wo);
    if (!ctx)
        return fail("cannot open a window: " + ctx.error().message +
                    "; without a display, render pictures headless with `subdisp render --scene FILE --out "
                    "picture.png`");
    ctx_ = std::move(ctx.value());
    if (msaa > 1) {  // (the window system gives what it has: llvmpipe at most 4, and 4 for 2 or 3)
        GLint got = 0;
        glGetIntegerv(GL_SAMPLES, &got);
        if (got != msaa)
            std::fprintf(stderr, "subdisp-view: warning: --msaa %d: the window has %d samples\n", msaa, std::max(1, got));
    }
    auto r = Renderer::create();
    if (!r) return fail(r.error().message);
    renderer_ = std::move(r.value());
    auto o = OverlayRenderer::create();
    if (!o) return fail(o.error().message);
    overlays_ = std::move(o.value());

    // ---- textures: what the scene names, plus --env-* ----
    auto mat = Material::load(scene_.material);
    if (!mat) return fail(mat.error().message);
    material_ = std::move(mat.value());
    auto addEnv = [&](const SceneEnvironment& se, const std::string& source) -> Status {
        auto e = Environment::load(se);
        if (!e) return e.error();
        int t = static_cast<int>(e->type);
        envs_[t] = std::move(e.value());
        envSource_[t] = source;
        return okStatus();
    };
    if (envTypeOf(scene_.environment.type) != EnvironmentType::None) {
        std::string src = scene_.environment.type == "cube" ? std::filesystem::path(scene_.environment.faces[0])
                                                                   .parent_path()
                                                                   .filename()
                                                                   .string()
                                                            : std::filesystem::path(scene_.environment.file)
                                                                  .filename()
                                                                  .string();
        if (Status s = addEnv(scene_.environment, "scene: " + src); !s) return fail(s.error().message);
        st_.envType = envTypeOf(scene_.environment.type);
    }
    auto extra = [&](const std::string& type, const std::string& file, const std::vector<std::string>& faces) {
        SceneEnvironment se = scene_.environment;
        se.type = type;
        se.file = file;
        for (size_t k = 0; k < faces.size() && k < 6; ++k) se.faces[k] = faces[k];
        return addEnv(se, std::filesystem::path(file.empty() ? faces[0] : file).filename().string());
    };
    if (!args_.envSphere.empty())
        if (Status s = extra("sphere", args_.envSphere, {}); !s) return fail(s.error().message);
    if (!args_.envEquirect.empty())
        if (Status s = extra("equirect", args_.envEquirect, {}); !s) return fail(s.error().message);
    if (args_.envCube.size() == 6)
        if (Status s = extra("cube", "", args_.envCube); !s) return fail(s.error().message);
    if (st_.envType == EnvironmentType::None)
        for (EnvironmentType t : {EnvironmentType::Cube, EnvironmentType::Equirect, EnvironmentType::Sphere})
            if (envs_[static_cast<int>(t)]) {
                st_.envType = t;
                break;
            }
    if (ps_->height) {
        auto h = HeightTexture::create(*ps_->height, st_.heightScale, st_.midlevel);
        if (!h) return fail(makeError(scene_.height.map, h.error().message).message);
        heightTex_ = std::move(h.value());
    }

    // ---- camera, worker, UI ----
    orbit_ = OrbitCamera::fromCamera(cam.value());
    orbit_.setDistanceLimits(baseDiag_ * 1e-3, baseDiag_ * 1e3);
    home_ = orbit_;
    worker_ = std::make_unique<LodWorker>(ps_);

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // no imgui.ini in the working directory
    ImGui::StyleColorsDark();
    ImGui::GetStyle().WindowRounding = 0;
    g_keyPresses = &keyPresses_;
    glfwSetKeyCallback(ctx_->window(), keyCallback);  // (before the backend, which chains to it)
    g_refresh = &refreshRequested_;
    glfwSetWindowRefreshCallback(ctx_->window(), refreshCallback);
    if (!ImGui_ImplGlfw_InitForOpenGL(ctx_->window(), true) || !ImGui_ImplOpenGL3_Init("#version 450"))
        return fail("Dear ImGui: cannot initialise the GLFW / OpenGL 3 backends");
    g_dropped = &drops_;
    glfwSetDropCallback(ctx_->window(), dropCallback);
    glCreateQueries(GL_TIME_ELAPSED, static_cast<GLsizei>(queries_.size()), queries_.data());
    for (const std::string& d : args_.drops) drops_.push_back(d);
    if (!args_.resize.empty()) {
        long long w = 0, h = 0;
        if (!parseSize(args_.resize, w, h) || w <= 0 || h <= 0 || w > 16384 || h > 16384)
            return fail("--resize '" + args_.resize + "' is not WxH in 1..16384 (e.g. 640x360)");
        resizeTo_ = {static_cast<int>(w), static_cast<int>(h)};
    }
    return 0;
}

// ---- the frame loop -----------------------------------------------------------

int Viewer::run() {
    if (int rc = setup(); rc != 0 || !ctx_) {
        worker_.reset();
        return rc ? rc : 1;
    }
    int rc = 0;
    auto last = Clock::now();
    double prevWaitMs = 0;
    for (uint64_t n = 0;; ++n) {
        if (glfwWindowShouldClose(ctx_->window())) break;
        bool lastFrame = scriptMode() && n + 1 >= static_cast<uint64_t>(args_.frames);
        auto t0 = Clock::now();
        frame(lastFrame || (scriptMode() && args_.sync), false);
        // Frame time: from one frame's start to the next's, less the time
        // spent waiting for the worker (scripted --sync and the last frame).
        if (n > 0) {
            cpuFrameMs_ = std::chrono::duration<double, std::milli>(t0 - last).count() - prevWaitMs;
            sumCpuMs_ += cpuFrameMs_;
            ++countCpu_;
        }
        prevWaitMs = waitMs_;
        last = t0;
        // Scripted: one more frame with the same camera once the last result
        // is in, so the panel and HUD (sized from the previous frame's
        // contents) have settled, and the screenshot is taken of that frame.
        if (lastFrame) {
            t0 = Clock::now();
            frame(false, true);
            cpuFrameMs_ = msSince(t0);  // includes the screenshot's readback and PNG
            break;
        }
    }
    // The last frame's GPU time (blocking read: we are done).
    if (frameIndex_ > 0) {
        glFinish();
        GLuint q = queries_[(frameIndex_ - 1) % queries_.size()];
        GLuint64 ns = 0;
        glGetQueryObjectui64v(q, GL_QUERY_RESULT, &ns);
        gpuMs_ = ns * 1e-6;
        sumGpuMs_ += gpuMs_;
        ++countGpu_;
    }
    if (scriptMode() && !args_.screenshot.empty() && !haveSurface_) {
        std::string why = messages_.empty() ? "no tessellation finished" : messages_.back().first;
        rc = fail("no surface to show in the screenshot: " + why);
    }
    if (screenshotFailed_) rc = 1;
    // A scripted run that met an error (a dropped file that does not load,
    // a failed tessellation) has not done what it was asked.
    if (scriptMode() && errorShown_) rc = 1;
    if (!args_.stats.empty() && !writeStats()) rc = 1;

    worker_.reset();
    displacedGpu_ = {};
    undisplacedGpu_ = {};
    gpuPatches_.reset();
    frustum_ = {};
    renderer_.reset();
    overlays_.reset();
    material_ = {};
    for (auto& e : envs_) e.reset();
    heightTex_.reset();
    glDeleteQueries(static_cast<GLsizei>(queries_.size()), queries_.data());
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    g_dropped = nullptr;
    g_keyPresses = nullptr;
    g_refresh = nullptr;
    ctx_.reset();
    return rc;
}

void Viewer::frame(bool waitForWorker, bool settle) {
    // Idle (nothing moved, nothing new for a few frames): sleep until an
    // event instead of redrawing, which on llvmpipe would take the CPU the
    // LOD worker needs. A finished tessellation wakes us within 0.1 s.
    if (quietFrames_ >= 3 && !scriptMode()) glfwWaitEventsTimeout(worker_->busy() ? 0.1 : 0.5);
    else glfwPollEvents();
    const bool keysPressed = !keyPresses_.empty();
    bool changed = !drops_.empty();
    std::vector<std::string> dropped;
    dropped.swap(drops_);
    for (const std::string& d : dropped) handleDrop(d);

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    bool interacting = handleInput(ImGui::GetIO().DeltaTime);
    if (scriptMode() && frameIndex_ == 1 && resizeTo_.x > 0) glfwSetWindowSize(ctx_->window(), resizeTo_.x, resizeTo_.y);
    if (scriptMode() && !settle) {
        if (args_.orbit != 0) orbit_.orbit(args_.orbit, 0);
        if (args_.zoom != 1) orbit_.zoom(args_.zoom);
    }

    glm::ivec2 fb = ctx_->framebufferSize();
    if (fb.x <= 0 || fb.y <= 0) {  // minimised
        ImGui::Render();
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
        return;
    }
    lastFb_ = fb;
    if (st_.freeze && !frozen_) {
        glm::ivec2 v = viewSize(fb);
        frozen_ = lastRequest_ ? lastRequest_->camera : viewCamera(v.x, v.y);
        Camera c = *frozen_;
        c.fitClipPlanes(clipBounds(), &ps_->controlBounds);
        LineSet f = frustumLines(c, c.znear, c.zfar, glm::vec4(1.0f, 0.85f, 0.2f, 1.0f));
        if (auto g = GpuLines::upload(f.points, f.colors)) frustum_ = std::move(g.value());
        else message(g.error().message, true);
    } else if (!st_.freeze && frozen_) {
        frozen_.reset();
    }
    if (heightTex_) {
        heightTex_->scale = static_cast<float>(st_.heightScale);
        heightTex_->midlevel = static_cast<float>(st_.midlevel);
    }
    // A slider being dragged (tolerance, height scale, ...) counts as
    // interaction too: previews while it moves, measured when released.
    maybeSubmit(interacting || ImGui::IsAnyItemActive());
    auto w0 = Clock::now();
    if (waitForWorker && !worker_->waitIdle(600000.0)) message("the tessellation did not finish in 10 minutes", true);
    waitMs_ = waitForWorker ? msSince(w0) : 0.0;
    if (auto res = worker_->take()) {
        integrate(std::move(res));
        changed = true;
    }
    changed = changed || interacting || ImGui::IsAnyItemActive() || screenshotRequested_ || fb != prevFb_;
    quietFrames_ = changed ? 0 : quietFrames_ + 1;
    prevFb_ = fb;
    // Idle: nothing changed for a few frames, no key, no mouse movement or
    // button (the panel's hover and clicks), no tessellation on its way, the
    // window not exposed: the frame is not drawn (the last one stays on
    // screen). A redraw every 0.5 s took half a core on llvmpipe.
    const ImGuiIO& io = ImGui::GetIO();
    const bool mouseActive = io.MouseDelta.x != 0 || io.MouseDelta.y != 0 || io.MouseWheel != 0 ||
                             ImGui::IsAnyMouseDown();
    if (!scriptMode() && quietFrames_ > 3 && !keysPressed && !mouseActive && !refreshRequested_ &&
        !worker_->busy()) {
        ImGui::EndFrame();
        ++idleSkipped_;
        return;
    }
    refreshRequested_ = false;

    if (Status s = drawScene(fb); !s) message(s.error().message, true);
    if (st_.showPanel) {
        drawPanel();
        hudInPanel_ = !drawHud();
    }
    drawLabels();
    ImGui::Render();
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, fb.x, fb.y);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (screenshotRequested_) {
        screenshotRequested_ = false;
        char name[64];
        std::snprintf(name, sizeof name, "subdisp-view-%03d.png", ++screenshotCounter_);
        std::string path = (std::filesystem::path(args_.screenshotDir) / name).string();
        if (Status s = takeScreenshot(path); !s) message(s.error().message, true);
        else message("saved " + path);
    }
    if (settle && !args_.screenshot.empty())
        if (Status s = takeScreenshot(args_.screenshot); !s) {
            message(s.error().message, true);
            screenshotFailed_ = true;
        }
    ctx_->swapBuffers();
}

// Mouse: left drag orbits, right / middle (or shift + left) drag pans, the
// wheel zooms. Keys in docs/viewer.md. True while the camera is being moved.
bool Viewer::handleInput(double dt) {
    ImGuiIO& io = ImGui::GetIO();
    bool moved = false;
    glm::ivec2 v = viewSize(lastFb_);
    if (!io.WantCaptureMouse) {
        ImVec2 d = io.MouseDelta;
        bool haveDelta = std::isfinite(d.x) && std::isfinite(d.y) && (d.x != 0 || d.y != 0);
        bool orbitDrag = ImGui::IsMouseDown(0) && !io.KeyShift;
        bool panDrag = ImGui::IsMouseDown(1) || ImGui::IsMouseDown(2) || (ImGui::IsMouseDown(0) && io.KeyShift);
        if (haveDelta && orbitDrag) {
            orbit_.orbit(-0.3 * d.x, 0.3 * d.y);
            moved = true;
        } else if (haveDelta && panDrag) {
            orbit_.pan(d.x, d.y, v.y);
            moved = true;
        }
        if (io.MouseWheel != 0) {
            orbit_.zoom(std::pow(0.9, io.MouseWheel));
            moved = true;
        }
        dragging_ = orbitDrag || panDrag;
    }
    // This frame's presses (every tap counts once, however short).
    std::vector<int> presses;
    presses.swap(keyPresses_);
    if (!io.WantCaptureKeyboard) {
        double step = 90.0 * std::min(dt, 0.1);  // degrees per second of key hold
        double px = 400.0 * std::min(dt, 0.1);
        auto held = [](int k) { return ImGui::IsKeyDown(k); };
        if (io.KeyShift) {
            double dx = (held(GLFW_KEY_RIGHT) ? 1 : 0) - (held(GLFW_KEY_LEFT) ? 1 : 0);
            double dy = (held(GLFW_KEY_DOWN) ? 1 : 0) - (held(GLFW_KEY_UP) ? 1 : 0);
            if (dx != 0 || dy != 0) orbit_.pan(dx * px, dy * px, v.y), moved = true;
        } else {
            double dyaw = (held(GLFW_KEY_LEFT) ? 1 : 0) - (held(GLFW_KEY_RIGHT) ? 1 : 0);
            double dpitch = (held(GLFW_KEY_DOWN) ? 1 : 0) - (held(GLFW_KEY_UP) ? 1 : 0);
            if (dyaw != 0 || dpitch != 0) orbit_.orbit(dyaw * step, dpitch * step), moved = true;
        }
        double z = 1.0 + 1.5 * std::min(dt, 0.1);
        if (held(GLFW_KEY_W) || held(GLFW_KEY_PAGE_UP) || held(GLFW_KEY_EQUAL) || held(GLFW_KEY_KP_ADD))
            orbit_.zoom(1.0 / z), moved = true;
        if (held(GLFW_KEY_S) || held(GLFW_KEY_PAGE_DOWN) || held(GLFW_KEY_MINUS) || held(GLFW_KEY_KP_SUBTRACT))
            orbit_.zoom(z), moved = true;
        for (int key : presses) {  // one toggle per press, in order
            auto pressed = [key](int k) { return key == k; };
            if (pressed(GLFW_KEY_R)) orbit_ = home_;
            if (pressed(GLFW_KEY_F)) orbit_.fit(clipBounds(), static_cast<double>(v.x) / v.y);
            if (pressed(GLFW_KEY_L)) st_.freeze = !st_.freeze;
            if (pressed(GLFW_KEY_SPACE)) {
                if (st_.compare != Compare::AB) st_.compare = Compare::AB;
                else st_.abShowsParallax = !st_.abShowsParallax;
            }
            if (pressed(GLFW_KEY_B))
                st_.compare = st_.compare == Compare::None ? Compare::Split
                              : st_.compare == Compare::Split ? Compare::AB
                                                              : Compare::None;
            if (pressed(GLFW_KEY_1)) st_.mode = RenderMode::Displaced;
            if (pressed(GLFW_KEY_2) && heightTex_) st_.mode = RenderMode::Parallax;
            if (pressed(GLFW_KEY_3)) st_.mode = RenderMode::NormalMap;
            if (pressed(GLFW_KEY_4)) st_.mode = RenderMode::Flat;
            if (pressed(GLFW_KEY_G)) st_.wireframe = !st_.wireframe;
            if (pressed(GLFW_KEY_T)) st_.gpuBackend = !st_.gpuBackend;
            if (pressed(GLFW_KEY_M))
                st_.heat = st_.heat == Heat::None ? Heat::Rates : st_.heat == Heat::Rates ? Heat::Error : Heat::None;
            if (pressed(GLFW_KEY_E)) st_.edges = !st_.edges;
            if (pressed(GLFW_KEY_C)) st_.culledTint = !st_.culledTint;
            if (pressed(GLFW_KEY_N)) st_.normals = !st_.normals;
            if (pressed(GLFW_KEY_H) || pressed(GLFW_KEY_TAB)) st_.showPanel = !st_.showPanel;
            if (pressed(GLFW_KEY_P) || pressed(GLFW_KEY_F12)) screenshotRequested_ = true;
            if (pressed(GLFW_KEY_ESCAPE) || pressed(GLFW_KEY_Q)) glfwSetWindowShouldClose(ctx_->window(), GLFW_TRUE);
        }
    }
    return moved || dragging_;
}

void Viewer::handleDrop(const std::string& path) {
    // On top of a load still on its way: a mesh and a height map dropped
    // together both apply.
    Scene current = pendingLoad_ ? *pendingLoad_ : scene_;
    if (!pendingLoad_) {
        current.height.scale = st_.heightScale;
        current.height.midlevel = st_.midlevel;
    }
    auto s = sceneWithDrop(current, path, ps_->controlBounds);
    if (!s) {
        message(s.error().message, true);
        return;
    }
    LodRequest r = desiredRequest(false);
    r.heightScale = s->height.scale;
    r.midlevel = s->height.midlevel;
    r.load = s.value();
    pendingLoad_ = s.value();
    lastRequest_ = r;
    lastRequest_->load.reset();
    worker_->submit(std::move(r));
    message("loading " + std::filesystem::path(path).filename().string() + " ...");
}

LodRequest Viewer::desiredRequest(bool interacting) const {
    LodRequest r;
    glm::ivec2 v = viewSize(lastFb_);
    r.camera = frozen_ ? *frozen_ : viewCamera(v.x, v.y);
    r.lod = cli::lodOptions(args_.lod, scene_);
    r.lod.tolerancePx = std::max(0.05, st_.tolerance);
    r.lod.maxRate = std::clamp(st_.maxRate, 1, 4096);
    r.lod.cull = static_cast<CullMode>(std::clamp(st_.cull, 0, 2));
    r.lod.measure = st_.measure && !(interacting && st_.preview && !frozen_);
    r.lod.patchLevel = st_.patchLevel;
    r.lod.threads = st_.threads;
    r.heightScale = st_.heightScale;
    r.midlevel = st_.midlevel;
    // Both surfaces, always: switching modes or A/B then needs no new job
    // (the undisplaced adaptive tessellation is cheap next to the displaced one).
    r.displaced = true;
    r.undisplaced = true;
    // The GPU backend draws the displaced surface from the cage by itself,
    // with factors from the current camera; when nothing CPU-tessellated is
    // on screen (single view, displaced mode), camera moves start no CPU
    // work (other changes still do: the HUD compares against that mesh).
    if (st_.gpuBackend && st_.compare == Compare::None && st_.mode == RenderMode::Displaced && lastRequest_ &&
        !frozen_) {
        r.camera = lastRequest_->camera;
        r.lod.measure = lastRequest_->lod.measure;
    }
    r.baseRates = st_.baseRates;
    r.edgeSegments = 6;
    return r;
}

void Viewer::maybeSubmit(bool interacting) {
    LodRequest r = desiredRequest(interacting);
    if (lastRequest_ && sameRequest(*lastRequest_, r)) return;
    lastRequest_ = r;
    worker_->submit(std::move(r));
}

// ---- results -> GPU -------------------------------------------------------------

void Viewer::uploadSurface(GpuSurface& g, std::optional<SurfaceBuild>& b, const LodResult& res, JobRecord& rec) {
    // The worker packed the vertices; the GL thread only copies them. (When
    // the GPU copy stays, below, they were packed for nothing: about 1.5 ms
    // of the worker's time and 60 B a vertex until this returns.)
    PackedVertices packed = std::move(b->packed);
    auto build = std::make_shared<const SurfaceBuild>(std::move(*b));
    // The mesh depends only on the surface and the rates: the same rates on
    // the same surface give the same mesh, and the GPU copy stays.
    bool same = g.build && g.scene == res.scene.get() && g.displaced == build->displaced &&
                (!build->displaced ||
                 (g.heightScale == res.request.heightScale && g.midlevel == res.request.midlevel)) &&
                sameRates(g.build->rates, build->rates);
    if (!same) {
        auto m = GpuMesh::upload(build->mesh, packed);
        if (!m) {
            message(m.error().message, true);
            return;
        }
        g.mesh = std::move(m.value());
        g.glyphsValid = false;
        rec.uploaded = true;
    }
    if (auto t = TriangleTint::upload(build->culledTri)) g.culled = std::move(t.value());
    else message(t.error().message, true);
    if (auto l = GpuLines::upload(build->edgeLines.points, build->edgeLines.colors)) g.edges = std::move(l.value());
    else message(l.error().message, true);
    g.build = std::move(build);
    g.valuesValid = false;
    g.scene = res.scene.get();
    g.heightScale = res.request.heightScale;
    g.midlevel = res.request.midlevel;
    g.displaced = g.build->displaced;
}

void Viewer::integrate(std::unique_ptr<LodResult> res) {
    for (const std::string& e : res->errors) message(e, true);
    if (!worker_->busy()) pendingLoad_.reset();  // every load made so far has been answered
    // A load made by this request, or by an earlier one whose result this
    // one replaced: the result's scene is what its meshes belong to.
    if (res->scene && res->scene != ps_) {
        cage_ = nullptr;  // it belonged to the old scene
        gpuPatches_.reset();
        bool newMesh = res->scene->scene.mesh != scene_.mesh;
        bool newScene = res->scene->scene.path != scene_.path;
        ps_ = res->scene;
        scene_ = ps_->scene;
        // The loaded scene's displacement (a dropped height map's defaults);
        // when this result was made with other values, the next frame asks again.
        st_.heightScale = scene_.height.scale;
        st_.midlevel = scene_.height.midlevel;
        baseDiag_ = std::max(ps_->controlBounds.diagonal(), 1e-9);
        heightTex_.reset();
        if (ps_->height) {
            auto h = HeightTexture::create(*ps_->height, st_.heightScale, st_.midlevel);
            if (h) heightTex_ = std::move(h.value());
            else message(makeError(scene_.height.map, h.error().message).message, true);
        }
        if (!heightTex_ && st_.mode == RenderMode::Parallax) st_.mode = RenderMode::Displaced;
        if (newScene) {
            if (auto m = Material::load(scene_.material)) material_ = std::move(m.value());
            else message(m.error().message, true);
            for (auto& e : envs_) e.reset();
            st_.envType = envTypeOf(scene_.environment.type);
            if (st_.envType != EnvironmentType::None) {
                if (auto e = Environment::load(scene_.environment)) envs_[static_cast<int>(st_.envType)] = std::move(e.value());
                else message(e.error().message, true);
            }
        }
        if (newScene || newMesh) {
            if (auto cam = sceneCamera(*ps_); cam && newScene) orbit_ = OrbitCamera::fromCamera(cam.value());
            glm::ivec2 v = viewSize(lastFb_);
            if (newMesh && !newScene) orbit_.fit(clipBounds(), static_cast<double>(v.x) / v.y);
            orbit_.setDistanceLimits(baseDiag_ * 1e-3, baseDiag_ * 1e3);
            home_ = orbit_;
            frozen_.reset();
            st_.freeze = false;
        }
        message("loaded " + std::filesystem::path(newScene ? scene_.path : newMesh ? scene_.mesh : scene_.height.map)
                                .filename()
                                .string());
    }
    if (!res->ok()) return;
    shownDicing_ = res->request.camera;
    if (res->cage != cage_) {
        cage_ = res->cage;
        gpuPatches_.reset();
        gpuFailed_ = false;
    }
    patchLevel_ = res->patchLevel;
    patches_ = res->patches;
    JobRecord rec;
    rec.id = res->id;
    rec.totalMs = res->totalMs;
    glFinish();
    auto t0 = Clock::now();
    if (res->displaced) {
        const SurfaceBuild& d = *res->displaced;
        rec.measured = d.measured;
        rec.displacedMs = d.ms;
        rec.rateMs = d.lod.rateMs;
        rec.tessMs = d.lod.tessellateMs;
        rec.measureMs = d.lod.measureMs;
        rec.iterations = d.lod.iterations;
        rec.triangles = d.mesh.numTriangles();
        rec.maxErrorPx = d.error.maxPx;
        uploadSurface(displacedGpu_, res->displaced, *res, rec);
    }
    if (res->undisplaced) {
        rec.undisplacedMs = res->undisplaced->ms;
        rec.incremental = res->undisplaced->incremental;
        rec.pointsEvaluated = res->undisplaced->pointsEvaluated;
        uploadSurface(undisplacedGpu_, res->undisplaced, *res, rec);
    } else {
        undisplacedGpu_ = {};
    }
    glFinish();
    rec.uploadMs = msSince(t0);
    lastUploadMs_ = rec.uploadMs;
    haveSurface_ = displacedGpu_.build != nullptr;
    jobs_.push_back(rec);
    while (jobs_.size() > 64) jobs_.pop_front();
}

void Viewer::refreshValues(GpuSurface& g) {
    if (!g.build) return;
    if (g.valuesValid && g.valuesShown == st_.heat) return;
    const std::vector<float>* v = st_.heat == Heat::Rates ? &g.build->rateTri
                                  : st_.heat == Heat::Error ? &g.build->errorTri
                                                            : nullptr;
    Status s = g.mesh.setTriangleValues(v ? std::span<const float>(*v) : std::span<const float>());
    if (!s) message(s.error().message, true);
    g.valuesShown = st_.heat;
    g.valuesValid = true;
}

// ---- drawing ----------------------------------------------------------------------

Status Viewer::drawScene(glm::ivec2 fb) {
    gpuDrawn_ = false;
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, fb.x, fb.y);
    GLuint q = queries_[frameIndex_ % queries_.size()];
    if (frameIndex_ >= queries_.size()) {
        // The query from queries_.size() frames ago: read it if done (never stall).
        GLint avail = 0;
        glGetQueryObjectiv(q, GL_QUERY_RESULT_AVAILABLE, &avail);
        if (avail) {
            GLuint64 ns = 0;
            glGetQueryObjectui64v(q, GL_QUERY_RESULT, &ns);
            gpuMs_ = ns * 1e-6;
            sumGpuMs_ += gpuMs_;
            ++countGpu_;
        }
    }
    glBeginQuery(GL_TIME_ELAPSED, q);
    Status s = okStatus();
    if (st_.compare == Compare::Split) {
        int wl = std::max(1, fb.x / 2);
        s = drawView(0, wl, fb.y, false, true);
        if (s) s = drawView(wl, std::max(1, fb.x - wl), fb.y, true, false);
    } else {
        bool parallaxSide = st_.compare == Compare::AB && st_.abShowsParallax;
        s = drawView(0, fb.x, fb.y, parallaxSide, true);
    }
    glEndQuery(GL_TIME_ELAPSED);
    ++frameIndex_;
    glViewport(0, 0, fb.x, fb.y);
    return s;
}

Status Viewer::drawView(int x0, int width, int height, bool parallaxSide, bool first) {
    RenderMode mode = st_.compare == Compare::None ? st_.mode
                      : parallaxSide              ? RenderMode::Parallax
                                                  : RenderMode::Displaced;
    if (mode == RenderMode::Parallax && !heightTex_) mode = RenderMode::NormalMap;
    GpuSurface& g = mode == RenderMode::Displaced || !undisplacedGpu_.build ? displacedGpu_ : undisplacedGpu_;
    const GpuPatches* patches = st_.gpuBackend && mode == RenderMode::Displaced ? ensureGpuPatches() : nullptr;
    Camera cam = viewCamera(width, height);
    glViewport(x0, 0, width, height);

    RenderSettings s;
    s.mode = mode;
    s.parallax = st_.parallax;
    s.parallaxShadows = st_.shadows;
    s.wireframe = st_.wireframe;
    if (st_.normalMap == 1) s.normalMap = true;
    if (st_.normalMap == 2) s.normalMap = false;
    s.useAlbedo = st_.albedo;
    s.useSpecular = st_.specular;
    s.useAo = st_.ao;
    s.encodeSrgb = true;
    s.exposure = st_.exposure;
    s.clear = first;
    s.viewport = {0, 0};  // keep ours (the split halves)
    if (st_.heat != Heat::None && g.build && !patches) {
        refreshValues(g);
        s.debug = DebugView::Rates;
        s.rateMin = 0;
        s.rateMax = st_.heat == Heat::Rates ? g.build->rateMax : static_cast<float>(std::max(0.05, st_.tolerance));
    }
    DrawInputs in;
    in.mesh = g.build ? &g.mesh : nullptr;
    in.material = &material_;
    in.environment = environment();
    in.height = heightTex_ ? &*heightTex_ : nullptr;
    in.camera = cam;
    in.lights = Lights::fromScene(scene_.light);
    double az = glm::radians(static_cast<double>(st_.lightAzimuth)),
           el = glm::radians(static_cast<double>(st_.lightElevation));
    in.lights.direction = {std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
    if (patches) {  // the CPU mesh's overlays (wireframe, heatmaps, tint, glyphs) do not apply
        in.mesh = nullptr;
        in.patches = patches;
        s.tessEdgePx = st_.gpuEdgePx;
        // Counting waits for the GPU: only when someone reads it (HUD, stats).
        s.countPrimitives = st_.showPanel || scriptMode();
        s.wireframe = false;
    }
    if (Status r = renderer_->draw(in, s); !r) return r;
    if (patches) {
        if (s.countPrimitives) gpuPrimitives_ = renderer_->lastPrimitives();
        gpuDrawn_ = true;
    }
    if (!g.build) return okStatus();

    OverlaySettings os;
    os.encodeSrgb = true;
    os.exposure = st_.exposure;
    if (st_.culledTint && !patches) {
        const std::array<glm::vec4, 4> palette = {glm::vec4(1.0f, 0.45f, 0.0f, 0.55f),   // 1 frustum
                                                  glm::vec4(0.7f, 0.1f, 0.9f, 0.55f),    // 2 back-facing
                                                  glm::vec4(0.0f), glm::vec4(0.0f)};
        if (Status r = overlays_->drawTint(g.mesh, g.culled, cam, palette, os); !r) return r;
    }
    if (st_.edges && !patches)
        if (Status r = overlays_->drawLines(g.edges, cam, LineStyle{}, os); !r) return r;
    if ((st_.normals || st_.frames) && !patches) {
        double len = st_.glyphLength * baseDiag_;
        if (!g.glyphsValid || g.glyphLength != len || g.glyphTangents != st_.frames) {
            LineSet gl = frameGlyphs(g.build->mesh, len, 20000, st_.frames);
            if (auto u = GpuLines::upload(gl.points, gl.colors)) g.glyphs = std::move(u.value());
            g.glyphsValid = true;
            g.glyphLength = len;
            g.glyphTangents = st_.frames;
        }
        if (Status r = overlays_->drawLines(g.glyphs, cam, LineStyle{}, os); !r) return r;
    }
    if (frozen_) {
        LineStyle hidden;
        hidden.hiddenOnly = true;
        hidden.alpha = 0.3f;
        if (Status r = overlays_->drawLines(frustum_, cam, hidden, os); !r) return r;
        if (Status r = overlays_->drawLines(frustum_, cam, LineStyle{}, os); !r) return r;
    }
    return okStatus();
}

// The patch table of the LOD's cage, built on first use (null: no cage yet,
// or it failed, which is reported once and turns the backend off).
const GpuPatches* Viewer::ensureGpuPatches() {
    if (gpuPatches_) return &*gpuPatches_;
    if (!cage_ || gpuFailed_) return nullptr;
    auto t0 = Clock::now();
    auto g = GpuPatches::create(*cage_);
    if (!g) {
        gpuFailed_ = true;
        st_.gpuBackend = false;
        const std::string& e = g.error().message;  // (most already say "GPU patches: ")
        message(e.rfind("GPU patches: ", 0) == 0 ? e : "GPU patches: " + e, true);
        return nullptr;
    }
    gpuPatches_ = std::move(g.value());
    gpuBuildMs_ = msSince(t0);
    return &*gpuPatches_;
}

// ---- output --------------------------------------------------------------------------

Status Viewer::takeScreenshot(const std::string& path) {
    glm::ivec2 fb = lastFb_;
    if (fb.x <= 0 || fb.y <= 0) return makeError(path, "nothing to save (the window is minimised)");
    std::vector<unsigned char> px(static_cast<size_t>(fb.x) * fb.y * 4);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, fb.x, fb.y, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
    if (Status s = gl::checkErrors("reading the window"); !s) return makeError(path, s.error().message);
    Image img;
    img.width = fb.x;
    img.height = fb.y;
    img.channels = 3;
    img.texels.resize(static_cast<size_t>(fb.x) * fb.y * 3);
    for (size_t i = 0; i < static_cast<size_t>(fb.x) * fb.y; ++i)
        for (int c = 0; c < 3; ++c) img.texels[i * 3 + c] = px[i * 4 + c] / 255.0f;
    return saveImage(img, path);  // row 0 = bottom, as glReadPixels gives it
}

bool Viewer::writeStats() {
    nlohmann::json j;
    Camera cam = viewCamera(viewSize(lastFb_).x, viewSize(lastFb_).y);
    j["camera"] = {{"eye", vec3(cam.eye)},  {"target", vec3(cam.target)}, {"up", vec3(cam.up)},
                   {"fov", cam.fovyDeg},   {"width", cam.width},        {"height", cam.height}};
    j["framebuffer"] = {lastFb_.x, lastFb_.y};
    j["dicing_camera"] = {{"eye", vec3(shownDicing_.eye)}, {"width", shownDicing_.width}, {"height", shownDicing_.height}};
    j["panel_visible"] = st_.showPanel;
    j["panel"] = {panelRect_[0], panelRect_[1], panelRect_[2], panelRect_[3]};
    j["hud"] = {hudRect_[0], hudRect_[1], hudRect_[2], hudRect_[3]};
    j["hud_in_panel"] = hudInPanel_;
    j["frames"] = frameIndex_;
    j["idle_frames_skipped"] = idleSkipped_;
    j["gl_renderer"] = ctx_ ? ctx_->info().renderer : "";
    j["scene"] = scene_.path;
    j["mesh"] = scene_.mesh;
    j["height_map"] = scene_.height.map;
    j["mode"] = renderModeName(st_.mode);
    j["compare"] = st_.compare == Compare::Split ? "split" : st_.compare == Compare::AB ? "ab" : "none";
    j["heat"] = st_.heat == Heat::Rates ? "rates" : st_.heat == Heat::Error ? "error" : "none";
    j["frozen"] = frozen_.has_value();
    j["backend"] = st_.gpuBackend ? "gpu" : "cpu";
    j["gpu_drawn"] = gpuDrawn_;
    j["gpu_edge_px"] = st_.gpuEdgePx;
    j["gpu_patches"] = gpuPatches_ ? gpuPatches_->numPatches() : 0;
    j["gpu_primitives"] = gpuPrimitives_;
    j["gpu_patch_table_ms"] = gpuBuildMs_;
    j["patch_level"] = patchLevel_;
    j["patches"] = patches_;
    if (displacedGpu_.build) {
        const SurfaceBuild& b = *displacedGpu_.build;
        j["vertices"] = b.mesh.numVertices();
        j["triangles"] = b.mesh.numTriangles();
        j["faces_culled_frustum"] = b.lod.facesCulledFrustum;
        j["faces_culled_backfacing"] = b.lod.facesCulledBackfacing;
        j["faces_at_max_rate"] = b.lod.facesAtMaxRate;
        j["max_error_px"] = b.error.maxPx;
        j["measured"] = b.measured;
    }
    j["frame_ms_mean"] = countCpu_ ? sumCpuMs_ / countCpu_ : 0.0;
    j["gpu_ms_mean"] = countGpu_ ? sumGpuMs_ / countGpu_ : 0.0;
    j["gpu_ms_last"] = gpuMs_;
    j["upload_ms_last"] = lastUploadMs_;
    nlohmann::json jobs = nlohmann::json::array();
    for (const JobRecord& r : jobs_)
        jobs.push_back({{"id", r.id},
                        {"measured", r.measured},
                        {"total_ms", r.totalMs},
                        {"displaced_ms", r.displacedMs},
                        {"undisplaced_ms", r.undisplacedMs},
                        {"rate_ms", r.rateMs},
                        {"tessellate_ms", r.tessMs},
                        {"measure_ms", r.measureMs},
                        {"iterations", r.iterations},
                        {"upload_ms", r.uploadMs},
                        {"uploaded", r.uploaded},
                        {"incremental_base", r.incremental},
                        {"base_points_evaluated", r.pointsEvaluated},
                        {"triangles", r.triangles},
                        {"max_error_px", r.maxErrorPx}});
    j["jobs"] = jobs;  // the results shown (newer requests replace pending ones)
    j["requests_submitted"] = worker_ ? worker_->lastSubmitted() : 0;
    nlohmann::json msgs = nlohmann::json::array();
    for (const auto& [text, error] : messages_) msgs.push_back({{"text", text}, {"error", error}});
    j["messages"] = msgs;
    // (A failed write returned 1 with no message.)
    if (Status s = writeFile(args_.stats, j.dump(2) + "\n"); !s) return fail(s.error().message), false;
    return true;
}

int runViewer(const ViewerArgs& args) {
    Viewer v(args);
    return v.run();
}

}  // namespace subdisp::view
