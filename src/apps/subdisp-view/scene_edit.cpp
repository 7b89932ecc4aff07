#include "scene_edit.h"

#include <filesystem>

#include "core/input_file.h"

namespace subdisp::view {

DropKind classifyDrop(const std::string& path) {
    const std::string ext = lowerExtension(path);
    for (const char* e : {".obj", ".ply", ".off"})  // what readMesh() reads
        if (ext == e) return DropKind::Mesh;
    for (const char* e : {".png", ".jpg", ".jpeg", ".tif", ".tiff", ".exr", ".hdr", ".pfm", ".tga", ".bmp"})
        if (ext == e) return DropKind::Image;
    if (ext == ".json") return DropKind::Scene;
    return DropKind::Unknown;
}

Result<Scene> sceneWithDrop(const Scene& current, const std::string& path, const Bounds3& controlBounds) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) return makeError(path, "no such file");
    DropKind kind = classifyDrop(path);
    std::filesystem::path abs = std::filesystem::absolute(path, ec);
    std::string full = ec ? path : abs.lexically_normal().string();
    Scene s = current;
    switch (kind) {
        case DropKind::Mesh:
            s.mesh = full;
            return s;
        case DropKind::Image: {
            bool displaced = !current.height.map.empty() && current.height.scale != 0.0;
            s.height.map = full;
            if (!displaced) {
                double diag = controlBounds.empty() ? 1.0 : controlBounds.diagonal();
                s.height.scale = 0.02 * (diag > 0 ? diag : 1.0);
                s.height.midlevel = 0.5;
            }
            return s;
        }
        case DropKind::Scene: return loadScene(full);
        case DropKind::Unknown: break;
    }
    return makeError(path, "not a mesh (.obj .ply .off), an image or a scene (.json)");
}

}  // namespace subdisp::view
