#include "render/overlays.h"

#include <cstddef>
#include <vector>

#include <epoxy/gl.h>

#include "render/shader.h"

namespace subdisp {

namespace {
struct LineVertexGpu {
    float p[3], c[4];
};
static_assert(sizeof(LineVertexGpu) == 7 * sizeof(float));

void applyViewport(const OverlaySettings& s) {
    if (s.viewport.x > 0 && s.viewport.y > 0) glViewport(0, 0, s.viewport.x, s.viewport.y);
}

// Blending into attachment 0 only: attachment 1 is the coverage mask.
void beginBlend() {
    glEnablei(GL_BLEND, 0);
    glBlendFuncSeparatei(0, GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
    glDisablei(GL_BLEND, 1);
}
void endBlend() { glDisable(GL_BLEND); }
}  // namespace

Result<GpuLines> GpuLines::upload(std::span<const glm::dvec3> points, std::span<const glm::vec4> colors) {
    if (points.size() % 2 != 0) return Error{"lines: odd number of points (" + std::to_string(points.size()) + ")"};
    if (colors.size() != points.size())
        return Error{"lines: " + std::to_string(colors.size()) + " colours for " + std::to_string(points.size()) +
                     " points"};
    GpuLines g;
    g.numSegments_ = points.size() / 2;
    if (!points.empty()) {
        glm::dvec3 lo = points[0], hi = points[0];
        for (const auto& p : points) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        g.origin_ = 0.5 * (lo + hi);
    }
    std::vector<LineVertexGpu> verts(points.size());
    for (size_t i = 0; i < verts.size(); ++i) {
        glm::vec3 p(points[i] - g.origin_);
        verts[i] = {{p.x, p.y, p.z}, {colors[i].r, colors[i].g, colors[i].b, colors[i].a}};
    }
    auto vao = gl::createVertexArray();
    if (!vao) return vao.error();
    auto vb = gl::createBuffer(verts.size() * sizeof(LineVertexGpu), verts.data());
    if (!vb) return vb.error();
    GLuint a = vao->id();
    glVertexArrayVertexBuffer(a, 0, vb->id(), 0, sizeof(LineVertexGpu));
    glEnableVertexArrayAttrib(a, 0);
    glVertexArrayAttribFormat(a, 0, 3, GL_FLOAT, GL_FALSE, offsetof(LineVertexGpu, p));
    glVertexArrayAttribBinding(a, 0, 0);
    glEnableVertexArrayAttrib(a, 1);
    glVertexArrayAttribFormat(a, 1, 4, GL_FLOAT, GL_FALSE, offsetof(LineVertexGpu, c));
    glVertexArrayAttribBinding(a, 1, 0);
    if (Status s = gl::checkErrors("uploading lines"); !s) return s.error();
    g.vao_ = std::move(vao.value());
    g.vertices_ = std::move(vb.value());
    return g;
}

void GpuLines::draw() const {
    if (!vao_ || numSegments_ == 0) return;
    glBindVertexArray(vao_.id());
    glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(2 * numSegments_));
    glBindVertexArray(0);
}

Result<TriangleTint> TriangleTint::upload(std::span<const float> categories) {
    TriangleTint t;
    auto b = gl::createBuffer(categories.size_bytes(), categories.data());
    if (!b) return b.error();
    t.buffer_ = std::move(b.value());
    t.size_ = categories.size();
    return t;
}

Result<OverlayRenderer> OverlayRenderer::create(const RendererOptions& opts) {
    OverlayRenderer r;
    auto l = buildProgram(ProgramDesc{"lines.vert", "lines.frag", {}, opts.shaderDir, "", ""});
    if (!l) return l.error();
    auto t = buildProgram(ProgramDesc{"surface.vert", "tint.frag", {}, opts.shaderDir, "", ""});
    if (!t) return t.error();
    r.lines_ = std::move(l.value());
    r.tint_ = std::move(t.value());
    return r;
}

Status OverlayRenderer::drawLines(const GpuLines& lines, const Camera& cam, const LineStyle& style,
                                  const OverlaySettings& s) {
    if (lines.numSegments() == 0) return okStatus();
    gl::takeErrors();
    applyViewport(s);
    GLuint p = lines_.id();
    glm::mat4 vp = viewProjection(cam, lines.origin());
    glProgramUniformMatrix4fv(p, glGetUniformLocation(p, "u_viewProj"), 1, GL_FALSE, &vp[0][0]);
    glProgramUniform1f(p, glGetUniformLocation(p, "u_depthBias"), style.depthBias);
    glProgramUniform1f(p, glGetUniformLocation(p, "u_alpha"), style.alpha);
    glProgramUniform1f(p, glGetUniformLocation(p, "u_exposure"), s.exposure);
    glProgramUniform1i(p, glGetUniformLocation(p, "u_encodeSrgb"), s.encodeSrgb ? 1 : 0);
    if (style.depthTest || style.hiddenOnly) {
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(style.hiddenOnly ? GL_GREATER : GL_LEQUAL);
    } else {
        glDisable(GL_DEPTH_TEST);
    }
    glDepthMask(GL_FALSE);
    beginBlend();
    glUseProgram(p);
    lines.draw();
    glUseProgram(0);
    endBlend();
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    return gl::checkErrors("drawing overlay lines");
}

Status OverlayRenderer::drawTint(const GpuMesh& mesh, const TriangleTint& tint, const Camera& cam,
                                 const std::array<glm::vec4, 4>& palette, const OverlaySettings& s) {
    if (mesh.numTriangles() == 0) return okStatus();
    if (tint.size() != mesh.numTriangles())
        return Error{"tint: " + std::to_string(tint.size()) + " values for " + std::to_string(mesh.numTriangles()) +
                     " triangles"};
    gl::takeErrors();
    applyViewport(s);
    GLuint p = tint_.id();
    glm::mat4 vp = viewProjection(cam, mesh.origin());
    glProgramUniformMatrix4fv(p, glGetUniformLocation(p, "u_viewProj"), 1, GL_FALSE, &vp[0][0]);
    glProgramUniform4fv(p, glGetUniformLocation(p, "u_palette"), 4, &palette[0][0]);
    glProgramUniform1f(p, glGetUniformLocation(p, "u_exposure"), s.exposure);
    glProgramUniform1i(p, glGetUniformLocation(p, "u_encodeSrgb"), s.encodeSrgb ? 1 : 0);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_FALSE);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(-1.0f, -1.0f);
    beginBlend();
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, tint.buffer().id());
    glUseProgram(p);
    mesh.draw();
    glUseProgram(0);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, 0);
    endBlend();
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    return gl::checkErrors("drawing the triangle tint");
}

}  // namespace subdisp
