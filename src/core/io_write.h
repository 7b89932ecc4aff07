// Writing tessellations.
//
// PLY: binary little-endian; vertex properties
//   double x y z; float nx ny nz; float s t; int base_face; double pu pv
// (s,t the texture coordinates; base_face the control face; pu,pv the Bfr
// parameter of the vertex in that face, so the exact surface can be
// re-evaluated), and `list uchar int vertex_indices` triangles. PLY cannot
// say "same position, different UV", so vertices on a UV seam appear once per
// side with identical x y z: weld by position to count boundary edges.
//
// OBJ: positions welded (one `v` per position id), `vt`/`vn` per vertex, so
// seams are expressed the OBJ way (f v/vt/vn).
#pragma once

#include <string>

#include "core/result.h"
#include "core/tessellate.h"

namespace subdisp {

// Writes `data` to `path` (created or truncated), checking the stream after
// the close: a failed flush (disk full, /dev/full) is an error, not success.
Status writeFile(const std::string& path, const char* data, size_t size);
inline Status writeFile(const std::string& path, const std::string& data) {
    return writeFile(path, data.data(), data.size());
}

// `sd` is the Subdivision the mesh was tessellated from: base_face/pu/pv are
// mapped back to the user's control mesh when it is a refined cage.
Status writePly(const TessMesh& mesh, const std::string& path, const Subdivision* sd = nullptr);
Status writeObj(const TessMesh& mesh, const std::string& path);
// By extension (.ply or .obj).
Status writeMesh(const TessMesh& mesh, const std::string& path, const Subdivision* sd = nullptr);
// Whether writeMesh() knows path's format (.ply, .obj), checked before the work.
Status checkMeshFormat(const std::string& path);

}  // namespace subdisp
