// GLFW window backend (the viewer's).
#include <string>

#include <epoxy/gl.h>
// After epoxy: GLFW must not include a GL header of its own.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "render/context.h"

namespace subdisp {
namespace {

int g_windows = 0;           // live GLFW windows made here
std::string g_glfwError;     // last message from the error callback

void errorCallback(int code, const char* message) { g_glfwError = message ? message : "unknown GLFW error"; }

class GlfwContext final : public GLContext {
public:
    GlfwContext() = default;
    ~GlfwContext() override {
        if (window_) {
            glfwDestroyWindow(window_);
            if (--g_windows == 0) glfwTerminate();
        }
    }
    void makeCurrent() override { glfwMakeContextCurrent(window_); }
    glm::ivec2 framebufferSize() const override {
        int w = 0, h = 0;
        glfwGetFramebufferSize(window_, &w, &h);
        return {w, h};
    }
    void swapBuffers() override { glfwSwapBuffers(window_); }
    GLFWwindow* window() const override { return window_; }

    Status create(const WindowOptions& o) {
        glfwSetErrorCallback(errorCallback);
        if (g_windows == 0 && !glfwInit())
            return Error{"GLFW: cannot initialise (" + g_glfwError + "); is DISPLAY set? (Xvfb :99 & DISPLAY=:99)"};
        glfwDefaultWindowHints();
        glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
        glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
        glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
        glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
        glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, o.context.debug ? GLFW_TRUE : GLFW_FALSE);
        glfwWindowHint(GLFW_SAMPLES, o.samples);
        glfwWindowHint(GLFW_SRGB_CAPABLE, o.srgb ? GLFW_TRUE : GLFW_FALSE);
        glfwWindowHint(GLFW_VISIBLE, o.visible ? GLFW_TRUE : GLFW_FALSE);
        window_ = glfwCreateWindow(o.width, o.height, o.title.c_str(), nullptr, nullptr);
        if (!window_) {
            if (g_windows == 0) glfwTerminate();
            return Error{"GLFW: cannot create an OpenGL 4.5 core window (" + g_glfwError + ")"};
        }
        ++g_windows;
        glfwMakeContextCurrent(window_);
        glfwSwapInterval(o.vsync ? 1 : 0);
        return initialise("glfw", o.context.debug);
    }

private:
    GLFWwindow* window_ = nullptr;
};

}  // namespace

Result<std::unique_ptr<GLContext>> createWindowContext(const WindowOptions& opts) {
    auto ctx = std::make_unique<GlfwContext>();
    if (Status s = ctx->create(opts); !s) return s.error();
    return std::unique_ptr<GLContext>(std::move(ctx));
}

}  // namespace subdisp
