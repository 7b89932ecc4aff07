// The renderer: one mesh, one material, one environment, one camera, one
// mode -> pixels in the CURRENT framebuffer (a RenderTarget offscreen, or a
// window's default framebuffer). docs/renderer.md describes the modes and
// conventions; in short:
//
// * Lighting is Blinn-Phong in linear RGB (core/shading_math.h states the
//   formula and every convention), with the material's albedo / specular /
//   normal / AO maps, one directional light plus an optional point light,
//   and an environment reflection r = 2(n.v)n - v blended by reflectivity
//   (core/envmap_math.h states the lookups).
// * Output: linear radiance (times exposure) in colour attachment 0, unless
//   settings.encodeSrgb (then sRGB-encoded, for non-sRGB window
//   framebuffers). Debug views write data (n/2 + 1/2, uv, ...) unencoded.
//   Attachment 1, when the framebuffer has one, receives coverage (1 for
//   the surface, 0 for the background).
// * Modes: Displaced draws the mesh as given (the displaced tessellation,
//   its analytic normals); Parallax expects the UNDISPLACED tessellation
//   and traces the height field in the fragment shader; NormalMap and Flat
//   light the mesh as given with the normal map only / with no maps.
//
// Parallax sign convention (the same surface as core/displace.h): the
// height field is z(s,t) = scale * (h(s,t) - midlevel) object units along
// the base normal, outward for z > 0, so parallax traces the slab
// [min z, max z] ABOVE AND BELOW the rasterised base surface. Approximation:
// the base surface is taken as its tangent plane at the fragment, with the
// tangent frame (T, B = w N x T, N) orthonormal and the UV scale of the
// vertex attributes (object units per unit of s and t) constant over the
// trace. Parts of the height field outside the base surface's silhouette
// cannot appear (that is the visible difference to displacement).
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>

#include <glm/mat4x4.hpp>

#include "core/camera.h"
#include "core/result.h"
#include "core/scene.h"
#include "render/gl_objects.h"
#include "render/gpu_mesh.h"
#include "render/gpu_patches.h"
#include "render/textures.h"

namespace subdisp {

enum class RenderMode { Displaced, Parallax, NormalMap, Flat };
enum class ParallaxKind { Offset, Steep, Occlusion };
enum class DebugView { None, Normals, Tangents, UV, Rates };

const char* renderModeName(RenderMode m);
const char* parallaxKindName(ParallaxKind k);
const char* debugViewName(DebugView d);
// "displaced" | "parallax" | "normal" | "flat"; "offset" | "steep" | "pom";
// "none" | "normals" | "tangents" | "uv" | "rates". False on unknown names.
bool parseRenderMode(const std::string& s, RenderMode& out);
bool parseParallaxKind(const std::string& s, ParallaxKind& out);
bool parseDebugView(const std::string& s, DebugView& out);

struct Lights {
    glm::dvec3 direction{-0.4, 0.6, 0.7};  // toward the light (normalised when drawn)
    glm::dvec3 color{1, 1, 1};             // times intensity = Il
    double intensity = 1.0;
    glm::dvec3 ambient{0.15, 0.15, 0.15};  // Ia
    bool point = false;
    glm::dvec3 pointPosition{0}, pointColor{1, 1, 1};
    double pointIntensity = 0.0;  // Il = colour * intensity / distance^2
    static Lights fromScene(const SceneLight& l);
};

struct RenderSettings {
    RenderMode mode = RenderMode::Displaced;
    ParallaxKind parallax = ParallaxKind::Occlusion;
    DebugView debug = DebugView::None;
    bool wireframe = false;                  // overlay of the triangles
    glm::vec3 wireColor{0.05f, 0.05f, 0.05f};
    // Normal map on top of the surface's own normal. nullopt: the mode's
    // default (on in NormalMap mode, off elsewhere; Flat never uses maps).
    std::optional<bool> normalMap;
    // Switch the other material maps off (the viewer's per-map toggles);
    // a map is used only when the Material has it AND its switch is on.
    bool useAlbedo = true, useSpecular = true, useAo = true;
    bool background = true;                  // draw the environment (if any) behind (not in debug views)
    glm::vec3 clearColor{0.05f, 0.05f, 0.06f};  // linear, where no background is drawn
    bool encodeSrgb = false;                 // see the header comment
    float exposure = 1.0f;
    // Parallax: linear-search steps, from maxSteps at grazing view to
    // minSteps head-on; secant refinement iterations (POM); POM shadows.
    int minSteps = 8, maxSteps = 48, refineSteps = 4;
    bool parallaxShadows = true;
    // Debug "rates": per-triangle values of the mesh (GpuMesh::
    // setTriangleValues) mapped from [rateMin, rateMax] onto a colour ramp.
    float rateMin = 0, rateMax = 1;
    // Hardware-tessellation backend (DrawInputs::patches): the target length
    // of a tessellated edge on screen, in pixels (OpenSubdiv's screen-space
    // factors); and whether to count the triangles it generates
    // (Renderer::lastPrimitives; a query that waits for the GPU).
    float tessEdgePx = 4.0f;
    bool countPrimitives = false;
    bool clear = true;                       // clear colour/depth first
    glm::ivec2 viewport{0, 0};               // 0 = leave the current viewport
};

struct DrawInputs {
    const GpuMesh* mesh = nullptr;             // null: background only
    // Set: draw these patches with the tessellation stages instead of
    // `mesh` (Displaced mode displaces them with `height`, which it then
    // needs; the other modes shade the undisplaced limit surface).
    const GpuPatches* patches = nullptr;
    const Material* material = nullptr;        // null: a grey default
    const Environment* environment = nullptr;  // null or type None: no reflection, no background
    const HeightTexture* height = nullptr;     // needed by Parallax mode
    Camera camera;
    Lights lights;
};

struct RendererOptions {
    std::string shaderDir;  // "" = shaderDirectory() (SUBDISP_SHADER_DIR)
};

class Renderer {
public:
    // Compiles the background and the default surface program now, so a
    // broken shader folder fails here ("FILE:LINE: ..."). Needs a current
    // context, which must outlive the Renderer.
    static Result<Renderer> create(const RendererOptions& opts = {});

    Renderer(Renderer&&) noexcept;
    Renderer& operator=(Renderer&&) noexcept;
    ~Renderer();

    // Compiles (once, then cached) the variant that `settings` needs with
    // these inputs. draw() calls it; call it early to fail early.
    Status prepare(const DrawInputs& in, const RenderSettings& settings);
    // Draws into the currently bound framebuffer. Fails on a shader that
    // does not compile, Parallax mode without a height texture, GL errors.
    Status draw(const DrawInputs& in, const RenderSettings& settings);
    // Triangles the last draw() of patches generated, when it was asked to
    // count them (RenderSettings::countPrimitives); else -1.
    int64_t lastPrimitives() const;

private:
    Renderer();
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// The view-projection matrix the renderer uses for a mesh whose positions are
// relative to `origin` (GpuMesh::origin()).
glm::mat4 viewProjection(const Camera& cam, glm::dvec3 origin);

}  // namespace subdisp
