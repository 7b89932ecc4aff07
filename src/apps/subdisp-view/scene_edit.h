// What a file dropped on the viewer means: a control mesh replaces the
// scene's mesh, an image becomes its height map, a .json file is a whole new
// scene. Pure (no GL, no window): the viewer hands the new Scene to the LOD
// worker, which prepares it; failures come back as one-line messages.
#pragma once

#include <string>

#include "core/mesh.h"
#include "core/result.h"
#include "core/scene.h"

namespace subdisp::view {

enum class DropKind { Mesh, Image, Scene, Unknown };

// By extension, case-insensitive: .obj .ply .off -> Mesh (what readMesh
// reads; .stl and .om are Unknown); .png .jpg
// .jpeg .tif .tiff .exr .hdr .pfm .tga .bmp -> Image; .json -> Scene.
DropKind classifyDrop(const std::string& path);

// The scene after dropping `path` on `current`:
// * Mesh: current with mesh = path (absolute); everything else kept.
// * Image: current with height.map = path; when current displaced nothing
//   (no map or scale 0) the scale becomes 2% of the control bounds'
//   diagonal (`controlBounds`, of the current mesh) and the midlevel 0.5.
// * Scene: loadScene(path).
// Errors: "PATH: no such file", "PATH: not a mesh (.obj .ply .off .om .stl),
// an image or a scene (.json)", or loadScene's message.
Result<Scene> sceneWithDrop(const Scene& current, const std::string& path, const Bounds3& controlBounds);

}  // namespace subdisp::view
