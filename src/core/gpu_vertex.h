// The renderer's vertex, packed on the CPU: what render/GpuMesh uploads as
// one interleaved buffer (locations in shaders/surface.vert):
//   0 position vec3 (relative to the packing's origin), 1 normal vec3,
//   2 tangent vec4 (xyz + handedness w), 3 uv vec2, 4 uvScale vec2 (object
//   units per unit of s and of t), 5 offset float (displacement applied).
// No GL here: the packing is plain CPU work, so a worker thread can do it
// and the benchmarks can time it.
#pragma once

#include <glm/vec3.hpp>

#include "core/no_init.h"
#include "core/tessellate.h"

namespace subdisp {

struct GpuVertex {
    float p[3], n[3], t[4], uv[2], uvScale[2], offset;
};
static_assert(sizeof(GpuVertex) == 15 * sizeof(float));

struct PackedVertices {
    // The centre of the positions' bounds, kept in double: positions are
    // stored as floats relative to it, so meshes far from the world origin
    // keep their precision (the renderer folds it into the view matrix).
    glm::dvec3 origin{0};
    NoInitVector<GpuVertex> vertices;
};

// Every vertex of `mesh`, on `threads` workers (0 = all hardware threads).
// The UV scale is the mesh's analytic one (TessMesh::uvScale); a mesh
// without that stream (built by hand) gets uvScalesFromTriangles().
PackedVertices packVertices(const TessMesh& mesh, int threads = 0);

}  // namespace subdisp
