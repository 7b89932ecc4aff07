// Headless EGL backend. Only <epoxy/egl.h>: <EGL/egl.h> next to epoxy clashes.
#include <cstring>
#include <string>
#include <vector>

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include "render/context.h"

namespace subdisp {
namespace {

std::string eglErrorName(EGLint e) {
    switch (e) {
        case EGL_SUCCESS: return "EGL_SUCCESS";
        case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
        case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
        case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
        case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
        case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
        case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
        case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
        case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
        default: return "EGL error " + std::to_string(e);
    }
}

bool hasClientExtension(const char* name) {
    // Without EGL_EXT_client_extensions this query fails (returns null).
    const char* ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!ext) return false;
    size_t n = std::strlen(name);
    for (const char* p = ext; (p = std::strstr(p, name)) != nullptr; p += n)
        if ((p == ext || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    return false;
}

class EglContext final : public GLContext {
public:
    EglContext() = default;
    ~EglContext() override {
        if (display_ != EGL_NO_DISPLAY) {
            eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
            eglTerminate(display_);
        }
    }
    void makeCurrent() override { eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_); }

    Status create(const ContextOptions& opts) {
        std::string backend;
        std::string tried;
        auto noteFailure = [&](const char* what) {
            if (!tried.empty()) tried += "; ";
            tried += what;
        };
        // 1. Mesa's surfaceless platform (llvmpipe or a Mesa GPU driver).
        if (hasClientExtension("EGL_MESA_platform_surfaceless")) {
            display_ = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
            if (display_ != EGL_NO_DISPLAY && initialise()) backend = "egl-surfaceless";
            else noteFailure("surfaceless platform does not initialise");
        } else {
            noteFailure("no EGL_MESA_platform_surfaceless");
        }
        // 2. EGL devices (NVIDIA's headless EGL).
        if (backend.empty() && hasClientExtension("EGL_EXT_platform_device") &&
            hasClientExtension("EGL_EXT_device_enumeration")) {
            EGLDeviceEXT devices[8];
            EGLint n = 0;
            if (eglQueryDevicesEXT(8, devices, &n) && n > 0) {
                for (EGLint i = 0; i < n && backend.empty(); ++i) {
                    display_ = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
                    if (display_ != EGL_NO_DISPLAY && initialise()) backend = "egl-device";
                }
            }
            if (backend.empty()) noteFailure("no usable EGL device");
        }
        // 3. Whatever the default display is.
        if (backend.empty()) {
            display_ = eglGetDisplay(EGL_DEFAULT_DISPLAY);
            if (display_ != EGL_NO_DISPLAY && initialise()) backend = "egl-default";
            else noteFailure("no default EGL display");
        }
        if (backend.empty()) {
            display_ = EGL_NO_DISPLAY;
            return Error{"EGL: no display available for headless OpenGL (" + tried + "; " +
                         eglErrorName(eglGetError()) + ")"};
        }
        if (!eglBindAPI(EGL_OPENGL_API))
            return Error{"EGL: the driver has no desktop OpenGL API (" + eglErrorName(eglGetError()) + ")"};
        // No surface is used (EGL_KHR_surfaceless_context); the config only
        // has to be OpenGL-renderable.
        const EGLint configAttribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, 0, EGL_NONE};
        EGLConfig config = nullptr;
        EGLint numConfigs = 0;
        if (!eglChooseConfig(display_, configAttribs, &config, 1, &numConfigs) || numConfigs < 1) {
            const EGLint anyGl[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
            if (!eglChooseConfig(display_, anyGl, &config, 1, &numConfigs) || numConfigs < 1)
                return Error{"EGL: no OpenGL-renderable config (" + eglErrorName(eglGetError()) + ")"};
        }
        std::vector<EGLint> ctxAttribs = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                          EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT};
        if (opts.debug) ctxAttribs.insert(ctxAttribs.end(), {EGL_CONTEXT_OPENGL_DEBUG, EGL_TRUE});
        ctxAttribs.push_back(EGL_NONE);
        context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, ctxAttribs.data());
        if (context_ == EGL_NO_CONTEXT)
            return Error{"EGL: cannot create an OpenGL 4.5 core context (" + eglErrorName(eglGetError()) + ")"};
        if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
            return Error{"EGL: cannot make the context current without a surface (" + eglErrorName(eglGetError()) +
                         ")"};
        return initialise(backend, opts.debug);
    }

private:
    using GLContext::initialise;
    bool initialise() {
        EGLint major = 0, minor = 0;
        if (eglInitialize(display_, &major, &minor)) return true;
        display_ = EGL_NO_DISPLAY;
        return false;
    }
    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace

Result<std::unique_ptr<GLContext>> createHeadlessContext(const ContextOptions& opts) {
    auto ctx = std::make_unique<EglContext>();
    if (Status s = ctx->create(opts); !s) return s.error();
    return std::unique_ptr<GLContext>(std::move(ctx));
}

}  // namespace subdisp
