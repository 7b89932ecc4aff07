#include "render/gpu_mesh.h"

#include <cmath>
#include <cstddef>
#include <string>

#include "core/gpu_vertex.h"

namespace subdisp {

using Vertex = GpuVertex;

Result<GpuMesh> GpuMesh::upload(const TessMesh& m) { return upload(m, packVertices(m)); }

Result<GpuMesh> GpuMesh::upload(const TessMesh& m, const PackedVertices& packed) {
    if (packed.vertices.size() != m.numVertices())
        return Error{"uploading a mesh: " + std::to_string(packed.vertices.size()) + " packed vertices for " +
                     std::to_string(m.numVertices())};
    GpuMesh g;
    g.numVertices_ = m.numVertices();
    g.numTriangles_ = m.numTriangles();
    g.origin_ = packed.origin;
    const auto& verts = packed.vertices;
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
