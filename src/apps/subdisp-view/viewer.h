// The interactive viewer: a GLFW window with the renderer's picture, Dear
// ImGui panel and HUD, orbit camera, LOD worker, overlays, screenshots,
// drag-and-drop, and the scripted mode. docs/viewer.md describes it.
#pragma once

#include <string>

#include "viewer_options.h"

namespace subdisp::view {

// One line on stderr, "subdisp-view: message"; returns the exit code 1.
int fail(const std::string& message);

// Runs the viewer until the window closes (or, scripted, for args.frames
// frames). Returns the process exit code; failures print one line.
int runViewer(const ViewerArgs& args);

}  // namespace subdisp::view
