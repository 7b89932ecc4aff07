// A TessMesh on the GPU: one interleaved vertex buffer, one index buffer,
// and an optional per-triangle value buffer (SSBO, binding 0) that debug
// views colour by (rate heatmap, per-face error).
//
// Positions are stored as floats RELATIVE TO origin() (the centre of the
// mesh's bounds, kept in double), so meshes far from the world origin keep
// their precision; the renderer folds origin into the view matrix. The
// vertex layout is core/gpu_vertex.h's.
#pragma once

#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/result.h"
#include "core/gpu_vertex.h"
#include "core/tessellate.h"
#include "render/gl_objects.h"

namespace subdisp {

// What drawing a tessellation costs beyond its TessMesh, per triangle, for
// memory budgets (TessOptions::callerBytesPerTriangle): the packed vertices
// and the driver's copy of them (half a vertex per triangle of a fine
// tessellation), and the driver's copies of the indices (llvmpipe keeps two).
// Measured: a render's peak RSS rises by 147 B per triangle, the TessMesh's
// 68 and these 84.
constexpr double kUploadBytesPerTriangle = sizeof(GpuVertex) + 2.0 * 3 * sizeof(uint32_t);

class GpuMesh {
public:
    GpuMesh() = default;
    // Fails on a GL allocation error. An empty mesh uploads and draws nothing.
    static Result<GpuMesh> upload(const TessMesh& mesh);
    // The same, with its vertices packed already (packVertices(mesh), e.g.
    // on a worker thread, so the GL thread only copies them).
    static Result<GpuMesh> upload(const TessMesh& mesh, const PackedVertices& packed);

    // Values per triangle (size numTriangles(); empty clears). Shaders read
    // them by gl_PrimitiveID.
    Status setTriangleValues(std::span<const float> values);
    bool hasTriangleValues() const { return static_cast<bool>(triValues_); }

    // Binds the VAO (and the SSBO at binding 0) and draws every triangle.
    void draw() const;

    glm::dvec3 origin() const { return origin_; }
    size_t numTriangles() const { return numTriangles_; }
    size_t numVertices() const { return numVertices_; }
    const gl::Buffer& triangleValues() const { return triValues_; }

private:
    gl::VertexArray vao_;
    gl::Buffer vertices_, indices_, triValues_;
    glm::dvec3 origin_{0};
    size_t numTriangles_ = 0, numVertices_ = 0;
};

// Per-triangle values from per-base-face values (faceTriStart ranges).
std::vector<float> perTriangle(const TessMesh& mesh, std::span<const float> perFace);

}  // namespace subdisp
