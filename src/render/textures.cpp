#include "render/textures.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

#include <epoxy/gl.h>

#include "core/displace.h"

namespace subdisp {
namespace {

int mipLevels(int w, int h) {
    int n = 1;
    while ((w | h) >> n) ++n;
    return n;
}

struct Layout {
    GLenum internalFormat = GL_RGBA8, format = GL_RGBA;
    int channels = 4;
    bool half = false;  // half-float storage
};

Layout layoutFor(const Image& img, const TextureOptions& o) {
    Layout L;
    L.channels = o.channels > 0 ? std::min(o.channels, 4) : std::clamp(img.channels, 1, 4);
    static const GLenum formats[] = {GL_RED, GL_RG, GL_RGB, GL_RGBA};
    static const GLenum unorm8[] = {GL_R8, GL_RG8, GL_RGB8, GL_RGBA8};
    static const GLenum unorm16[] = {GL_R16, GL_RG16, GL_RGB16, GL_RGBA16};
    static const GLenum half[] = {GL_R16F, GL_RG16F, GL_RGB16F, GL_RGBA16F};
    static const GLenum full[] = {GL_R32F, GL_RG32F, GL_RGB32F, GL_RGBA32F};
    int c = L.channels - 1;
    L.format = formats[c];
    if (o.floatStorage) L.internalFormat = full[c];
    else if (img.isFloat || o.srgb || img.bitsPerChannel > 16) {
        L.internalFormat = half[c];
        L.half = true;
    }
    else if (img.bitsPerChannel > 8) L.internalFormat = unorm16[c];
    else L.internalFormat = unorm8[c];
    return L;
}

// srgbToLinear of an 8-bit file's values, tabulated (one pow per texel and
// channel was a tenth of a second for a 1K colour map): OpenImageIO gives
// k * (1 / 255.f), which is k / 255.f for about half of the k; each table
// holds the formula's float for its exact input, and any other value goes
// through the formula, so the result is the same float either way.
float srgbDecode(float v) {
    struct Tables {
        std::array<float, 256> in[2], out[2];
    };
    static const Tables t = [] {
        Tables r{};
        for (int k = 0; k < 256; ++k) {
            r.in[0][k] = k * (1.0f / 255.0f);
            r.in[1][k] = k / 255.0f;
            for (int j = 0; j < 2; ++j) r.out[j][k] = static_cast<float>(srgbToLinear(r.in[j][k]));
        }
        return r;
    }();
    const float k = v * 255.0f;
    if (k >= 0.0f && k <= 255.0f) {
        const int i = static_cast<int>(k + 0.5f);
        for (int j = 0; j < 2; ++j)
            if (v == t.in[j][i]) return t.out[j][i];
    }
    return static_cast<float>(srgbToLinear(v));
}

// Texels in the upload layout: `channels` per texel, sRGB-decoded when asked,
// rows in Image order, clamped to [lo, hi]; for half-float storage also to
// its range (+-65504), since a larger value -- an HDR sun at 70000, a float
// albedo of 1e5 -- would be stored as Inf and shade as Inf * 0 = NaN. A
// grey picture (1 channel, or 2: grey and alpha) fills RGB.
std::vector<float> texelsFor(const Image& img, int channels, bool srgb, bool half,
                             float lo = -std::numeric_limits<float>::infinity(),
                             float hi = std::numeric_limits<float>::infinity()) {
    constexpr float kHalfMax = 65504.0f;
    const bool grey = img.channels <= 2 && channels >= 3;  // (a 2-channel upload keeps both)
    std::vector<float> out(static_cast<size_t>(img.width) * img.height * channels);
    for (int y = 0; y < img.height; ++y) {
        int sy = y;
        for (int x = 0; x < img.width; ++x)
            for (int c = 0; c < channels; ++c) {
                float v;
                if (grey) v = c < 3 ? img.at(x, sy, 0) : img.channels == 2 ? img.at(x, sy, 1) : 1.0f;
                else v = c < img.channels ? img.at(x, sy, c) : (c == 3 ? 1.0f : 0.0f);
                bool colour = c < 3;
                if (srgb && colour) v = srgbDecode(v);
                v = std::clamp(v, lo, hi);
                if (half) v = std::clamp(v, -kHalfMax, kHalfMax);
                out[(static_cast<size_t>(y) * img.width + x) * channels + c] = v;
            }
    }
    return out;
}

// GL says only GL_INVALID_VALUE for a texture beyond its largest.
Status fitsTexture(const Image& img) {
    GLint maxSize = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
    if (maxSize > 0 && (img.width > maxSize || img.height > maxSize))
        return makeError(img.path, "image is " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                                       ", larger than this GL driver's largest texture, " + std::to_string(maxSize) +
                                       " on a side");
    return okStatus();
}

void setSampling(GLuint t, const TextureOptions& o, bool cube) {
    GLenum wrap = (o.repeat && !cube) ? GL_REPEAT : GL_CLAMP_TO_EDGE;
    glTextureParameteri(t, GL_TEXTURE_WRAP_S, wrap);
    glTextureParameteri(t, GL_TEXTURE_WRAP_T, wrap);
    glTextureParameteri(t, GL_TEXTURE_WRAP_R, wrap);
    if (o.nearest) {
        glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, o.mipmaps ? GL_NEAREST_MIPMAP_NEAREST : GL_NEAREST);
        glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    } else {
        glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, o.mipmaps ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
        glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    }
    if (!o.nearest && o.anisotropy > 1 &&
        (epoxy_has_gl_extension("GL_EXT_texture_filter_anisotropic") ||
         epoxy_has_gl_extension("GL_ARB_texture_filter_anisotropic"))) {
        float maxA = 1;
        glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY_EXT, &maxA);
        glTextureParameterf(t, GL_TEXTURE_MAX_ANISOTROPY_EXT, std::min(o.anisotropy, maxA));
    }
}

}  // namespace

