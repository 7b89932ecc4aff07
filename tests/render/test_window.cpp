// The GLFW window backend (what subdisp-view uses): the renderer drawing into
// a window's default framebuffer, sRGB-encoded in the shader, gives the same
// pixels as the offscreen path. Needs an X display: skipped without DISPLAY;
// ctest runs it once more under Xvfb (tests/cli/with_xvfb.sh) when Xvfb exists.
#include <gtest/gtest.h>

#include <cstdlib>

#include <epoxy/gl.h>

#include "render/context.h"
#include "render/offscreen.h"
#include "render/render_target.h"
#include "render/renderer.h"

namespace subdisp {
namespace {

TEST(Window, RendersLikeTheOffscreenPath) {
    const char* display = std::getenv("DISPLAY");
    if (!display || !*display) GTEST_SKIP() << "no DISPLAY (run under Xvfb: tests/cli/with_xvfb.sh)";
    WindowOptions wo;
    wo.width = 96;
    wo.height = 64;
    wo.samples = 0;
    wo.visible = false;
    auto win = createWindowContext(wo);
    ASSERT_TRUE(win.ok()) << win.error().message;
    EXPECT_EQ((*win)->info().backend, "glfw");
    EXPECT_NE((*win)->window(), nullptr);
    glm::ivec2 fb = (*win)->framebufferSize();
    ASSERT_GT(fb.x, 0);
    auto r = Renderer::create();
    ASSERT_TRUE(r.ok()) << r.error().message;
    SceneEnvironment se;
    se.type = "equirect";
    se.file = SUBDISP_MODELS "/envmaps/equirect/venice_sunset_1k.hdr";
    auto env = Environment::load(se);
    ASSERT_TRUE(env.ok()) << env.error().message;
    DrawInputs in;
    in.environment = &env.value();
    auto cam = Camera::make({0, 0, 0}, {0.3, 0.05, -1}, {0, 1, 0}, 60, fb.x, fb.y);
    ASSERT_TRUE(cam.ok());
    in.camera = cam.value();
    RenderSettings s;
    s.encodeSrgb = true;
    s.viewport = fb;
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    ASSERT_TRUE(r->draw(in, s).ok());
    std::vector<unsigned char> px(static_cast<size_t>(fb.x) * fb.y * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, fb.x, fb.y, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
    OffscreenOptions o;
    o.width = fb.x;
    o.height = fb.y;
    auto off = renderOffscreen(r.value(), in, RenderSettings{}, o);
    ASSERT_TRUE(off.ok()) << off.error().message;
    Image shown = toDisplay(off->color, true);
    int worst = 0;
    for (int y = 0; y < fb.y; ++y)
        for (int x = 0; x < fb.x; ++x)
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::abs(px[(static_cast<size_t>(y) * fb.x + x) * 4 + c] -
                                                 static_cast<int>(std::lround(255 * shown.at(x, y, c)))));
    EXPECT_LE(worst, 1);
    (*win)->swapBuffers();
}

}  // namespace
}  // namespace subdisp
