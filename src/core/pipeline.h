// The steps every tool takes before tessellating: a Scene (from a file or
// from flags) becomes a PreparedScene with the control mesh read, the UV
// transform applied, OpenSubdiv's topology built and the height map loaded.
// Material and environment maps are left to the renderer.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/displace.h"
#include "core/lod.h"
#include "core/mesh.h"
#include "core/scene.h"
#include "core/subdivision.h"
#include "core/texture.h"

namespace subdisp {

struct PreparedScene {
    Scene scene;
    std::unique_ptr<Subdivision> subdivision;
    std::unique_ptr<HeightMap> height;  // null when the scene has no height map
    std::vector<std::string> warnings;  // "FILE:LINE: ..." lines for the user
    Bounds3 controlBounds;              // of the control points
    Bounds3 displacedBounds;            // controlBounds grown by the largest offset
    mutable std::vector<std::unique_ptr<Subdivision>> refinedCages;  // index level-1

    // The same surface over a cage refined `level` times (patches for the
    // adaptive rule; level 0 is `subdivision` itself). Built on first use.
    Result<const Subdivision*> patches(int level) const;

    Displacement displacement() const {
        Displacement d;
        d.map = height.get();
        d.scale = scene.height.scale;
        d.midlevel = scene.height.midlevel;
        return d;
    }
};

// Fails (one message) on an unreadable mesh or height map, a mesh without
// UVs when a height map is given, or a topology OpenSubdiv rejects.
Result<PreparedScene> prepareScene(const Scene& scene);

// Texture coordinates past kFarTexCoord are moved back by whole periods
// where every map repeats; past kPreciseTexCoord a warning (float UVs band
// on the GPU), past kMaxLookupTexCoord an error (the height map's texel cells
// would saturate). prepareScene() calls it after the uv_transform.
constexpr double kFarTexCoord = 64, kPreciseTexCoord = 4096, kMaxLookupTexCoord = 1e5;
Status centreTexCoords(ControlMesh& mesh, const Scene& scene, std::vector<std::string>& warnings);

// Patch level for the adaptive rule when none is asked for: the smallest
// level (at most 3) at which the cage has >= 2048 faces, so that per-patch
// rates can follow detail that varies inside a control face.
int autoPatchLevel(const Subdivision& sd);

// The scene's camera if it has one, else Camera::frame() of the displaced
// bounds; size from the scene. Clip planes fitted to the displaced bounds.
Result<Camera> sceneCamera(const PreparedScene& ps);

// The adaptive tessellation every tool draws: patches at lo.patchLevel
// (autoPatchLevel() when -1), the displaced surface or (displaced = false)
// the undisplaced limit surface for parallax/normal-map shading, with the
// same camera and tolerance. `patches` is the Subdivision the result's face
// ids refer to.
struct SceneTessellation {
    AdaptiveResult result;
    const Subdivision* patches = nullptr;
};
Result<SceneTessellation> tessellateScene(const PreparedScene& ps, const Camera& cam, const LodOptions& lo,
                                          bool displaced = true);

}  // namespace subdisp