Result<gl::Texture> uploadTexture2D(const Image& img, const TextureOptions& o) {
    if (img.empty()) return makeError(img.path, "cannot upload an empty image");
    if (Status s = fitsTexture(img); !s) return s.error();
    Layout L = layoutFor(img, o);
    auto tex = gl::createTexture(GL_TEXTURE_2D);
    if (!tex) return tex.error();
    GLuint t = tex->id();
    glTextureStorage2D(t, o.mipmaps ? mipLevels(img.width, img.height) : 1, L.internalFormat, img.width, img.height);
    std::vector<float> data = texelsFor(img, L.channels, o.srgb, L.half, o.minValue, o.maxValue);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTextureSubImage2D(t, 0, 0, 0, img.width, img.height, L.format, GL_FLOAT, data.data());
    if (o.mipmaps) glGenerateTextureMipmap(t);
    setSampling(t, o, false);
    if (Status s = gl::checkErrors("uploading " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                                   " texture");
        !s)
        return makeError(img.path, s.error().message);
    return std::move(tex.value());
}

Image downsample2(const Image& img) {
    Image out;
    out.width = std::max(1, (img.width + 1) / 2);
    out.height = std::max(1, (img.height + 1) / 2);
    out.channels = img.channels;
    out.isFloat = true;
    out.bitsPerChannel = 32;
    out.path = img.path;
    out.texels.resize(static_cast<size_t>(out.width) * out.height * out.channels);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x)
            for (int c = 0; c < out.channels; ++c) {
                int x0 = std::min(2 * x, img.width - 1), x1 = std::min(2 * x + 1, img.width - 1);
                int y0 = std::min(2 * y, img.height - 1), y1 = std::min(2 * y + 1, img.height - 1);
                out.texels[(static_cast<size_t>(y) * out.width + x) * out.channels + c] =
                    0.25f * (img.at(x0, y0, c) + img.at(x1, y0, c) + img.at(x0, y1, c) + img.at(x1, y1, c));
            }
    return out;
}

// ---- material ------------------------------------------------------------

MaterialParams MaterialParams::fromScene(const SceneMaterial& m) {
    MaterialParams p;
    p.baseColor = glm::vec3(m.baseColor);
    p.ka = static_cast<float>(m.ka);
    p.kd = static_cast<float>(m.kd);
    p.ks = static_cast<float>(m.ks);
    p.shininess = static_cast<float>(m.shininess);
    p.shininessMax = static_cast<float>(m.shininessMax);
    p.reflectivity = static_cast<float>(m.reflectivity);
    p.specularKind = specularKindFromName(m.specularKind);
    p.specularScalesKs = m.specularScalesKs;
    p.normalYUp = m.normalYUp;
    p.normalStrength = static_cast<float>(m.normalStrength);
    p.aoStrength = static_cast<float>(m.aoStrength);
    p.aoDiffuse = m.aoDiffuse;
    return p;
}

