#include "render/shader.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include <opensubdiv/osd/glslPatchShaderSource.h>

namespace subdisp {

namespace fs = std::filesystem;

std::string shaderDirectory() {
    const char* env = std::getenv("SUBDISP_SHADER_DIR");
    if (env && *env) return env;
#ifdef SUBDISP_SHADER_DIR
    return SUBDISP_SHADER_DIR;
#else
    return "shaders";
#endif
}

namespace {

// `#include "osd:NAME"`: OpenSubdiv's GLSL patch code
// (Osd::GLSLPatchShaderSource): common, patch_basis, and the B-spline
// patch's vertex and tessellation-control stages.
bool osdSource(const std::string& name, std::string& text) {
    using Src = OpenSubdiv::Osd::GLSLPatchShaderSource;
    using Desc = OpenSubdiv::Far::PatchDescriptor;
    if (name == "osd:common") text = Src::GetCommonShaderSource();
    else if (name == "osd:patch_basis") text = Src::GetPatchBasisShaderSource();
    else if (name == "osd:bspline.vert") text = Src::GetVertexShaderSource(Desc::REGULAR);
    else if (name == "osd:bspline.tesc") text = Src::GetTessControlShaderSource(Desc::REGULAR);
    else return false;
    return true;
}

struct Preprocessor {
    std::string root;
    ShaderSource out;
    std::set<std::string> included;
    std::optional<Error> err;

    bool readFile(const std::string& path, std::string& text) {
        std::ifstream in(path, std::ios::binary);
        if (!in) return false;
        std::ostringstream ss;
        ss << in.rdbuf();
        text = ss.str();
        return true;
    }

    // `#include "x"` -> x; false when the line is not an include.
    static bool includeTarget(const std::string& line, std::string& target, bool& malformed) {
        size_t p = line.find_first_not_of(" \t");
        malformed = false;
        if (p == std::string::npos || line[p] != '#') return false;
        p = line.find_first_not_of(" \t", p + 1);
        if (p == std::string::npos || line.compare(p, 7, "include") != 0) return false;
        size_t q0 = line.find('"', p + 7), q1 = q0 == std::string::npos ? q0 : line.find('"', q0 + 1);
        if (q1 == std::string::npos) {
            malformed = true;
            return true;
        }
        target = line.substr(q0 + 1, q1 - q0 - 1);
        return true;
    }

    static bool isVersion(const std::string& line) {
        size_t p = line.find_first_not_of(" \t");
        if (p == std::string::npos || line[p] != '#') return false;
        p = line.find_first_not_of(" \t", p + 1);
        return p != std::string::npos && line.compare(p, 7, "version") == 0;
    }

    // Appends `path` (source-string `index`); `defines` only for the main file.
    bool emit(const std::string& path, const ShaderDefines* defines) {
        std::string text;
        if (!readFile(path, text)) {
            err = makeError(path, "cannot read shader");
            return false;
        }
        included.insert(fs::weakly_canonical(path).string());
        return emitText(path, text, defines);
    }

