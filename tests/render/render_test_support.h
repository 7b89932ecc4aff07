// Helpers shared by the GL tests: one headless context per test process,
// synthetic meshes and pictures, pixel access in the camera's convention.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "core/camera.h"
#include "core/image.h"
#include "core/pipeline.h"
#include "core/scene.h"
#include "core/tessellate.h"
#include "render/context.h"
#include "render/offscreen.h"
#include "render/renderer.h"

namespace subdisp::test {

// The process's headless context (made on first use). Tests fail, with the
// EGL message, when none can be had.
inline GLContext* context() {
    static std::unique_ptr<GLContext> ctx;
    static std::string error;
    if (!ctx && error.empty()) {
        auto c = createHeadlessContext();
        if (c) ctx = std::move(c.value());
        else error = c.error().message;
    }
    if (!ctx) ADD_FAILURE() << "no headless GL context: " << error;
    return ctx.get();
}

inline Renderer& renderer() {
    static std::unique_ptr<Renderer> r;
    if (!r) {
        context();
        auto made = Renderer::create();
        if (!made) {
            ADD_FAILURE() << made.error().message;
            std::abort();
        }
        r = std::make_unique<Renderer>(std::move(made.value()));
    }
    return *r;
}

// The bundled default scene (models/default_scene.json) at w x h, prepared.
inline Result<PreparedScene> defaultScene(int w, int h) {
    auto scene = loadScene(SUBDISP_MODELS "/default_scene.json");
    if (!scene) return scene.error();
    scene->width = w;
    scene->height_px = h;
    return prepareScene(scene.value());
}

// An n x n grid on the square [-h, h]^2 of the plane z = zOffset, facing +Z,
// UV [0,1]^2 (s along +X, t along +Y), tangent +X, handedness +1.
inline TessMesh quadMesh(int n = 4, double h = 1.0, double zOffset = 0.0) {
    TessMesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            double s = static_cast<double>(i) / n, t = static_cast<double>(j) / n;
            m.P.push_back({(2 * s - 1) * h, (2 * t - 1) * h, zOffset});
            m.N.push_back({0, 0, 1});
            m.T.push_back({1, 0, 0, 1});
            m.UV.push_back({static_cast<float>(s), static_cast<float>(t)});
            m.face.push_back(0);
            m.param.push_back({static_cast<float>(s), static_cast<float>(t)});
            m.posId.push_back(static_cast<int32_t>(m.P.size() - 1));
            m.offset.push_back(static_cast<float>(zOffset));
        }
    auto id = [n](int i, int j) { return static_cast<uint32_t>(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            m.indices.insert(m.indices.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            m.indices.insert(m.indices.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    m.faceTriStart = {0, static_cast<uint32_t>(m.numTriangles())};
    m.faceVertStart = {0, static_cast<uint32_t>(m.P.size())};
    m.numPositions = static_cast<int32_t>(m.P.size());
    return m;
}

// A w x h picture of `channels` channels filled by f(x, y, c).
template <class F>
Image makeImage(int w, int h, int channels, F f, int bits = 8, bool isFloat = false) {
    Image img;
    img.width = w;
    img.height = h;
    img.channels = channels;
    img.bitsPerChannel = bits;
    img.isFloat = isFloat;
    img.path = "<test image>";
    img.texels.resize(static_cast<size_t>(w) * h * channels);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < channels; ++c)
                img.texels[(static_cast<size_t>(y) * w + x) * channels + c] = static_cast<float>(f(x, y, c));
    return img;
}

inline Camera lookAt(glm::dvec3 eye, glm::dvec3 target, double fov, int w, int h, glm::dvec3 up = {0, 1, 0}) {
    auto c = Camera::make(eye, target, up, fov, w, h);
    EXPECT_TRUE(c.ok()) << (c.ok() ? "" : c.error().message);
    Camera cam = c.ok() ? c.value() : Camera{};
    cam.znear = 0.05;
    cam.zfar = 50.0;
    return cam;
}

// Texel of an Image (row 0 = bottom) at camera pixel (px, py) (row 0 = top).
inline float pixel(const Image& img, int px, int py, int c) { return img.at(px, img.height - 1 - py, c); }

// The ray through the centre of camera pixel (px, py), as Camera::project inverts.
inline glm::dvec3 pixelRay(const Camera& cam, int px, int py) {
    glm::dvec3 f = cam.forward();
    glm::dvec3 r = glm::normalize(glm::cross(f, cam.up));
    glm::dvec3 u = glm::cross(r, f);
    double focal = cam.focalPixels();
    double x = (px + 0.5) - cam.width * 0.5, y = cam.height * 0.5 - (py + 0.5);
    return glm::normalize(f * focal + r * x + u * y);
}

struct Diff {
    double maxAbs = 0, meanAbs = 0;
    int64_t over = 0;  // channel values differing by more than the threshold
};
// Over RGB of two equally sized images, where mask (if given) is true.
inline Diff diff(const Image& a, const Image& b, double threshold, const std::vector<bool>* mask = nullptr) {
    Diff d;
    int64_t n = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            if (mask && !(*mask)[static_cast<size_t>(y) * a.width + x]) continue;
            for (int c = 0; c < 3; ++c) {
                double e = std::abs(a.at(x, y, c) - b.at(x, y, c));
                d.maxAbs = std::max(d.maxAbs, e);
                d.meanAbs += e;
                d.over += e > threshold;
                ++n;
            }
        }
    if (n) d.meanAbs /= n;
    return d;
}

}  // namespace subdisp::test