namespace {
Result<gl::Texture> loadMap(const std::string& path, const char* role, TextureOptions o) {
    auto img = loadImage(path);
    if (!img) return Error{img.error().message + " (material." + role + ")"};
    auto t = uploadTexture2D(img.value(), o);
    if (!t) return Error{t.error().message + " (material." + role + ")"};
    return std::move(t.value());
}
}  // namespace

Result<Material> Material::load(const SceneMaterial& m, const TextureOptions& base) {
    Material mat;
    mat.params = MaterialParams::fromScene(m);
    if (!m.albedo.empty()) {
        TextureOptions o = base;
        o.channels = 3;
        o.minValue = 0;
        auto probe = loadImage(m.albedo);
        if (!probe) return Error{probe.error().message + " (material.albedo)"};
        o.srgb = !probe->isFloat;  // float colour files are linear
        auto t = uploadTexture2D(probe.value(), o);
        if (!t) return Error{t.error().message + " (material.albedo)"};
        mat.albedo = std::move(t.value());
    }
    if (!m.specular.empty()) {
        TextureOptions o = base;
        o.channels = 1;
        o.minValue = 0;
        auto t = loadMap(m.specular, "specular", o);
        if (!t) return t.error();
        mat.specular = std::move(t.value());
    }
    if (!m.normal.empty()) {
        TextureOptions o = base;
        o.channels = 3;
        // A grey picture is not a normal map (it would spread into
        // (g, g, g)); a two-channel (x, y) one is not supported.
        auto img = loadImage(m.normal);
        if (!img) return Error{img.error().message + " (material.normal)"};
        if (img->channels < 3)
            return makeError(m.normal, "a normal map needs 3 channels (RGB: x, y, z), this one has " +
                                           std::to_string(img->channels) + " (material.normal)");
        auto t = uploadTexture2D(img.value(), o);
        if (!t) return Error{t.error().message + " (material.normal)"};
        mat.normal = std::move(t.value());
    }
    if (!m.ao.empty()) {
        TextureOptions o = base;
        o.channels = 1;
        o.minValue = 0;
        o.maxValue = 1;
        auto t = loadMap(m.ao, "ao", o);
        if (!t) return t.error();
        mat.ao = std::move(t.value());
    }
    return mat;
}

// ---- environment ---------------------------------------------------------

const char* environmentTypeName(EnvironmentType t) {
    switch (t) {
        case EnvironmentType::Sphere: return "sphere";
        case EnvironmentType::Cube: return "cube";
        case EnvironmentType::Equirect: return "equirect";
        default: return "none";
    }
}

namespace {

// The three stored resolutions of `layers` (all of one size) as RGB16F
// arrays without mipmaps (envmap.glsl filters by hand).
Result<Environment> environmentFrom(EnvironmentType type, std::vector<Image> layers, const TextureOptions& o) {
    for (const Image& l : layers) {
        if (l.empty()) return makeError(l.path, "environment picture is empty");
        if (Status s = fitsTexture(l); !s) return s.error();
    }
    // Linear RGB at full resolution.
    for (Image& l : layers) {
        Image lin;
        lin.width = l.width;
        lin.height = l.height;
        lin.channels = 3;
        lin.isFloat = true;
        lin.bitsPerChannel = 32;
        lin.path = l.path;
        // Each picture by its own kind (a cube of PNG and EXR faces): sRGB
        // decoded unless it is a float file; no negative light.
        lin.texels = texelsFor(l, 3, o.srgb && !l.isFloat, /*half=*/true, std::max(0.0f, o.minValue), o.maxValue);
        l = std::move(lin);
    }
    Environment e;
    e.type = type;
    e.width = layers[0].width;
    e.height = layers[0].height;
    for (int level = 0; level < 3; ++level) {
        if (level > 0)
            for (Image& l : layers) l = downsample2(downsample2(l));
        auto tex = gl::createTexture(GL_TEXTURE_2D_ARRAY);
        if (!tex) return tex.error();
        GLuint t = tex->id();
        int w = layers[0].width, h = layers[0].height;
        glTextureStorage3D(t, 1, GL_RGB16F, w, h, static_cast<GLsizei>(layers.size()));
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        for (size_t k = 0; k < layers.size(); ++k)
            glTextureSubImage3D(t, 0, 0, 0, static_cast<GLint>(k), w, h, 1, GL_RGB, GL_FLOAT,
                                layers[k].texels.data());
        glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        if (Status s = gl::checkErrors("uploading an environment map"); !s)
            return makeError(layers[0].path, s.error().message);
        e.levels[level] = std::move(tex.value());
    }
    return e;
}

}  // namespace

