// subdisp-view's command line: the scene / camera / LOD groups shared with
// `subdisp` (src/apps/subdisp/options.h), the viewer's initial state, and
// the scripted mode used by tests and docs.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "../subdisp/options.h"

namespace subdisp::view {

struct ViewerArgs {
    cli::SceneArgs scene;
    cli::CameraArgs camera;
    cli::LodArgs lod;
    // Initial view state.
    std::string mode, parallax, compare = "none", baseRates = "adaptive", normalMap;
    std::vector<std::string> overlays;
    std::optional<int> msaa;
    bool freeze = false, noPreview = false;
    std::string envSphere, envEquirect;
    std::string backend = "cpu";    // displaced surface: cpu (adaptive tessellation) | gpu (OpenSubdiv patches)
    double gpuEdgePx = 2;           // gpu backend: target tessellated edge length in pixels
    std::vector<std::string> envCube;
    // Scripted mode.
    int frames = 0;                 // 0 = interactive
    double orbit = 0;               // degrees of yaw per frame
    double zoom = 1;                // camera distance factor per frame
    std::string screenshot, stats, screenshotDir = ".";
    std::string resize;             // scripted: resize the window to WxH after the first frame
    bool noPanel = false;
    bool sync = false;              // scripted: every frame waits for its own tessellation
    std::vector<std::string> drops;  // files "dropped" on the first frame
};

// Registers every flag on app (CLI11).
void addViewerOptions(CLI::App& app, ViewerArgs& a);

}  // namespace subdisp::view
