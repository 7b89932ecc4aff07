// Reading and writing meshes.
//
// Control meshes come from OBJ (our own reader: it keeps face-varying UVs,
// n-gons and OpenSubdiv's `t` tag lines, and never drops a face) or from
// PLY/OFF through OpenMesh's readers, fed into an importer that records faces
// verbatim instead of building a halfedge mesh, so non-manifold faces that
// OpenMesh's PolyMesh would refuse reach the topology check intact.
//
// Every failure is one Error line "FILE:LINE: problem"; nothing is partially
// returned.
#pragma once

#include <string>
#include <vector>

#include "core/input_file.h"  // lowerExtension
#include "core/mesh.h"
#include "core/result.h"

namespace subdisp {

struct MeshReadOptions {
    // Scheme when the file does not say (OBJ has no way to say). Catmark by
    // default; `Loop` is only valid for all-triangle meshes.
    Scheme scheme = Scheme::Catmark;
};

struct LoadedMesh {
    ControlMesh mesh;
    std::vector<std::string> warnings;  // already "FILE:LINE: ..." formatted
};

// Reads by extension (.obj, .ply, .off; case-insensitive).
Result<LoadedMesh> readMesh(const std::string& path, const MeshReadOptions& opts = {});

// OBJ from a file, or from text already in memory (`name` used in messages).
Result<LoadedMesh> readObj(const std::string& path, const MeshReadOptions& opts = {});
Result<LoadedMesh> parseObj(std::string_view text, const std::string& name,
                            const MeshReadOptions& opts = {});

// PLY / OFF through OpenMesh. UVs are read when the file has per-vertex
// texture coordinates (they become face-varying values without seams).
Result<LoadedMesh> readOpenMesh(const std::string& path, const MeshReadOptions& opts = {});

// Checks that do not depend on the file format: indices in range, finite
// coordinates, faces of >= 3 vertices, non-empty, UV indices consistent,
// tags referencing existing vertices/faces. Called by every reader.
// Also bounds the values: coordinates within +-kMaxCoordinate, texture
// coordinates (after a scene's UV transform) within +-kMaxTexCoord.
// And the size: a bounding box's diagonal of at least kMinExtent (smaller
// models lose the evaluation's squared thresholds to underflow, and the
// GPU's float positions; at 1e-100 normals flipped, at 1e-40 render drew
// nothing).
constexpr double kMaxCoordinate = 1e30, kMaxTexCoord = 1e12, kMinExtent = 1e-20;
Status validate(const ControlMesh& mesh);

// Gives every UV value one vertex: a `vt` index used at two different
// vertices (exporters share equal UVs that way) becomes one value per vertex,
// the extra ones appended to `uvs` with the same coordinates. Far treats a
// face-varying value as belonging to one vertex; a shared one gives it a
// face-varying topology it cannot refine (OpenSubdiv 3.5.0's Bfr read outside
// the UV array on two quads around a valence-2 vertex). Returns the number of
// values added; the UVs each corner sees are unchanged. Subdivision::create()
// applies it.
int splitSharedUVs(ControlMesh& mesh);

}  // namespace subdisp
