// GLSL from files (STYLE.md §8): a small #include resolver that keeps error
// line numbers right, #define variants prepended at load, and program
// building whose errors name the FILE:LINE the user has to open.
//
// Preprocessing rules (loadShaderSource):
// * The main file's first directive must be `#version ...`. The defines
//   follow it, one `#define NAME VALUE` each, then `#line` restores the
//   file's own numbering.
// * `#include "osd:NAME"` is replaced by OpenSubdiv's GLSL patch code of
//   that name (common, patch_basis, bspline.vert, bspline.tesc), taken
//   from Osd::GLSLPatchShaderSource at run time.
// * `#include "name.glsl"` (a line of its own) is replaced by that file,
//   looked up relative to the including file's folder and then the shader
//   root. Each file is included at most once per shader (include guards are
//   implicit); an include cycle is therefore harmless. A missing file is an
//   error "FILE:LINE: cannot include ...".
// * Every file gets a source-string number (the main file is 0); `#line`
//   directives with that number are emitted around each include, so the
//   compiler's "N:L" positions map back to files[N], line L.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/result.h"
#include "render/gl_objects.h"

namespace subdisp {

using ShaderDefines = std::vector<std::pair<std::string, std::string>>;  // NAME, VALUE ("" allowed)

// The shader folder: $SUBDISP_SHADER_DIR when set and non-empty (relocated
// or installed binaries), else the source tree's shaders/ (compile-time
// SUBDISP_SHADER_DIR).
std::string shaderDirectory();

struct ShaderSource {
    std::string text;                // what is handed to glShaderSource
    std::vector<std::string> files;  // source-string number -> path
};

Result<ShaderSource> loadShaderSource(const std::string& dir, const std::string& file, const ShaderDefines& defines);

// Rewrites the compiler log's positions ("0:12(5): error", Mesa; "0(12) :
// error", NVIDIA) into "FILE:12: error". Lines without a position stay.
std::string mapShaderLog(const std::string& log, const ShaderSource& src);

struct ProgramDesc {
    std::string vertex, fragment;  // file names inside dir
    ShaderDefines defines;
    std::string dir;               // "" = shaderDirectory()
    // Optional tessellation stages (both or neither).
    std::string tessControl, tessEval;
};

// Compiles and links. Errors: "FILE: cannot read shader", "FILE:LINE: ...
// (the first compiler error, positions mapped; "+N more" when there are
// more)", "VERT + FRAG: link error: ...". Needs a current GL context.
Result<gl::Program> buildProgram(const ProgramDesc& desc);

}  // namespace subdisp
