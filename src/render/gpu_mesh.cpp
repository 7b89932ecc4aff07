#include "render/gpu_mesh.h"

#include <cmath>
#include <cstddef>

#include <glm/geometric.hpp>

namespace subdisp {

namespace {
struct Vertex {
    float p[3], n[3], t[4], uv[2], uvScale[2], offset;
};
static_assert(sizeof(Vertex) == 15 * sizeof(float));
}  // namespace

std::vector<glm::vec2> uvScales(const TessMesh& m) {
    size_t nv = m.numVertices();
    std::vector<glm::dvec2> sum(nv, glm::dvec2(0));
    std::vector<double> weight(nv, 0);
    glm::dvec2 total(0);
    double totalW = 0;
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        uint32_t i0 = m.indices[t], i1 = m.indices[t + 1], i2 = m.indices[t + 2];
        glm::dvec3 e1 = m.P[i1] - m.P[i0], e2 = m.P[i2] - m.P[i0];
        glm::dvec2 d1 = glm::dvec2(m.UV[i1] - m.UV[i0]), d2 = glm::dvec2(m.UV[i2] - m.UV[i0]);
        double det = d1.x * d2.y - d2.x * d1.y;
        double area = 0.5 * glm::length(glm::cross(e1, e2));
        if (!(std::abs(det) > 1e-14) || !(area > 0)) continue;
        glm::dvec3 dPds = (e1 * d2.y - e2 * d1.y) / det;
        glm::dvec3 dPdt = (e2 * d1.x - e1 * d2.x) / det;
        glm::dvec2 s(glm::length(dPds), glm::length(dPdt));
        if (!std::isfinite(s.x) || !std::isfinite(s.y)) continue;
        for (uint32_t i : {i0, i1, i2}) {
            sum[i] += area * s;
            weight[i] += area;
        }
        total += area * s;
        totalW += area;
    }
    glm::dvec2 fallback = totalW > 0 ? total / totalW : glm::dvec2(1);
    std::vector<glm::vec2> out(nv);
    for (size_t i = 0; i < nv; ++i) out[i] = glm::vec2(weight[i] > 0 ? sum[i] / weight[i] : fallback);
    return out;
}

Result<GpuMesh> GpuMesh::upload(const TessMesh& m) {
    GpuMesh g;
    g.numVertices_ = m.numVertices();
    g.numTriangles_ = m.numTriangles();
    if (!m.P.empty()) {
        glm::dvec3 lo = m.P[0], hi = m.P[0];
        for (const auto& p : m.P) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        g.origin_ = 0.5 * (lo + hi);
    }
    std::vector<glm::vec2> scales = uvScales(m);
    std::vector<Vertex> verts(m.numVertices());
    for (size_t i = 0; i < verts.size(); ++i) {
        Vertex& v = verts[i];
        glm::vec3 p(m.P[i] - g.origin_);
        v.p[0] = p.x, v.p[1] = p.y, v.p[2] = p.z;
        v.n[0] = m.N[i].x, v.n[1] = m.N[i].y, v.n[2] = m.N[i].z;
        v.t[0] = m.T[i].x, v.t[1] = m.T[i].y, v.t[2] = m.T[i].z, v.t[3] = m.T[i].w;
        v.uv[0] = m.UV[i].x, v.uv[1] = m.UV[i].y;
        v.uvScale[0] = scales[i].x, v.uvScale[1] = scales[i].y;
        v.offset = i < m.offset.size() ? m.offset[i] : 0.0f;
    }
    auto vao = gl::createVertexArray();
    if (!vao) return vao.error();
    auto vb = gl::createBuffer(verts.size() * sizeof(Vertex), verts.data());
    if (!vb) return vb.error();
    auto ib = gl::createBuffer(m.indices.size() * sizeof(uint32_t), m.indices.data());
    if (!ib) return ib.error();
    GLuint a = vao->id();
    glVertexArrayVertexBuffer(a, 0, vb->id(), 0, sizeof(Vertex));
    glVertexArrayElementBuffer(a, ib->id());
    auto attrib = [&](GLuint loc, int n, size_t offset) {
        glEnableVertexArrayAttrib(a, loc);
        glVertexArrayAttribFormat(a, loc, n, GL_FLOAT, GL_FALSE, static_cast<GLuint>(offset));
        glVertexArrayAttribBinding(a, loc, 0);
    };
    attrib(0, 3, offsetof(Vertex, p));
    attrib(1, 3, offsetof(Vertex, n));
    attrib(2, 4, offsetof(Vertex, t));
    attrib(3, 2, offsetof(Vertex, uv));
    attrib(4, 2, offsetof(Vertex, uvScale));
    attrib(5, 1, offsetof(Vertex, offset));
    if (Status s = gl::checkErrors("uploading a mesh"); !s) return s.error();
    g.vao_ = std::move(vao.value());
    g.vertices_ = std::move(vb.value());
    g.indices_ = std::move(ib.value());
    return g;
}

Status GpuMesh::setTriangleValues(std::span<const float> values) {
    if (values.empty()) {
        triValues_.reset();
        return okStatus();
    }
    if (values.size() != numTriangles_)
        return Error{"per-triangle values: " + std::to_string(values.size()) + " values for " +
                     std::to_string(numTriangles_) + " triangles"};
    auto b = gl::createBuffer(values.size_bytes(), values.data());
    if (!b) return b.error();
    triValues_ = std::move(b.value());
    return okStatus();
}

void GpuMesh::draw() const {
    if (!vao_ || numTriangles_ == 0) return;
    if (triValues_) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, triValues_.id());
    glBindVertexArray(vao_.id());
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(numTriangles_ * 3), GL_UNSIGNED_INT, nullptr);
    glBindVertexArray(0);
}

std::vector<float> perTriangle(const TessMesh& mesh, std::span<const float> perFace) {
    std::vector<float> out(mesh.numTriangles(), 0.0f);
    size_t nf = mesh.faceTriStart.empty() ? 0 : mesh.faceTriStart.size() - 1;
    for (size_t f = 0; f < nf && f < perFace.size(); ++f)
        for (uint32_t t = mesh.faceTriStart[f]; t < mesh.faceTriStart[f + 1] && t < out.size(); ++t)
            out[t] = perFace[f];
    return out;
}

}  // namespace subdisp
