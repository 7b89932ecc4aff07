#include "render/renderer.h"

#include <cmath>

#include <epoxy/gl.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "render/shader.h"

namespace subdisp {

const char* renderModeName(RenderMode m) {
    switch (m) {
        case RenderMode::Displaced: return "displaced";
        case RenderMode::Parallax: return "parallax";
        case RenderMode::NormalMap: return "normal";
        case RenderMode::Flat: return "flat";
    }
    return "?";
}
const char* parallaxKindName(ParallaxKind k) {
    switch (k) {
        case ParallaxKind::Offset: return "offset";
        case ParallaxKind::Steep: return "steep";
        case ParallaxKind::Occlusion: return "pom";
    }
    return "?";
}
const char* debugViewName(DebugView d) {
    switch (d) {
        case DebugView::None: return "none";
        case DebugView::Normals: return "normals";
        case DebugView::Tangents: return "tangents";
        case DebugView::UV: return "uv";
        case DebugView::Rates: return "rates";
    }
    return "?";
}
bool parseRenderMode(const std::string& s, RenderMode& out) {
    for (RenderMode m : {RenderMode::Displaced, RenderMode::Parallax, RenderMode::NormalMap, RenderMode::Flat})
        if (s == renderModeName(m)) return out = m, true;
    return false;
}
bool parseParallaxKind(const std::string& s, ParallaxKind& out) {
    for (ParallaxKind k : {ParallaxKind::Offset, ParallaxKind::Steep, ParallaxKind::Occlusion})
        if (s == parallaxKindName(k)) return out = k, true;
    return false;
}
bool parseDebugView(const std::string& s, DebugView& out) {
    for (DebugView d : {DebugView::None, DebugView::Normals, DebugView::Tangents, DebugView::UV, DebugView::Rates})
        if (s == debugViewName(d)) return out = d, true;
    return false;
}

Lights Lights::fromScene(const SceneLight& l) {
    Lights L;
    L.direction = l.direction;
    L.color = l.color;
    L.intensity = l.intensity;
    L.ambient = l.ambient;
    L.point = l.hasPoint && l.pointIntensity != 0.0;
    L.pointPosition = l.pointPosition;
    L.pointColor = l.pointColor;
    L.pointIntensity = l.pointIntensity;
    return L;
}

glm::mat4 viewProjection(const Camera& cam, glm::dvec3 origin) {
    glm::dmat4 m = cam.projection() * cam.view() * glm::translate(glm::dmat4(1.0), origin);
    return glm::mat4(m);
}

namespace {

int envIndex(const Environment* e) {
    if (!e) return 0;
    switch (e->type) {
        case EnvironmentType::Sphere: return 1;
        case EnvironmentType::Cube: return 2;
        case EnvironmentType::Equirect: return 3;
        default: return 0;
    }
}

// Uniform setters by name (-1 locations are ignored by GL, so a variant
// without a uniform is fine).
struct U {
    GLuint p;
    GLint loc(const char* n) const { return glGetUniformLocation(p, n); }
    void f(const char* n, double v) const { glProgramUniform1f(p, loc(n), static_cast<float>(v)); }
    void i(const char* n, int v) const { glProgramUniform1i(p, loc(n), v); }
    void b(const char* n, bool v) const { glProgramUniform1i(p, loc(n), v ? 1 : 0); }
    void v2(const char* n, glm::dvec2 v) const {
        glProgramUniform2f(p, loc(n), static_cast<float>(v.x), static_cast<float>(v.y));
    }
    void v3(const char* n, glm::dvec3 v) const {
        glProgramUniform3f(p, loc(n), static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z));
    }
    void m4(const char* n, const glm::mat4& m) const { glProgramUniformMatrix4fv(p, loc(n), 1, GL_FALSE, &m[0][0]); }
};

}  // namespace

struct Renderer::Impl {
    std::string dir;
    std::map<std::string, gl::Program> programs;
    gl::VertexArray emptyVao;

    int64_t lastPrimitives = -1;

