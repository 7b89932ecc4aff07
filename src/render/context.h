// OpenGL contexts: one interface, two backends (Filament's platform split).
//
// * Headless: EGL on Mesa's surfaceless platform (llvmpipe on machines
//   without a GPU), falling back to EGL_EXT_platform_device (NVIDIA's
//   headless EGL) and then to the default display. There is no default
//   framebuffer: draw into a RenderTarget (render_target.h).
// * Window: GLFW (X11; Xvfb works). The default framebuffer is the window.
//
// Both give an OpenGL 4.5 core context (what the renderer needs: direct
// state access, SSBOs read by gl_PrimitiveID, multisample FBOs). Creation
// makes the context current on the calling thread; a context must be current
// on the thread that uses any GL object made with it. Destroying the context
// object destroys the context, so GL objects must be destroyed first.
#pragma once

#include <memory>
#include <string>

#include <glm/vec2.hpp>

#include "core/result.h"

struct GLFWwindow;

namespace subdisp {

struct ContextInfo {
    std::string vendor, renderer, version, glsl;
    bool debugOutput = false;        // GL debug messages are forwarded to stderr
    bool anisotropic = false;        // GL_EXT/ARB_texture_filter_anisotropic
    float maxAnisotropy = 1.0f;
    int maxSamples = 1;              // GL_MAX_SAMPLES
    std::string backend;             // "egl-surfaceless", "egl-device", "egl-default", "glfw"
};

struct ContextOptions {
    // GL debug output (KHR_debug, synchronous, messages of medium and high
    // severity to stderr). Default: on in debug builds (no NDEBUG), or when
    // the environment variable SUBDISP_GL_DEBUG=1.
    bool debug = defaultDebug();
    static bool defaultDebug();
};

class GLContext {
public:
    virtual ~GLContext() = default;
    GLContext(const GLContext&) = delete;
    GLContext& operator=(const GLContext&) = delete;

    virtual void makeCurrent() = 0;
    const ContextInfo& info() const { return info_; }
    // Window backends: the default framebuffer's size in pixels; headless: 0.
    virtual glm::ivec2 framebufferSize() const { return {0, 0}; }
    virtual void swapBuffers() {}
    // The GLFW window (null for headless contexts).
    virtual GLFWwindow* window() const { return nullptr; }

protected:
    GLContext() = default;
    // Fills info_ and installs the debug callback; the context is current.
    Status initialise(const std::string& backend, bool debug);
    ContextInfo info_;
};

// Headless context. Fails (one line naming the failing EGL step and the EGL
// error) when no EGL display/context can be had, e.g. EGL is not installed,
// no vendor library is found, or the driver lacks OpenGL 4.5 core.
Result<std::unique_ptr<GLContext>> createHeadlessContext(const ContextOptions& opts = {});

struct WindowOptions {
    std::string title = "subdisp";
    int width = 1280, height = 720;
    int samples = 4;       // MSAA of the default framebuffer (0 = none)
    bool visible = true;
    bool vsync = true;
    bool srgb = false;     // request an sRGB-capable default framebuffer
    ContextOptions context;
};

// GLFW window with its context (glfwInit is called when needed and
// glfwTerminate when the last window goes). Fails without a display.
Result<std::unique_ptr<GLContext>> createWindowContext(const WindowOptions& opts = {});

}  // namespace subdisp
