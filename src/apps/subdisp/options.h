// Option groups shared by the subcommands: what to load (scene file or
// mesh/height flags), the camera, and the level-of-detail settings. Flags
// override the scene file field by field.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/lod.h"
#include "core/result.h"
#include "core/scene.h"

namespace subdisp::cli {

struct SceneArgs {
    std::string scene, mesh, height, scheme, wrap, filter;
    std::optional<double> heightScale, midlevel;
    std::vector<double> uvScale;
};
// --scene --mesh --height --height-scale --midlevel --wrap --scheme --uv-scale
void addSceneOptions(CLI::App& app, SceneArgs& a);

struct CameraArgs {
    std::vector<double> eye, target, up;
    std::optional<double> fov;
    std::string size;  // "WxH"
};
// --eye x,y,z --target x,y,z --up x,y,z --fov DEG --size WxH
void addCameraOptions(CLI::App& app, CameraArgs& a);

struct LodArgs {
    std::optional<double> tolerance;
    std::optional<int> maxRate;
    std::string cull = "reduce";
    int threads = 0;
    bool noMeasure = false;
    int patchLevel = -1;
    std::optional<double> silhouetteFactor;
    std::optional<double> memoryLimitGiB;
};
// --tolerance PX --max-rate N --cull reduce|drop|none --threads N --no-measure --patch-level K
// --silhouette-factor F --memory-limit GIB
void addLodOptions(CLI::App& app, LodArgs& a);

// Scene file (if any) + overrides. Needs --scene or --mesh.
Result<Scene> buildScene(const SceneArgs& s, const CameraArgs& c);
LodOptions lodOptions(const LodArgs& a, const Scene& scene);

// Validators for floating-point flags. CLI::Range and CLI::PositiveNumber
// let NaN through (every comparison with it is false) and print their
// bounds with 300 digits; these require a finite number and name the bound.
CLI::Validator finiteNumber();                  // any finite value
CLI::Validator finiteRange(double lo, double hi);  // lo <= x <= hi
CLI::Validator finitePositive(double hi = 1e30);   // 0 < x <= hi
CLI::Validator nonEmpty();                        // an output path given as "" (it wrote nothing, silently)

// The outputs, checked before any work: each output flag its own file, none
// of them an input (`--out x.exr --depth x.exr` wrote the picture, then the
// depth over it, and said it had written the picture), and each in an
// existing directory that can be written, not itself a directory (a bad
// --stats path was found after minutes of work). `outputs` and `inputs` are
// (what to call it, path) pairs; empty paths are skipped. Paths are compared
// after resolving "..", "." and symbolic links of the parts that exist.
struct NamedPath {
    std::string name, path;
};
Status checkOutputs(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs = {});
// The scene's input files (the scene file, the mesh, the height map and the
// material maps), for checkOutputs.
std::vector<NamedPath> sceneInputs(const Scene& scene);

// The input the running command reads (the mesh, else the scene or suite
// file), for messages about failures that have no file of their own (out
// of memory, a tessellation too large to index). Set by buildScene().
std::string& currentInput();

// Parses the command line. Returns nothing to go on, or the exit code to
// stop with: 0 after --help / --version (printed by CLI11), or what
// `fail` returns for a bad argument (given "MESSAGE (see --help)").
std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv,
                                    const std::function<int(const std::string&)>& fail);

}  // namespace subdisp::cli