    Result<GLuint> program(const std::string& vert, const std::string& frag, const ShaderDefines& defines,
                           bool tessellated = false) {
        std::string key = vert + "|" + frag + (tessellated ? "|tess" : "");
        for (const auto& [k, v] : defines) key += "|" + k + "=" + v;
        auto it = programs.find(key);
        if (it != programs.end()) return it->second.id();
        ProgramDesc desc{vert, frag, defines, dir, "", ""};
        if (tessellated) {
            desc.tessControl = "patch.tesc";
            desc.tessEval = "patch.tese";
        }
        auto p = buildProgram(desc);
        if (!p) return p.error();
        GLuint id = p->id();
        // OpenSubdiv declares its patch-parameter buffer without a binding.
        if (tessellated) glProgramUniform1i(id, glGetUniformLocation(id, "OsdPatchParamBuffer"), 8);
        programs.emplace(key, std::move(p.value()));
        return id;
    }

    static ShaderDefines surfaceDefines(const DrawInputs& in, const RenderSettings& s) {
        ShaderDefines d;
        if (s.mode == RenderMode::Parallax) {
            d.push_back({"MODE_PARALLAX", "1"});
            d.push_back({"PARALLAX_KIND", std::to_string(static_cast<int>(s.parallax))});
        }
        d.push_back({"ENV_TYPE", std::to_string(envIndex(in.environment))});
        d.push_back({"DEBUG_VIEW", std::to_string(static_cast<int>(s.debug))});
        return d;
    }
    static ShaderDefines backgroundDefines(const DrawInputs& in) {
        return {{"ENV_TYPE", std::to_string(envIndex(in.environment))}};
    }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;
Renderer::~Renderer() = default;

Result<Renderer> Renderer::create(const RendererOptions& opts) {
    Renderer r;
    r.impl_->dir = opts.shaderDir.empty() ? shaderDirectory() : opts.shaderDir;
    auto vao = gl::createVertexArray();
    if (!vao) return vao.error();
    r.impl_->emptyVao = std::move(vao.value());
    DrawInputs none;
    if (Status s = r.prepare(none, RenderSettings{}); !s) return s.error();
    return r;
}

Status Renderer::prepare(const DrawInputs& in, const RenderSettings& s) {
    if (auto p = impl_->program("background.vert", "background.frag", Impl::backgroundDefines(in)); !p)
        return p.error();
    if (auto p = impl_->program("surface.vert", "surface.frag", Impl::surfaceDefines(in, s)); !p) return p.error();
    if (in.patches)
        if (auto p = impl_->program("patch.vert", "surface.frag", Impl::surfaceDefines(in, s), true); !p)
            return p.error();
    if (s.wireframe)
        if (auto p = impl_->program("surface.vert", "wireframe.frag", {}); !p) return p.error();
    return okStatus();
}

Status Renderer::draw(const DrawInputs& in, const RenderSettings& s) {
    if (s.mode == RenderMode::Parallax && (in.mesh || in.patches) && !in.height)
        return Error{"parallax mode needs a height map (none was given)"};
    if (in.patches && !(s.tessEdgePx > 0.0f))
        return Error{"the tessellated edge length must be > 0 pixels"};
    impl_->lastPrimitives = -1;
    if (Status st = prepare(in, s); !st) return st;
    gl::takeErrors();
    const Camera& cam = in.camera;
    if (s.viewport.x > 0 && s.viewport.y > 0) glViewport(0, 0, s.viewport.x, s.viewport.y);
    GLint vp[4] = {0, 0, 1, 1};
    glGetIntegerv(GL_VIEWPORT, vp);

    glDisable(GL_FRAMEBUFFER_SRGB);  // encoding, if any, is the shader's (encodeSrgb)
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glDisable(GL_SCISSOR_TEST);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_TRUE);
    if (s.clear) {
        glm::vec3 c = s.clearColor * s.exposure;
        if (s.encodeSrgb)
            for (int k = 0; k < 3; ++k) c[k] = static_cast<float>(linearToSrgb(c[k]));
        const float clear0[4] = {c.x, c.y, c.z, 1.0f};
        const float zero[4] = {0, 0, 0, 0};
        const float one = 1.0f;
        glClearBufferfv(GL_COLOR, 0, clear0);
        GLint buf1 = GL_NONE;
        glGetIntegerv(GL_DRAW_BUFFER1, &buf1);
        if (buf1 != GL_NONE) glClearBufferfv(GL_COLOR, 1, zero);
        glClearBufferfv(GL_DEPTH, 0, &one);
    }

