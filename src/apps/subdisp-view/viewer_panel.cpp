// The Dear ImGui panel (left) and HUD (beside it, or inside it in a small
// window) of the viewer.
#include <cmath>
#include <filesystem>

#include <imgui.h>

#include "viewer_impl.h"

namespace subdisp::view {

namespace {

std::string fileName(const std::string& p) { return p.empty() ? "(none)" : std::filesystem::path(p).filename().string(); }

void tooltip(const char* text) {
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("%s", text);
}

const char* envTypeLabel(EnvironmentType t) {
    switch (t) {
        case EnvironmentType::Sphere: return "sphere";
        case EnvironmentType::Cube: return "cube";
        case EnvironmentType::Equirect: return "equirect";
        default: return "none";
    }
}

}  // namespace

void Viewer::drawPanel() {
    ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(std::min(310.0f, io.DisplaySize.x * 0.6f), io.DisplaySize.y), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowBgAlpha(0.85f);
    ImGui::Begin("subdisp-view");
    ImVec2 p = ImGui::GetWindowPos(), sz = ImGui::GetWindowSize();
    panelRect_[0] = p.x, panelRect_[1] = p.y, panelRect_[2] = sz.x, panelRect_[3] = sz.y;
    ImGui::PushItemWidth(-110);

    if (hudInPanel_ && ImGui::CollapsingHeader("Stats", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::PushTextWrapPos(0);  // the panel's width
        drawHudLines();
        ImGui::PopTextWrapPos();
    }
    if (ImGui::CollapsingHeader("Scene", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::Text("mesh   %s", fileName(scene_.mesh).c_str());
        ImGui::Text("height %s", fileName(scene_.height.map).c_str());
        ImGui::Text("patches %d (cage level %d)", patches_, patchLevel_);
        ImGui::TextDisabled("drop a mesh, height map or scene file here");
        for (const auto& [text, error] : messages_) {
            if (error) ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.4f, 1.0f));
            ImGui::TextWrapped("%s", text.c_str());
            if (error) ImGui::PopStyleColor();
        }
    }

    if (ImGui::CollapsingHeader("Camera", ImGuiTreeNodeFlags_DefaultOpen)) {
        float fov = static_cast<float>(orbit_.fovyDeg());
        if (ImGui::SliderFloat("fov (deg)", &fov, 5.0f, 120.0f, "%.1f")) orbit_.setFovy(fov);
        if (ImGui::Button("Reset (R)")) orbit_ = home_;
        ImGui::SameLine();
        if (ImGui::Button("Fit (F)")) {
            glm::ivec2 v = viewSize(lastFb_);
            orbit_.fit(clipBounds(), static_cast<double>(v.x) / v.y);
        }
        ImGui::SameLine();
        ImGui::TextDisabled("dist %.3g", orbit_.distance());
        tooltip("Left drag: orbit. Right/middle or shift+left drag: pan. Wheel: zoom.\n"
                "Arrows orbit, shift+arrows pan, W/S or +/- zoom.");
    }

    if (ImGui::CollapsingHeader("Level of detail", ImGuiTreeNodeFlags_DefaultOpen)) {
        const double tolLo = 0.25, tolHi = 16.0;
        ImGui::SliderScalar("tolerance (px)", ImGuiDataType_Double, &st_.tolerance, &tolLo, &tolHi, "%.2f",
                            ImGuiSliderFlags_Logarithmic);
        tooltip("Maximum screen-space distance between the triangles and the exact displaced surface.");
        ImGui::SliderInt("max rate", &st_.maxRate, 1, 512, "%d", ImGuiSliderFlags_Logarithmic);
        const char* culls[] = {"none", "reduce", "drop"};
        ImGui::Combo("culling", &st_.cull, culls, 3);
        tooltip("Faces off screen or facing away: tessellated anyway, reduced to rate 1, or dropped.");
        ImGui::Checkbox("measure error", &st_.measure);
        tooltip("Verify with the independent error measurement (raises rates where it disagrees).");
        ImGui::SameLine();
        ImGui::Checkbox("preview", &st_.preview);
        tooltip("While the camera moves: the unmeasured estimate only; measured once it rests.");
        int br = st_.baseRates == BaseRates::SameAsDisplaced ? 1 : 0;
        const char* brs[] = {"own adaptive", "displaced rates"};
        if (ImGui::Combo("base mesh", &br, brs, 2))
            st_.baseRates = br ? BaseRates::SameAsDisplaced : BaseRates::Adaptive;
        tooltip("Undisplaced tessellation for parallax / normal / flat: its own adaptive rates, or the displaced "
                "surface's rates (same triangles; incremental Tessellator).");
        ImGui::Checkbox("GPU tessellation (T)", &st_.gpuBackend);
        tooltip("Draw the displaced surface as OpenSubdiv patches, tessellated and displaced by the GPU's "
                "tessellation shaders (screen-space edge lengths, no error bound), instead of the CPU's adaptive "
                "mesh. Camera moves then start no CPU tessellation in the single displaced view.");
        ImGui::BeginDisabled(!st_.gpuBackend);
        ImGui::SliderFloat("GPU edge (px)", &st_.gpuEdgePx, 0.5f, 16.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
        tooltip("Target length of the tessellated edges on screen (OpenSubdiv's screen-space factors, at most "
                "gl_MaxTessGenLevel / 2 segments per patch edge).");
        ImGui::EndDisabled();
        ImGui::Checkbox("Freeze LOD (L)", &st_.freeze);
        tooltip("Keep the dicing camera while the view moves; its frustum is drawn in yellow.");
    }

    if (ImGui::CollapsingHeader("Shading", ImGuiTreeNodeFlags_DefaultOpen)) {
        const bool hasHeight = heightTex_.has_value();
        int mode = static_cast<int>(st_.mode);
        const char* modes[] = {"displaced", "parallax", "normal map only", "flat"};
        ImGui::BeginDisabled(st_.compare != Compare::None);
        if (ImGui::Combo("mode (1-4)", &mode, modes, 4)) {
            if (mode == 1 && !hasHeight) message("parallax needs a height map: drop an image on the window", true);
            else st_.mode = static_cast<RenderMode>(mode);
        }
        ImGui::EndDisabled();
        int pk = static_cast<int>(st_.parallax);
        const char* pks[] = {"offset", "steep", "occlusion (POM)"};
        if (ImGui::Combo("parallax", &pk, pks, 3)) st_.parallax = static_cast<ParallaxKind>(pk);
        int cmp = static_cast<int>(st_.compare);
        ImGui::BeginDisabled(!hasHeight);
        ImGui::RadioButton("single", &cmp, 0);
        ImGui::SameLine();
        ImGui::RadioButton("split", &cmp, 1);
        tooltip("Left: displaced geometry. Right: parallax on the undisplaced surface. Same camera.");
        ImGui::SameLine();
        ImGui::RadioButton("A/B (Space)", &cmp, 2);
        ImGui::EndDisabled();
        if (!hasHeight) tooltip("No height map: there is nothing to compare.");
        st_.compare = static_cast<Compare>(cmp);
        if (st_.compare == Compare::AB) {
            ImGui::SameLine();
            ImGui::TextColored(ImVec4(1, 0.85f, 0.3f, 1), "%s", st_.abShowsParallax ? "B: parallax" : "A: displaced");
        }

        ImGui::Checkbox("albedo", &st_.albedo);
        ImGui::SameLine();
        ImGui::Checkbox("specular", &st_.specular);
        ImGui::SameLine();
        ImGui::Checkbox("AO", &st_.ao);
        ImGui::Checkbox("environment", &st_.environment);
        const char* nms[] = {"auto", "on", "off"};
        ImGui::Combo("normal map", &st_.normalMap, nms, 3);
        tooltip("auto: on in 'normal map only' mode, off elsewhere (the displaced mesh has its own normals).");
        ImGui::TextDisabled("environment map:");
        bool firstType = true;
        for (EnvironmentType t : {EnvironmentType::Sphere, EnvironmentType::Cube, EnvironmentType::Equirect}) {
            int i = static_cast<int>(t);
            bool have = envs_[i].has_value();
            if (!firstType) ImGui::SameLine();
            firstType = false;
            ImGui::BeginDisabled(!have);
            if (ImGui::RadioButton(envTypeLabel(t), st_.envType == t)) st_.envType = t;
            ImGui::EndDisabled();
            if (have) {
                tooltip(envSource_[i].c_str());
            } else {
                std::string why = std::string("Not loaded: this scene's environment is ") +
                                  (scene_.environment.type.empty() ? "none" : scene_.environment.type) +
                                  ". Start the viewer with --env-" + envTypeLabel(t) +
                                  (t == EnvironmentType::Cube ? " +X,-X,+Y,-Y,+Z,-Z" : " FILE") + " to compare.";
                tooltip(why.c_str());
            }
        }
        ImGui::BeginDisabled(!hasHeight);
        const double zero = 0.0, one = 1.0, maxScale = std::max(4.0 * std::abs(scene_.height.scale), 0.1 * baseDiag_);
        ImGui::SliderScalar("height scale", ImGuiDataType_Double, &st_.heightScale, &zero, &maxScale, "%.4f");
        ImGui::SliderScalar("midlevel", ImGuiDataType_Double, &st_.midlevel, &zero, &one, "%.3f");
        ImGui::EndDisabled();
        if (!hasHeight) tooltip("No height map: drop an image on the window.");
        ImGui::SliderFloat("light azimuth", &st_.lightAzimuth, -180.0f, 180.0f, "%.0f deg");
        ImGui::SliderFloat("light elevation", &st_.lightElevation, -89.0f, 89.0f, "%.0f deg");
        ImGui::SliderFloat("exposure", &st_.exposure, 0.1f, 8.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
        ImGui::Checkbox("POM self-shadowing", &st_.shadows);
    }

    if (ImGui::CollapsingHeader("Overlays", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::Checkbox("wireframe (G)", &st_.wireframe);
        ImGui::SameLine();
        ImGui::Checkbox("edge rates (E)", &st_.edges);
        tooltip("The patches' base edges on the surface, coloured by their rate (blue 1 .. red max rate).");
        int heat = static_cast<int>(st_.heat);
        ImGui::TextUnformatted("heatmap (M)");
        ImGui::SameLine();
        ImGui::RadioButton("off", &heat, 0);
        ImGui::SameLine();
        ImGui::RadioButton("face rate", &heat, 1);
        tooltip("log2 of each patch's largest edge/inner rate: blue 1 .. red max rate.");
        ImGui::SameLine();
        ImGui::RadioButton("error", &heat, 2);
        tooltip("Measured max error of each patch: blue 0 .. red = tolerance. Parallax base meshes built from the "
                "displaced rates are not measured (all 0).");
        st_.heat = static_cast<Heat>(heat);
        ImGui::Checkbox("culled tint (C)", &st_.culledTint);
        tooltip("Orange: outside the dicing frustum. Purple: back-facing. (With culling 'drop' they are absent.)");
        ImGui::Checkbox("normals (N)", &st_.normals);
        ImGui::SameLine();
        ImGui::Checkbox("tangent frames", &st_.frames);
        tooltip("Glyphs at up to 20000 vertices: normal blue, tangent red, bitangent green.");
        ImGui::SliderFloat("glyph length", &st_.glyphLength, 0.002f, 0.1f, "%.3f x size", ImGuiSliderFlags_Logarithmic);
    }

    if (ImGui::CollapsingHeader("Keys")) {
        ImGui::TextUnformatted(
            "drag L orbit | R/M, shift+L pan | wheel zoom\n"
            "arrows orbit | shift+arrows pan | W/S zoom\n"
            "R reset  F fit  L freeze LOD  1-4 mode\n"
            "B compare none/split/AB  Space A/B\n"
            "G wireframe  M heatmap  E edges  C culled\n"
            "T GPU tessellation\n"
            "N normals  H/Tab panel  P/F12 screenshot\n"
            "Esc/Q quit");
    }
    ImGui::PopItemWidth();
    ImGui::End();
}

// The HUD goes beside the panel, on the side with more room, its lines
// wrapped to that room; where neither side has kHudMinWidth pixels, or the
// wrapped lines are taller than the window (a small window), it is drawn
// inside the panel, as its first section, instead of over it or cut off.
// Returns false in that case. A HUD found too tall stays in the panel until
// the window grows past the size where it did not fit (no flicker).
bool Viewer::drawHud() {
    constexpr float kMargin = 6, kHudMinWidth = 150;
    ImGuiIO& io = ImGui::GetIO();
    const float panelLeft = panelRect_[0], panelRight = panelRect_[0] + panelRect_[2];
    const float roomRight = io.DisplaySize.x - kMargin - std::max(panelRight + kMargin, kMargin);
    const float roomLeft = std::min(panelLeft, io.DisplaySize.x) - 2 * kMargin;
    const float room = std::max(roomRight, roomLeft);
    const float maxHeight = io.DisplaySize.y - 2 * kMargin;
    const bool tooTallBefore = room <= hudNoFit_[0] + 0.5f && maxHeight <= hudNoFit_[1] + 0.5f;
    if (room < kHudMinWidth || tooTallBefore) {
        hudRect_[0] = hudRect_[1] = hudRect_[2] = hudRect_[3] = 0;
        return false;
    }
    if (roomRight >= roomLeft)
        ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - kMargin, kMargin), ImGuiCond_Always, ImVec2(1, 0));
    else
        ImGui::SetNextWindowPos(ImVec2(kMargin, kMargin), ImGuiCond_Always, ImVec2(0, 0));
    ImGui::SetNextWindowSizeConstraints(ImVec2(0, 0), ImVec2(room, maxHeight));
    ImGui::SetNextWindowBgAlpha(0.6f);
    ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                             ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoMove;
    ImGui::Begin("HUD", nullptr, flags);
    const ImGuiStyle& style = ImGui::GetStyle();
    ImGui::PushTextWrapPos(room - style.WindowPadding.x);
    drawHudLines();
    ImGui::PopTextWrapPos();
    // What the lines need (the cursor is one item spacing past the last).
    const float needed = ImGui::GetCursorPosY() - style.ItemSpacing.y + style.WindowPadding.y;
    ImVec2 p = ImGui::GetWindowPos(), sz = ImGui::GetWindowSize();
    hudRect_[0] = p.x, hudRect_[1] = p.y, hudRect_[2] = sz.x, hudRect_[3] = sz.y;
    ImGui::End();
    if (needed > maxHeight + 0.5f) {  // cut off: into the panel from the next frame
        hudNoFit_[0] = room, hudNoFit_[1] = maxHeight;
        hudRect_[0] = hudRect_[1] = hudRect_[2] = hudRect_[3] = 0;
        return false;
    }
    return true;
}

void Viewer::drawHudLines() {
    const bool split = st_.compare != Compare::None;
    const bool parallaxShown = st_.compare == Compare::None ? st_.mode != RenderMode::Displaced
                                                            : st_.compare == Compare::AB && st_.abShowsParallax;
    const GpuSurface& g = parallaxShown && undisplacedGpu_.build ? undisplacedGpu_ : displacedGpu_;
    if (gpuDrawn_ && gpuPatches_) {
        if (gpuPrimitives_ >= 0)
            ImGui::Text("GPU patches: %d, %lld triangles (%.2f px edges)", gpuPatches_->numPatches(),
                        static_cast<long long>(gpuPrimitives_), st_.gpuEdgePx);
        else
            ImGui::Text("GPU patches: %d (%.2f px edges)", gpuPatches_->numPatches(), st_.gpuEdgePx);
        ImGui::TextDisabled("patch table %.0f ms; CPU mesh below (not drawn)", gpuBuildMs_);
    }
    if (g.build) {
        const SurfaceBuild& b = *g.build;
        ImGui::Text("%s mesh: %zu vertices, %zu triangles", b.displaced ? "displaced" : "base", b.mesh.numVertices(),
                    b.mesh.numTriangles());
        if (split && undisplacedGpu_.build && g.build != undisplacedGpu_.build)
            ImGui::Text("base mesh: %zu triangles", undisplacedGpu_.build->mesh.numTriangles());
        ImGui::Text("patches culled %d frustum, %d back-facing; %d at max rate", b.lod.facesCulledFrustum,
                    b.lod.facesCulledBackfacing, b.lod.facesAtMaxRate);
        if (b.lod.limited())
            ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.2f, 1.0f), "refinement stopped: the next pass would not fit %s",
                               b.lod.memoryLimited ? "in memory" : "in 32-bit indices");
        if (b.measured)
            ImGui::Text("max error %.2f px (p99 %.2f, seams %.2f)", b.error.maxPx, b.error.p99Px, b.error.seamMaxPx);
        else if (b.incremental)
            ImGui::TextDisabled("error: not measured (displaced rates)");
        else
            ImGui::TextDisabled("error: estimate only (preview / measure off)");
    } else {
        ImGui::TextUnformatted("no tessellation yet");
    }
    if (!jobs_.empty()) {
        const JobRecord& r = jobs_.back();
        ImGui::Text("tessellation %.0f ms: rates %.0f, tess %.0f, measure %.0f", r.totalMs, r.rateMs, r.tessMs,
                    r.measureMs);
        if (r.incremental)
            ImGui::Text("base mesh %.0f ms incremental (%lld points evaluated)", r.undisplacedMs,
                        static_cast<long long>(r.pointsEvaluated));
        ImGui::Text("upload %.1f ms%s", r.uploadMs, r.uploaded ? "" : " (same rates: mesh kept)");
    }
    if (gpuMs_ >= 0) ImGui::Text("frame %.1f ms, GPU %.1f ms (timer query)", cpuFrameMs_, gpuMs_);
    else ImGui::Text("frame %.1f ms, GPU n/a (timer query pending)", cpuFrameMs_);
    ImGui::TextDisabled("%s", ctx_->info().renderer.c_str());
    if (worker_->busy()) ImGui::TextColored(ImVec4(0.4f, 0.9f, 1.0f, 1.0f), "tessellating...");
    if (frozen_) ImGui::TextColored(ImVec4(1.0f, 0.85f, 0.2f, 1.0f), "LOD frozen (L)");
}