Result<Environment> Environment::fromCube(const std::array<Image, 6>& faces, const TextureOptions& opts) {
    for (int i = 0; i < 6; ++i) {
        const Image& f = faces[i];
        if (f.empty()) return makeError(f.path, "cube face " + std::to_string(i) + " is empty");
        if (f.width != f.height || f.width != faces[0].width)
            return makeError(f.path, "cube face is " + std::to_string(f.width) + "x" + std::to_string(f.height) +
                                         "; faces must be square and all " + std::to_string(faces[0].width) +
                                         " wide (as the first)");
    }
    return environmentFrom(EnvironmentType::Cube, std::vector<Image>(faces.begin(), faces.end()), opts);
}

// A sphere map is the picture of a mirrored ball (square); an
// equirectangular one spans 360 x 180 degrees (2:1): any other shape would
// be stretched over the directions without a word.
Result<Environment> Environment::fromSphere(const Image& img, const TextureOptions& opts) {
    if (!img.empty() && img.width != img.height)
        return makeError(img.path, "sphere map is " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                                       "; it must be square (the picture of a mirrored ball)");
    return environmentFrom(EnvironmentType::Sphere, {img}, opts);
}

Result<Environment> Environment::fromEquirect(const Image& img, const TextureOptions& opts) {
    if (!img.empty() && img.width != 2 * img.height)
        return makeError(img.path, "equirectangular map is " + std::to_string(img.width) + "x" +
                                       std::to_string(img.height) + "; it must be twice as wide as high (360 x 180 degrees)");
    return environmentFrom(EnvironmentType::Equirect, {img}, opts);
}

Result<Environment> Environment::load(const SceneEnvironment& s, const TextureOptions& base) {
    Environment e;
    e.intensity = static_cast<float>(s.intensity);
    e.background = s.background;
    if (s.type.empty()) return e;
    TextureOptions o = base;
    o.channels = 3;
    if (s.type == "cube") {
        std::array<Image, 6> faces;
        for (int i = 0; i < 6; ++i) {
            auto img = loadImage(s.faces[i]);
            if (!img) return Error{img.error().message + " (environment.files[" + std::to_string(i) + "])"};
            faces[i] = std::move(img.value());
        }
        o.srgb = true;  // for the 8- and 16-bit faces (environmentFrom)
        auto r = fromCube(faces, o);
        if (!r) return Error{r.error().message + " (environment.files)"};
        r->intensity = e.intensity;
        r->background = e.background;
        return r;
    }
    auto img = loadImage(s.file);
    if (!img) return Error{img.error().message + " (environment.file)"};
    o.srgb = true;  // unless a float file (environmentFrom)
    auto r = s.type == "sphere" ? fromSphere(img.value(), o) : fromEquirect(img.value(), o);
    if (!r) return Error{r.error().message + " (environment.file)"};
    r->intensity = e.intensity;
    r->background = e.background;
    return r;
}

// ---- height ----------------------------------------------------------------

Result<HeightTexture> HeightTexture::create(const HeightMap& map, double scale, double midlevel) {
    if (map.empty()) return Error{"height map is empty"};
    HeightTexture h;
    h.width = map.width();
    h.height = map.height();
    h.scale = static_cast<float>(scale);
    h.midlevel = static_cast<float>(midlevel);
    h.minValue = static_cast<float>(map.minValue());
    h.maxValue = static_cast<float>(map.maxValue());
    h.maxAbsOffset = static_cast<float>(Displacement{&map, scale, midlevel}.maxAbsOffset());
    Image img;
    img.width = h.width;
    img.height = h.height;
    img.channels = 1;
    img.isFloat = true;
    img.bitsPerChannel = 32;
    img.texels.resize(static_cast<size_t>(h.width) * h.height);
    // Bilinear at a texel centre is that texel: the exact level-0 values.
    for (int y = 0; y < h.height; ++y)
        for (int x = 0; x < h.width; ++x)
            img.texels[static_cast<size_t>(y) * h.width + x] =
                static_cast<float>(map.sample((x + 0.5) / h.width, (y + 0.5) / h.height));
    TextureOptions o;
    o.floatStorage = true;
    o.channels = 1;
    o.repeat = map.wrap() == Wrap::Repeat;
    o.anisotropy = 1;  // the ray march passes its own gradients
    auto t = uploadTexture2D(img, o);
    if (!t) return t.error();
    h.texture = std::move(t.value());
    return h;
}

}  // namespace subdisp