    const Environment* env = in.environment && in.environment->type != EnvironmentType::None ? in.environment : nullptr;
    auto bindEnv = [&](const U& u) {
        if (!env) return;
        u.f("u_envIntensity", env->intensity);
        for (GLuint k = 0; k < 3; ++k) glBindTextureUnit(5 + k, env->levels[k].id());
    };

    // ---- background ----
    // Debug views write data, not light: no environment picture behind them.
    if (env && s.background && env->background && s.debug == DebugView::None) {
        auto p = impl_->program("background.vert", "background.frag", Impl::backgroundDefines(in));
        if (!p) return p.error();
        U u{p.value()};
        glm::dvec3 f = cam.forward();
        glm::dvec3 r = glm::normalize(glm::cross(f, cam.up));
        glm::dvec3 up = glm::cross(r, f);
        double ty = std::tan(glm::radians(cam.fovyDeg) * 0.5);
        double aspect = static_cast<double>(vp[2]) / std::max(vp[3], 1);
        u.v3("u_camForward", f);
        u.v3("u_camRight", r * ty * aspect);
        u.v3("u_camUp", up * ty);
        u.v2("u_viewportSize", glm::dvec2(vp[2], vp[3]));
        u.v2("u_viewportOrigin", glm::dvec2(vp[0], vp[1]));
        u.f("u_exposure", s.exposure);
        u.b("u_encodeSrgb", s.encodeSrgb);
        bindEnv(u);
        glDisable(GL_DEPTH_TEST);
        glDepthMask(GL_FALSE);
        glUseProgram(u.p);
        glBindVertexArray(impl_->emptyVao.id());
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glBindVertexArray(0);
        glDepthMask(GL_TRUE);
    }

