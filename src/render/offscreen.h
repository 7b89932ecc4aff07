// Render-to-image: a RenderTarget of the requested size, one Renderer::draw,
// resolve and readback. Everything the `subdisp render` command and the
// image tests need, without a window.
#pragma once

#include "core/image.h"
#include "core/pipeline.h"
#include "core/result.h"
#include "render/renderer.h"

namespace subdisp {

struct OffscreenOptions {
    int width = 256, height = 256;
    int samples = 1;         // MSAA samples (1 = none)
    bool depth = false;      // read back view-space depth
    bool coverage = false;   // read back the coverage mask
};

struct OffscreenImages {
    Image color;     // linear RGBA float (debug views: data values), row 0 bottom
    Image depth;     // 1 channel, view-space depth in object units, 0 = background
    Image coverage;  // 1 channel, covered fraction of each pixel in [0, 1]
    double drawMs = 0;  // draw + resolve, measured with glFinish
    int samples = 1;    // MSAA samples used (the request clamped to the driver's maximum)
};

// The camera's width/height are taken from opts (the caller's camera is
// copied and resized; aspect follows the image).
Result<OffscreenImages> renderOffscreen(Renderer& r, const DrawInputs& in, const RenderSettings& s,
                                        const OffscreenOptions& opts);

// The textures a PreparedScene names: material maps, environment, and the
// height map as a parallax texture (when the scene has one).
struct SceneAssets {
    Material material;
    Environment environment;
    std::optional<HeightTexture> height;
    static Result<SceneAssets> load(const PreparedScene& ps);
};

}  // namespace subdisp
