#include "core/pipeline.h"

#include <algorithm>
#include <limits>

#include "core/io_mesh.h"

namespace subdisp {

Status centreTexCoords(ControlMesh& mesh, const Scene& scene, std::vector<std::string>& warnings) {
    if (!mesh.hasUVs()) return okStatus();
    glm::dvec2 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (const glm::dvec2& uv : mesh.uvs) {
        lo = glm::min(lo, uv);
        hi = glm::max(hi, uv);
    }
    // Every map repeats (the height map where its wrap does): whole periods
    // change no texel, and coordinates far from 0 lose the precision of
    // float UVs on the GPU and of the texel cells (an offset of 1e6 sampled
    // one texel of the height map, so the displacement vanished). Moved only
    // where they are far, so ordinary tilings keep their numbers.
    const bool repeats = scene.height.map.empty() || scene.height.wrap == Wrap::Repeat;
    const glm::dvec2 far = glm::max(glm::abs(lo), glm::abs(hi));
    if (repeats && std::max(far.x, far.y) > kFarTexCoord) {
        const glm::dvec2 shift = glm::floor(0.5 * (lo + hi));
        for (glm::dvec2& uv : mesh.uvs) uv -= shift;
        lo -= shift;
        hi -= shift;
    }
    const glm::dvec2 m = glm::max(glm::abs(lo), glm::abs(hi));
    const double most = std::max(m.x, m.y);
    const std::string what = scene.uvScale != glm::dvec2(1.0) || scene.uvOffset != glm::dvec2(0.0)
                                 ? " (after the uv_transform)" : "";
    if (most > kMaxLookupTexCoord)
        return makeError(scene.path.empty() ? scene.mesh : scene.path,
                         "texture coordinates reach " + formatNumber(most) + what + ", beyond the " +
                             formatNumber(kMaxLookupTexCoord) + " that texel lookups resolve" +
                             (repeats ? " (lower the uv_transform's scale)" : " (a clamped height map: lower the offset or the scale)"));
    if (most > kPreciseTexCoord)
        warnings.push_back((scene.path.empty() ? scene.mesh : scene.path) + ": texture coordinates reach " +
                           formatNumber(most) + what + ": beyond " + formatNumber(kPreciseTexCoord) +
                           " the GPU's float texture coordinates band the textures");
    return okStatus();
}

Result<PreparedScene> prepareScene(const Scene& scene) {
    PreparedScene ps;
    ps.scene = scene;
    if (scene.mesh.empty())
        return makeError(scene.path, "no mesh: the scene's 'mesh' is empty (give it, or --mesh FILE)");
    MeshReadOptions ro;
    ro.scheme = scene.scheme == "loop" ? Scheme::Loop : scene.scheme == "bilinear" ? Scheme::Bilinear : Scheme::Catmark;
    auto loaded = readMesh(scene.mesh, ro);
    if (!loaded) return loaded.error();
    ps.warnings = loaded->warnings;
    ControlMesh& mesh = loaded->mesh;
    if (scene.uvScale != glm::dvec2(1.0) || scene.uvOffset != glm::dvec2(0.0))
        for (glm::dvec2& uv : mesh.uvs) uv = uv * scene.uvScale + scene.uvOffset;
    if (Status s = centreTexCoords(mesh, scene, ps.warnings); !s) return s.error();
    // Maps need texture coordinates: without them every map was sampled at
    // one point, silently.
    for (auto [map, role] : {std::pair{&scene.material.albedo, "albedo"}, {&scene.material.specular, "specular"},
                             {&scene.material.normal, "normal"}, {&scene.material.ao, "ao"}})
        if (!map->empty() && !mesh.hasUVs())
            return makeError(scene.mesh, "mesh has no texture coordinates (vt), so the material." + std::string(role) +
                                             " map " + *map + " cannot be applied");
    if (scene.height.map.empty() && scene.height.scale != 0.0)
        ps.warnings.push_back("height scale " + formatNumber(scene.height.scale) +
                              " without a height map (--height, or the scene's height.map) displaces nothing");
    if (!scene.height.map.empty()) {
        if (!mesh.hasUVs())
            return makeError(scene.mesh, "mesh has no texture coordinates (vt), so the height map " +
                                             scene.height.map + " cannot be applied");
        auto img = loadImage(scene.height.map);
        if (!img) return img.error();
        auto hm = HeightMap::fromImage(img.value(), scene.height.wrap, scene.height.filter);
        if (!hm) return hm.error();
        ps.height = std::make_unique<HeightMap>(std::move(hm.value()));
        if (scene.height.scale == 0.0)
            ps.warnings.push_back(scene.height.map + ": height scale 0 displaces nothing (give --height-scale or "
                                  "the scene's height.scale)");
    }
    auto sd = Subdivision::create(mesh, &ps.warnings);
    if (!sd) return sd.error();
    ps.subdivision = std::move(sd.value());
    if (ps.subdivision->summary().facesWithoutLimit >= ps.subdivision->numBaseFaces())
        return makeError(scene.mesh, "no face has a limit surface (every face is a hole, or none can be evaluated): "
                                     "nothing to tessellate");
    // A closed, manifold cage whose faces wind clockwise seen from outside
    // (inside out): its normals point inward, displacement goes in, and
    // back-face culling keeps the far side and drops the visible one.
    // Said, not refused (a view from inside may be meant).
    if (const TopologySummary& S = ps.subdivision->summary();
        S.boundaryEdges == 0 && S.nonManifoldEdges == 0 && S.nonManifoldVertices == 0 && S.holes == 0) {
        const ControlMesh& cm = ps.subdivision->mesh();
        double volume = 0;  // signed, times 6: fans of each face against the origin
        for (size_t f = 0, k = 0; f < cm.faceSizes.size(); k += cm.faceSizes[f], ++f)
            for (int j = 1; j + 1 < cm.faceSizes[f]; ++j)
                volume += glm::dot(cm.positions[cm.faceVerts[k]],
                                   glm::cross(cm.positions[cm.faceVerts[k + j]], cm.positions[cm.faceVerts[k + j + 1]]));
        if (volume < 0)
            ps.warnings.push_back(scene.mesh +
                                  ": the closed mesh is inside out (its faces wind clockwise seen from outside): "
                                  "normals and displacement point inward, and culling keeps the far side; reverse "
                                  "each face's vertex order");
    }
    ps.controlBounds = bounds(ps.subdivision->mesh());
    ps.displacedBounds = ps.controlBounds;
    double off = ps.displacement().maxAbsOffset();
    ps.displacedBounds.lo -= glm::dvec3(off);
    ps.displacedBounds.hi += glm::dvec3(off);
    return ps;
}

Result<const Subdivision*> PreparedScene::patches(int level) const {
    if (level <= 0) return subdivision.get();
    if (refinedCages.size() < static_cast<size_t>(level)) refinedCages.resize(level);
    if (!refinedCages[level - 1]) {
        auto r = Subdivision::refined(*subdivision, level);
        if (!r) return r.error();
        refinedCages[level - 1] = std::move(r.value());
    }
    return refinedCages[level - 1].get();
}

int autoPatchLevel(const Subdivision& sd) {
    int level = 0;
    long long faces = sd.numFaces();
    while (level < 3 && faces < 2048) {
        faces *= 4;
        ++level;
    }
    return level;
}

Result<SceneTessellation> tessellateScene(const PreparedScene& ps, const Camera& cam, const LodOptions& lo,
                                          bool displaced) {
    int level = lo.patchLevel >= 0 ? lo.patchLevel : autoPatchLevel(*ps.subdivision);
    auto patches = ps.patches(level);
    if (!patches) return patches.error();
    SceneTessellation t;
    t.patches = patches.value();
    t.result = tessellateAdaptive(*t.patches, displaced ? ps.displacement() : Displacement{}, cam, lo);
    return t;
}

Result<Camera> sceneCamera(const PreparedScene& ps) {
    const Scene& s = ps.scene;
    Camera cam;
    if (s.camera.given) {
        auto c = Camera::make(s.camera.eye, s.camera.target, s.camera.up, s.camera.fov, s.width, s.height_px);
        // Camera::make's message already starts with "camera: "; name the
        // scene file in front of it when there is one.
        if (!c) return s.path.empty() ? c.error() : makeError(s.path, c.error().message);
        cam = c.value();
    } else {
        if (!(s.camera.fov > 0 && s.camera.fov < 180)) return makeError("camera", "field of view must be in (0, 180)");
        if (s.width <= 0 || s.height_px <= 0) return makeError("camera", "image size is empty");
        cam = Camera::frame(ps.displacedBounds, s.camera.fov, s.width, s.height_px);
    }
    cam.fitClipPlanes(ps.displacedBounds, &ps.controlBounds);
    return cam;
}

}  // namespace subdisp
