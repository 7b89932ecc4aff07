// The subcommands of `subdisp`. Each registers its options on a CLI11
// subcommand and returns the function that runs it (exit code).
#pragma once

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "core/lod.h"

namespace subdisp::cli {

using Runner = std::function<int()>;

Runner addTessellate(CLI::App& app);
Runner addAccuracy(CLI::App& app);
#ifdef SUBDISP_HAVE_RENDER
Runner addRender(CLI::App& app);
Runner addSilhouette(CLI::App& app);
#endif

// One line on stderr, "subdisp: message", and the exit code for failures.
int fail(const std::string& message);
void warn(const std::string& message);
// A live progress line on a terminal (replaced by the next one, and erased
// before a message); nothing when stderr is not a terminal, so that a
// failure is one line there (the results go to stdout line by line).
void progress(const std::string& line);
void clearProgress();
// The warnings of an adaptive result (lod.h: a limit stopped the refinement;
// the tolerance is not met and why), each a line with `prefix` before it.
void warnLodResult(const AdaptiveResult& r, double tolerancePx, const std::string& prefix = {});
// "--msaa N: this GL driver does at most M samples; ..." where M < N, and
// "... has no N-sample mode; rendered with M" where it rounded up.
void warnMsaa(int asked, int used);

}  // namespace subdisp::cli
