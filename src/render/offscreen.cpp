#include "render/offscreen.h"

#include <chrono>

#include <epoxy/gl.h>

#include "render/render_target.h"

namespace subdisp {

Result<OffscreenImages> renderOffscreen(Renderer& r, const DrawInputs& in, const RenderSettings& s,
                                        const OffscreenOptions& o) {
    auto rt = RenderTarget::create(o.width, o.height, o.samples);
    if (!rt) return rt.error();
    DrawInputs local = in;
    local.camera.width = o.width;
    local.camera.height = o.height;
    RenderSettings settings = s;
    settings.viewport = {o.width, o.height};
    settings.encodeSrgb = false;
    if (Status st = r.prepare(local, settings); !st) return st.error();
    rt->bind();
    glFinish();
    auto t0 = std::chrono::steady_clock::now();
    if (Status st = r.draw(local, settings); !st) return st.error();
    if (Status st = rt->resolve(); !st) return st.error();
    glFinish();
    OffscreenImages out;
    out.drawMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    out.samples = rt->samples();
    out.color = rt->readColor();
    if (o.depth) out.depth = rt->readViewDepth(local.camera);
    if (o.coverage) out.coverage = rt->readCoverage();
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (Status st = gl::checkErrors("reading back the image"); !st) return st.error();
    return out;
}

Result<SceneAssets> SceneAssets::load(const PreparedScene& ps) {
    SceneAssets a;
    auto m = Material::load(ps.scene.material);
    if (!m) return m.error();
    a.material = std::move(m.value());
    auto e = Environment::load(ps.scene.environment);
    if (!e) return e.error();
    a.environment = std::move(e.value());
    if (ps.height) {
        auto h = HeightTexture::create(*ps.height, ps.scene.height.scale, ps.scene.height.midlevel);
        if (!h) return makeError(ps.scene.height.map, h.error().message);
        a.height = std::move(h.value());
    }
    return a;
}

}  // namespace subdisp
