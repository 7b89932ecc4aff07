// GPU textures from core Images, and the three kinds of texture sets the
// renderer samples: material maps, environment maps, the height map.
//
// Conventions (see core/image.h): Image row 0 is t = 0, the bottom of the
// picture, and is uploaded first, so GL's (s, t) equal the Image's (u, v).
// Environment maps are stored differently: see Environment below.
//
// Colour: colour pictures stored as 8/16-bit integers (albedo maps, JPEG/PNG
// environment maps) are sRGB-encoded and decoded to linear on upload (so
// mipmaps are averaged in linear light); float files (EXR, HDR) are linear
// already. Data maps (normal, roughness, AO, height) are never converted.
#pragma once

#include <array>
#include <limits>
#include <string>

#include "core/image.h"
#include "core/result.h"
#include "core/scene.h"
#include "core/shading_math.h"
#include "core/texture.h"
#include "render/gl_objects.h"

namespace subdisp {

struct TextureOptions {
    bool srgb = false;      // decode sRGB -> linear on upload
    bool mipmaps = true;    // full chain, trilinear minification
    bool repeat = true;     // else clamp to edge
    bool nearest = false;   // no filtering at all (tests that read exact texels)
    float anisotropy = 16;  // clamped to the driver's maximum; 1 = off; ignored without the extension
    int channels = 0;       // 0 = the image's; 1..4 = keep the first N (missing ones: 0, alpha 1)
    bool floatStorage = false;  // 32-bit float storage whatever the source (height maps)
    // Values are clamped to [minValue, maxValue] on upload: a float colour,
    // specular or environment file may hold negative values (and an AO file
    // values beyond 1), which would reach the image as negative light.
    float minValue = -std::numeric_limits<float>::infinity();
    float maxValue = std::numeric_limits<float>::infinity();
};

// Storage: 8-bit sources -> UNORM8, 16-bit -> UNORM16, float or sRGB-decoded
// -> 16-bit float (32-bit with floatStorage). Fails on an empty image or a
// GL allocation error.
Result<gl::Texture> uploadTexture2D(const Image& img, const TextureOptions& opts);

// A 2x2 box-filtered half-size copy (odd sizes: the last row/column is
// repeated). Linear data in, linear data out.
Image downsample2(const Image& img);

// ---- material ------------------------------------------------------------
struct MaterialParams {
    glm::vec3 baseColor{0.8f};  // linear; multiplies the albedo map
    float ka = 1, kd = 1, ks = 0.3f;
    float shininess = 32;       // exponent without a specular map
    float shininessMax = 256;   // cap (and "exponent" maps' scale)
    float reflectivity = 0;     // environment blend in [0, 1]
    SpecularKind specularKind = SpecularKind::Roughness;
    bool specularScalesKs = false;  // ks *= (1 - roughness) as well
    bool normalYUp = true;
    float normalStrength = 1, aoStrength = 1;
    bool aoDiffuse = false;
    static MaterialParams fromScene(const SceneMaterial& m);
};

struct Material {
    MaterialParams params;
    gl::Texture albedo, specular, normal, ao;  // empty = map not used
    // Loads every map the scene names. Errors name the file and the role:
    // "PATH: no such file (material.albedo)".
    static Result<Material> load(const SceneMaterial& m, const TextureOptions& base = {});
};

// ---- environment ---------------------------------------------------------
// Every environment is a GL_TEXTURE_2D_ARRAY of layers in Image orientation
// (v up): one layer for a sphere or equirect picture, six for a cube
// (+X -X +Y -Y +Z -Z), stored at three resolutions: levels[0] full,
// levels[1] 1/4 and levels[2] 1/16 (box-filtered in linear light).
// shaders/envmap.glsl computes the face and (u, v) with exactly
// core/envmap_math.h's formulas and filters by hand with texelFetch:
// bilinear in each stored level, blended by the pixel footprint between
// levels (a coarse trilinear). Not samplerCube, and not filtered or
// per-pixel-mip lookups: on llvmpipe those return wrong texels wherever the
// face, layer, mip level or coordinates jump inside one SIMD block of
// pixels (dotted lines along every cube edge and the equirect seam);
// texelFetch at one fixed level is correct there. Bilinear clamps at cube
// face edges (the faces are continuous across them, so no seam shows) and
// the sphere map's rim; equirect pictures repeat in u.
enum class EnvironmentType { None, Sphere, Cube, Equirect };

struct Environment {
    EnvironmentType type = EnvironmentType::None;
    std::array<gl::Texture, 3> levels;  // full, 1/4, 1/16 resolution
    int width = 0, height = 0;          // of a full-resolution layer
    float intensity = 1;                // multiplies every lookup
    bool background = true;             // drawn behind the surface

    static Result<Environment> load(const SceneEnvironment& e, const TextureOptions& base = {});
    // From images already in memory (tests, generated maps). opts.srgb says
    // whether to decode sRGB; faces must be square and of one size.
    static Result<Environment> fromCube(const std::array<Image, 6>& faces, const TextureOptions& opts);
    static Result<Environment> fromSphere(const Image& img, const TextureOptions& opts);
    static Result<Environment> fromEquirect(const Image& img, const TextureOptions& opts);
};
const char* environmentTypeName(EnvironmentType t);

// ---- height map (parallax modes) -------------------------------------------
// The exact level-0 texels of a HeightMap (its channel choice already made)
// as a mipmapped R32F texture with the map's wrap mode, plus the constants
// the parallax shader needs. Offsets are scale * (h - midlevel), as in
// core/displace.h.
struct HeightTexture {
    gl::Texture texture;
    int width = 0, height = 0;
    float scale = 0, midlevel = 0;
    float minValue = 0, maxValue = 0;  // of the texels
    float maxAbsOffset = 0;            // largest |scale (h - midlevel)| (Displacement::maxAbsOffset)
    static Result<HeightTexture> create(const HeightMap& map, double scale, double midlevel);
};

}  // namespace subdisp