    // Appends `text`, named `path` in the source-string table.
    bool emitText(const std::string& path, const std::string& text, const ShaderDefines* defines) {
        int index = static_cast<int>(out.files.size());
        out.files.push_back(path);
        std::istringstream in(text);
        std::string line;
        int lineNo = 0;
        bool sawVersion = defines == nullptr;
        while (std::getline(in, line)) {
            ++lineNo;
            if (!line.empty() && line.back() == '\r') line.pop_back();
            if (!sawVersion) {
                std::string trimmed = line.substr(0, line.find("//"));
                if (trimmed.find_first_not_of(" \t") == std::string::npos) {
                    out.text += line + "\n";
                    continue;
                }
                if (!isVersion(line)) {
                    err = makeError(path, lineNo, "the first directive must be #version");
                    return false;
                }
                sawVersion = true;
                out.text += line + "\n";
                for (const auto& [name, value] : *defines)
                    out.text += "#define " + name + (value.empty() ? "" : " " + value) + "\n";
                out.text += "#line " + std::to_string(lineNo + 1) + " " + std::to_string(index) + "\n";
                continue;
            }
            std::string target;
            bool malformed = false;
            if (includeTarget(line, target, malformed)) {
                if (malformed) {
                    err = makeError(path, lineNo, "malformed #include (want #include \"file.glsl\")");
                    return false;
                }
                // A file, or OpenSubdiv's GLSL from the library ("osd:NAME").
                const bool osd = target.rfind("osd:", 0) == 0;
                std::string key, generated;
                fs::path found;
                if (osd) {
                    if (!osdSource(target, generated)) {
                        err = makeError(path, lineNo, "cannot include \"" + target + "\": no such OpenSubdiv source");
                        return false;
                    }
                    key = target;
                } else {
                    fs::path local = fs::path(path).parent_path() / target;
                    found = fs::exists(local) ? local : fs::path(root) / target;
                    if (!fs::exists(found)) {
                        err = makeError(path, lineNo, "cannot include \"" + target + "\": no such file");
                        return false;
                    }
                    key = fs::weakly_canonical(found).string();
                }
                if (!included.count(key)) {
                    int next = static_cast<int>(out.files.size());
                    out.text += "#line 1 " + std::to_string(next) + "\n";
                    included.insert(key);
                    if (!(osd ? emitText(target, generated, nullptr) : emit(found.lexically_normal().string(), nullptr)))
                        return false;
                    out.text += "#line " + std::to_string(lineNo + 1) + " " + std::to_string(index) + "\n";
                } else {
                    out.text += "\n";  // keeps the numbering of this file
                }
                continue;
            }
            out.text += line + "\n";
        }
        if (!sawVersion) {
            err = makeError(path, "shader has no #version directive");
            return false;
        }
        return true;
    }
};

}  // namespace

Result<ShaderSource> loadShaderSource(const std::string& dir, const std::string& file, const ShaderDefines& defines) {
    Preprocessor pp;
    pp.root = dir;
    std::string path = (fs::path(dir) / file).lexically_normal().string();
    if (!fs::exists(path)) return makeError(path, "cannot read shader: no such file (shader folder " + dir +
                                                      "; set SUBDISP_SHADER_DIR to move it)");
    if (!pp.emit(path, &defines)) return *pp.err;
    return std::move(pp.out);
}

std::string mapShaderLog(const std::string& log, const ShaderSource& src) {
    // Mesa: "0:12(5): error: ..."; NVIDIA: "0(12) : error C0000: ..."; others "ERROR: 0:12: ...".
    static const std::regex mesa(R"(^(\s*)(?:ERROR: )?(\d+):(\d+)(?:\(\d+\))?:\s*)");
    static const std::regex nvidia(R"(^(\s*)(\d+)\((\d+)\)\s*:\s*)");
    std::istringstream in(log);
    std::string line, out;
    while (std::getline(in, line)) {
        std::smatch m;
        if (std::regex_search(line, m, mesa) || std::regex_search(line, m, nvidia)) {
            size_t idx = std::stoul(m[2].str());
            std::string file = idx < src.files.size() ? src.files[idx] : "source " + m[2].str();
            line = m[1].str() + file + ":" + m[3].str() + ": " + m.suffix().str();
        }
        if (!out.empty()) out += "\n";
        out += line;
    }
    return out;
}

namespace {

// The first line of the log that reads like an error (else the first line),
// plus a count of further error lines.
std::string firstError(const std::string& mapped) {
    std::istringstream in(mapped);
    std::string line, first, any;
    int errors = 0;
    while (std::getline(in, line)) {
        if (line.find_first_not_of(" \t") == std::string::npos) continue;
        if (any.empty()) any = line;
        if (line.find("error") != std::string::npos || line.find("ERROR") != std::string::npos) {
            if (first.empty()) first = line;
            ++errors;
        }
    }
    if (first.empty()) first = any.empty() ? "unknown error (empty log)" : any;
    size_t p = first.find_first_not_of(" \t");
    first = first.substr(p);
    if (errors > 1) first += " (+" + std::to_string(errors - 1) + " more)";
    return first;
}

Result<gl::Shader> compile(GLenum stage, const ShaderSource& src) {
    GLuint name = glCreateShader(stage);
    gl::Shader sh(name);
    if (!name) return makeError(src.files[0], "cannot create a shader object");
    const char* text = src.text.c_str();
    glShaderSource(name, 1, &text, nullptr);
    glCompileShader(name);
    GLint ok = GL_FALSE;
    glGetShaderiv(name, GL_COMPILE_STATUS, &ok);
    if (ok) return sh;
    GLint len = 0;
    glGetShaderiv(name, GL_INFO_LOG_LENGTH, &len);
    std::string log(static_cast<size_t>(std::max(len, 1)), '\0');
    glGetShaderInfoLog(name, len, nullptr, log.data());
    log.resize(std::strlen(log.c_str()));
    std::string first = firstError(mapShaderLog(log, src));
    // Positions are mapped to "FILE:LINE: ..."; a log without one names the main file.
    if (first.find(':') == std::string::npos || first.rfind(src.files[0], 0) != 0) {
        bool hasFile = false;
        for (const auto& f : src.files) hasFile = hasFile || first.rfind(f, 0) == 0;
        if (!hasFile) first = src.files[0] + ": " + first;
    }
    return Error{first};
}

}  // namespace

Result<gl::Program> buildProgram(const ProgramDesc& desc) {
    std::string dir = desc.dir.empty() ? shaderDirectory() : desc.dir;
    auto vs = loadShaderSource(dir, desc.vertex, desc.defines);
    if (!vs) return vs.error();
    auto fsrc = loadShaderSource(dir, desc.fragment, desc.defines);
    if (!fsrc) return fsrc.error();
    gl::takeErrors();
    auto v = compile(GL_VERTEX_SHADER, vs.value());
    if (!v) return v.error();
    auto f = compile(GL_FRAGMENT_SHADER, fsrc.value());
    if (!f) return f.error();
    std::vector<gl::Shader> tess;
    for (auto [stage, file] : {std::pair{GL_TESS_CONTROL_SHADER, &desc.tessControl},
                               std::pair{GL_TESS_EVALUATION_SHADER, &desc.tessEval}}) {
        if (file->empty()) continue;
        auto src = loadShaderSource(dir, *file, desc.defines);
        if (!src) return src.error();
        auto t = compile(stage, src.value());
        if (!t) return t.error();
        tess.push_back(std::move(t.value()));
    }
    GLuint name = glCreateProgram();
    gl::Program prog(name);
    if (!name) return Error{"cannot create a GL program"};
    glAttachShader(name, v->id());
    for (const gl::Shader& t : tess) glAttachShader(name, t.id());
    glAttachShader(name, f->id());
    glLinkProgram(name);
    GLint ok = GL_FALSE;
    glGetProgramiv(name, GL_LINK_STATUS, &ok);
    glDetachShader(name, v->id());
    for (const gl::Shader& t : tess) glDetachShader(name, t.id());
    glDetachShader(name, f->id());
    if (!ok) {
        GLint len = 0;
        glGetProgramiv(name, GL_INFO_LOG_LENGTH, &len);
        std::string log(static_cast<size_t>(std::max(len, 1)), '\0');
        glGetProgramInfoLog(name, len, nullptr, log.data());
        log.resize(std::strlen(log.c_str()));
        return Error{vs->files[0] + " + " + fsrc->files[0] + ": link error: " + firstError(log)};
    }
    if (Status s = gl::checkErrors("building " + desc.vertex + " + " + desc.fragment); !s) return s.error();
    return prog;
}

}  // namespace subdisp