// Which side is which (split and A/B), drawn even with the panel hidden.
void Viewer::drawLabels() {
    ImGuiIO& io = ImGui::GetIO();
    ImDrawList* dl = ImGui::GetForegroundDrawList();
    auto label = [&](float x, const char* text) {
        ImVec2 ts = ImGui::CalcTextSize(text);
        ImVec2 at(x - 0.5f * ts.x, io.DisplaySize.y - ts.y - 8);
        dl->AddRectFilled(ImVec2(at.x - 4, at.y - 2), ImVec2(at.x + ts.x + 4, at.y + ts.y + 2), IM_COL32(0, 0, 0, 160));
        dl->AddText(at, IM_COL32(255, 220, 80, 255), text);
    };
    const char* pk = st_.parallax == ParallaxKind::Offset ? "parallax: offset"
                     : st_.parallax == ParallaxKind::Steep ? "parallax: steep"
                                                           : "parallax: POM";
    if (st_.compare == Compare::Split) {
        label(io.DisplaySize.x * 0.25f, "displaced");
        label(io.DisplaySize.x * 0.75f, pk);
    } else if (st_.compare == Compare::AB) {
        label(io.DisplaySize.x * 0.5f, st_.abShowsParallax ? pk : "displaced");
    }
}

}  // namespace subdisp::view
