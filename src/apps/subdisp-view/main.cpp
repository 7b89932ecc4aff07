// subdisp-view: the interactive LOD viewer (docs/viewer.md). A thin main:
// parse the arguments, run the viewer from the library beside it.
#include <string>

#include <CLI/CLI.hpp>

#include "viewer.h"
#include "viewer_options.h"

int main(int argc, char** argv) {
    using namespace subdisp::view;
    CLI::App app{
        "subdisp-view - interactive viewer of the adaptive tessellation: live tolerance, displaced vs parallax,\n"
        "rate / error heatmaps, culled faces, frozen dicing camera, timings. Needs a display (X11 or Xvfb);\n"
        "for pictures without one use `subdisp render`.",
        "subdisp-view"};
    ViewerArgs args;
    addViewerOptions(app, args);
    app.set_version_flag("--version", "subdisp-view 0.1.0");
    if (std::optional<int> code = subdisp::cli::parseCommandLine(app, argc, argv, fail)) return *code;
    // The scripted flags without --frames were ignored: the window stayed
    // open, waiting for a user who is not there.
    if (args.frames == 0)
        for (const char* flag : {"--screenshot", "--orbit", "--zoom", "--resize", "--sync"})
            if (app.count(flag)) return fail(std::string(flag) + " is for scripted mode: give --frames N too");
    return runViewer(args);
}
