// subdisp: adaptive tessellation and displacement of subdivision surfaces.
// A thin main: parse arguments, run the chosen subcommand from the library.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <new>
#include <stdexcept>
#include <vector>

#include "commands.h"
#include "core/tessellate.h"
#include "options.h"

namespace subdisp::cli {

namespace {
bool progressShown = false;  // a live progress line is on the terminal
void endProgress() {
    if (progressShown) std::fputs("\r\033[K", stderr);  // the message replaces it
    progressShown = false;
}
}  // namespace

int fail(const std::string& message) {
    endProgress();
    std::fprintf(stderr, "subdisp: %s\n", message.c_str());
    return 1;
}

void warn(const std::string& message) {
    endProgress();
    std::fprintf(stderr, "subdisp: warning: %s\n", message.c_str());
}

void progress(const std::string& line) {
    if (!isatty(2)) return;
    std::fprintf(stderr, "\r\033[K%s", line.c_str());
    std::fflush(stderr);
    progressShown = true;
}

void clearProgress() { endProgress(); }

void warnLodResult(const AdaptiveResult& r, double tolerancePx, const std::string& prefix) {
    for (const std::string& w : {nothingInViewWarning(r), memoryLimitWarning(r, tolerancePx), toleranceWarning(r, tolerancePx)})
        if (!w.empty()) warn(prefix + w);
}

void warnMsaa(int asked, int used) {
    if (used < asked)
        warn("--msaa " + std::to_string(asked) + ": this GL driver does at most " + std::to_string(used) +
             " samples; rendered with " + std::to_string(used));
    else if (used > asked)
        warn("--msaa " + std::to_string(asked) + ": this GL driver has no " + std::to_string(asked) +
             "-sample mode; rendered with " + std::to_string(used));
}

}  // namespace subdisp::cli

int main(int argc, char** argv) {
    using namespace subdisp::cli;
    CLI::App app{
        "subdisp - adaptive tessellation and displacement of subdivision surfaces.\n"
        "OpenSubdiv limit surfaces are tessellated by screen-space error, displaced by height maps,\n"
        "and rendered so that true displacement can be compared with parallax-only shading.",
        "subdisp"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "subdisp 0.1.0");
    std::vector<std::pair<CLI::App*, Runner>> commands;
    auto* tess = app.add_subcommand("tessellate", "Tessellate a control mesh (uniform or adaptive, with displacement)");
    commands.push_back({tess, addTessellate(*tess)});
    auto* acc = app.add_subcommand("accuracy", "Benchmark error against vertices against time: adaptive vs uniform vs edge-length");
    commands.push_back({acc, addAccuracy(*acc)});
#ifdef SUBDISP_HAVE_RENDER
    auto* render = app.add_subcommand("render", "Render a scene headless (displaced, parallax, normal, flat, debug views)");
    commands.push_back({render, addRender(*render)});
    auto* sil = app.add_subcommand(
        "silhouette", "Compare displacement, parallax and normal mapping against a dense reference: masks, IoU, contour distance");
    commands.push_back({sil, addSilhouette(*sil)});
#endif
    if (std::optional<int> code = subdisp::cli::parseCommandLine(app, argc, argv, fail)) return *code;
    for (auto& [sub, run] : commands)
        if (sub->parsed()) {
            const std::string command = sub->get_name();  // (clang 14 cannot capture a structured binding)
            // Failures that travel as exceptions (allocation, a tessellation
            // too large to index, a library's own): one line naming the
            // input, exit code 1 -- never std::terminate's abort.
            auto prefix = [&command] { return (currentInput().empty() ? command : currentInput()) + ": "; };
            try {
                return run();
            } catch (const subdisp::TessellationTooLarge& e) {
                // (Its own hint, "lower the rates", is no advice where the
                // rates are the rule's or already 1.)
                return fail(prefix() + "tessellation too large: " + e.detail +
                            (e.memory ? " (raise --memory-limit, or use a coarser --tolerance, --uniform level or --max-rate)"
                                      : " (use a coarser --tolerance, --uniform level or --max-rate)"));
            } catch (const std::bad_alloc&) {
                return fail(prefix() + "out of memory (the input or its settings need more than this machine has; "
                                     "try a coarser --tolerance, --uniform or --max-rate)");
            } catch (const std::exception& e) {
                return fail(prefix() + e.what());
            }
        }
    return fail("no command given (see --help)");
}
