#include "render/context.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <epoxy/gl.h>

namespace subdisp {

bool ContextOptions::defaultDebug() {
    const char* e = std::getenv("SUBDISP_GL_DEBUG");
    if (e && *e) return std::strcmp(e, "0") != 0;
#ifdef NDEBUG
    return false;
#else
    return true;
#endif
}

namespace {

void GLAPIENTRY debugCallback(GLenum source, GLenum type, GLuint id, GLenum severity, GLsizei length,
                              const GLchar* message, const void* user) {
    if (severity == GL_DEBUG_SEVERITY_NOTIFICATION) return;
    const char* kind = type == GL_DEBUG_TYPE_ERROR                 ? "error"
                       : type == GL_DEBUG_TYPE_PERFORMANCE         ? "performance"
                       : type == GL_DEBUG_TYPE_DEPRECATED_BEHAVIOR ? "deprecated"
                       : type == GL_DEBUG_TYPE_UNDEFINED_BEHAVIOR  ? "undefined behaviour"
                                                                   : "message";
    std::fprintf(stderr, "subdisp: GL debug %s (%u): %.*s\n", kind, id, static_cast<int>(length), message);
}

std::string str(GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? reinterpret_cast<const char*>(s) : "";
}

}  // namespace

Status GLContext::initialise(const std::string& backend, bool debug) {
    info_.backend = backend;
    info_.vendor = str(GL_VENDOR);
    info_.renderer = str(GL_RENDERER);
    info_.version = str(GL_VERSION);
    info_.glsl = str(GL_SHADING_LANGUAGE_VERSION);
    if (epoxy_gl_version() < 45)
        return Error{backend + ": OpenGL 4.5 core is needed, the driver gives " + info_.version + " (" +
                     info_.renderer + ")"};
    info_.anisotropic = epoxy_has_gl_extension("GL_EXT_texture_filter_anisotropic") ||
                        epoxy_has_gl_extension("GL_ARB_texture_filter_anisotropic");
    if (info_.anisotropic) glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY_EXT, &info_.maxAnisotropy);
    glGetIntegerv(GL_MAX_SAMPLES, &info_.maxSamples);
    if (debug && epoxy_has_gl_extension("GL_KHR_debug")) {
        glEnable(GL_DEBUG_OUTPUT);
        glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
        glDebugMessageCallback(debugCallback, nullptr);
        glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DONT_CARE, 0, nullptr, GL_TRUE);
        info_.debugOutput = true;
    }
    // Every renderer pass assumes these.
    glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
    while (glGetError() != GL_NO_ERROR) {
    }
    return okStatus();
}

}  // namespace subdisp