    // ---- surface ----
    const bool patches = in.patches && in.patches->numPatches() > 0;
    if (patches || (in.mesh && in.mesh->numTriangles() > 0)) {
        auto p = patches ? impl_->program("patch.vert", "surface.frag", Impl::surfaceDefines(in, s), true)
                         : impl_->program("surface.vert", "surface.frag", Impl::surfaceDefines(in, s));
        if (!p) return p.error();
        U u{p.value()};
        glm::dvec3 origin = patches ? in.patches->origin() : in.mesh->origin();
        glm::mat4 vpm = viewProjection(cam, origin);
        u.m4("u_viewProj", vpm);
        if (patches) {
            u.m4("u_modelView", glm::mat4(cam.view() * glm::translate(glm::dmat4(1.0), origin)));
            u.m4("u_projection", glm::mat4(cam.projection()));
            u.f("u_tessLevel", std::max(vp[3], 1) / (2.0 * s.tessEdgePx));
            u.i("u_fvarType", in.patches->fvarPatchType());
            u.i("u_fvarStride", in.patches->fvarStride());
            // Displaced without a height map: the limit surface, as a CPU
            // mesh of a scene without one is.
            const bool displace = s.mode == RenderMode::Displaced && in.height;
            u.b("u_displace", displace);
            u.f("u_cullMargin", displace ? in.height->maxAbsOffset : 0.0f);
            if (displace) {
                const HeightTexture& h = *in.height;
                u.f("u_heightScale", h.scale);
                u.f("u_heightMid", h.midlevel);
                u.v2("u_heightTexel", glm::dvec2(1.0 / h.width, 1.0 / h.height));
                glBindTextureUnit(4, h.texture.id());
            }
        }
        u.v3("u_eye", cam.eye - origin);
        u.f("u_exposure", s.exposure);
        u.b("u_encodeSrgb", s.encodeSrgb && s.debug == DebugView::None);

        static const Material defaultMaterial{};
        const Material& m = in.material ? *in.material : defaultMaterial;
        const MaterialParams& mp = m.params;
        bool flat = s.mode == RenderMode::Flat;
        bool useNormal = !flat && m.normal &&
                         s.normalMap.value_or(s.mode == RenderMode::NormalMap);
        const bool albedo = !flat && m.albedo && s.useAlbedo, specular = !flat && m.specular && s.useSpecular,
                   ao = !flat && m.ao && s.useAo;
        u.b("u_hasAlbedo", albedo);
        u.b("u_hasSpecular", specular);
        u.b("u_hasNormal", useNormal);
        u.b("u_hasAo", ao);
        u.b("u_useNormalMap", useNormal);
        u.v3("u_baseColor", glm::dvec3(mp.baseColor));
        u.f("u_ka", mp.ka);
        u.f("u_kd", mp.kd);
        u.f("u_ks", mp.ks);
        u.f("u_shininess", mp.shininess);
        u.f("u_shininessMax", mp.shininessMax);
        u.f("u_reflectivity", std::clamp(mp.reflectivity, 0.0f, 1.0f));
        u.i("u_specularKind", static_cast<int>(mp.specularKind));
        u.b("u_specularScalesKs", mp.specularScalesKs);
        u.b("u_normalYUp", mp.normalYUp);
        u.f("u_normalStrength", mp.normalStrength);
        u.f("u_aoStrength", mp.aoStrength);
        u.b("u_aoDiffuse", mp.aoDiffuse);
        glBindTextureUnit(0, albedo ? m.albedo.id() : 0);
        glBindTextureUnit(1, specular ? m.specular.id() : 0);
        glBindTextureUnit(2, useNormal ? m.normal.id() : 0);
        glBindTextureUnit(3, ao ? m.ao.id() : 0);

        const Lights& L = in.lights;
        glm::dvec3 ld = glm::length(L.direction) > 0 ? glm::normalize(L.direction) : glm::dvec3(0, 0, 1);
        u.v3("u_lightDir", ld);
        u.v3("u_lightColor", L.color * L.intensity);
        u.v3("u_ambient", L.ambient);
        u.b("u_hasPoint", L.point);
        u.v3("u_pointPosition", L.pointPosition - origin);
        u.v3("u_pointColor", L.pointColor * L.pointIntensity);
        bindEnv(u);

        if (s.mode == RenderMode::Parallax) {
            const HeightTexture& h = *in.height;
            u.f("u_heightScale", h.scale);
            u.f("u_heightMid", h.midlevel);
            u.f("u_heightMin", h.minValue);
            u.f("u_heightMax", h.maxValue);
            u.v2("u_heightTexel", glm::dvec2(1.0 / h.width, 1.0 / h.height));
            u.i("u_minSteps", std::max(1, s.minSteps));
            u.i("u_maxSteps", std::max(std::max(1, s.minSteps), s.maxSteps));
            u.i("u_refineSteps", std::max(0, s.refineSteps));
            u.b("u_parallaxShadows", s.parallaxShadows);
            glBindTextureUnit(4, h.texture.id());
        }
        if (s.debug == DebugView::Rates) {
            u.b("u_hasTriangleValues", in.mesh->hasTriangleValues());
            u.f("u_rateMin", s.rateMin);
            u.f("u_rateMax", s.rateMax);
        }

        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        if (s.wireframe) {
            glEnable(GL_POLYGON_OFFSET_FILL);
            glPolygonOffset(1.0f, 1.0f);
        }
        glUseProgram(u.p);
        if (patches) {
            gl::Query q;
            if (s.countPrimitives) {
                auto made = gl::createQuery(GL_PRIMITIVES_GENERATED);
                if (!made) return made.error();
                q = std::move(made.value());
                glBeginQuery(GL_PRIMITIVES_GENERATED, q.id());
            }
            in.patches->draw();
            if (s.countPrimitives) {
                glEndQuery(GL_PRIMITIVES_GENERATED);
                GLuint64 n = 0;
                glGetQueryObjectui64v(q.id(), GL_QUERY_RESULT, &n);
                impl_->lastPrimitives = static_cast<int64_t>(n);
            }
        } else {
            in.mesh->draw();
        }
        glDisable(GL_POLYGON_OFFSET_FILL);

        if (s.wireframe && !patches) {
            auto wp = impl_->program("surface.vert", "wireframe.frag", {});
            if (!wp) return wp.error();
            U w{wp.value()};
            w.m4("u_viewProj", vpm);
            w.v3("u_wireColor", glm::dvec3(s.wireColor));
            w.f("u_exposure", s.exposure);
            w.b("u_encodeSrgb", s.encodeSrgb);
            glDepthFunc(GL_LEQUAL);
            glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
            glUseProgram(w.p);
            in.mesh->draw();
            glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
            glDepthFunc(GL_LESS);
        }
    }
    glUseProgram(0);
    for (GLuint unit = 0; unit < 8; ++unit) glBindTextureUnit(unit, 0);
    return gl::checkErrors("drawing");
}

int64_t Renderer::lastPrimitives() const { return impl_->lastPrimitives; }

}  // namespace subdisp
