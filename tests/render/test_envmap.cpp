// Environment maps: the CPU formulas of core/envmap_math.h, and rendered
// background pixels compared with them. The maps are synthetic: every
// texel stores its own (u, v) (and the face), so a bilinear lookup returns
// the (u, v) it was made at, and the picture says where it was sampled.
#include "render_test_support.h"

#include "core/envmap_math.h"

namespace subdisp {
namespace {

using test::context;
using test::renderer;

// ---- CPU ---------------------------------------------------------------------

TEST(CubeMapMath, LectureExample) {
    CubeLookup c = cubeFaceLookup({0.6, 0.3, 0.8});
    EXPECT_EQ(c.face, CubePosZ);
    EXPECT_DOUBLE_EQ(c.u, (0.6 / 0.8 + 1) / 2);  // 0.875
    EXPECT_DOUBLE_EQ(c.v, (0.3 / 0.8 + 1) / 2);  // 0.6875
    EXPECT_DOUBLE_EQ(c.u, 0.875);
    EXPECT_DOUBLE_EQ(c.v, 0.6875);
    // Length does not matter.
    CubeLookup c2 = cubeFaceLookup({6, 3, 8});
    EXPECT_EQ(c2.face, c.face);
    EXPECT_DOUBLE_EQ(c2.u, c.u);
}

TEST(CubeMapMath, FaceCentresAndAxes) {
    const glm::dvec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (int f = 0; f < 6; ++f) {
        CubeLookup c = cubeFaceLookup(axes[f]);
        EXPECT_EQ(c.face, f);
        EXPECT_DOUBLE_EQ(c.u, 0.5);
        EXPECT_DOUBLE_EQ(c.v, 0.5);
    }
    // Side faces have v up = +Y.
    for (int f : {CubePosX, CubeNegX, CubePosZ, CubeNegZ}) {
        glm::dvec3 d = axes[f] + glm::dvec3(0, 0.5, 0);
        EXPECT_GT(cubeFaceLookup(d).v, 0.5) << "face " << f;
    }
}

TEST(CubeMapMath, TiesPreferXThenY) {
    // |x| = |y|: X wins; |y| = |z|: Y wins; all equal: X.
    CubeLookup a = cubeFaceLookup({1, 1, 0});
    EXPECT_EQ(a.face, CubePosX);
    EXPECT_DOUBLE_EQ(a.u, 0.5);
    EXPECT_DOUBLE_EQ(a.v, 1.0);
    EXPECT_EQ(cubeFaceLookup({-1, 1, 0}).face, CubeNegX);
    EXPECT_EQ(cubeFaceLookup({0, 1, -1}).face, CubePosY);
    EXPECT_EQ(cubeFaceLookup({0, -1, 1}).face, CubeNegY);
    EXPECT_EQ(cubeFaceLookup({1, 1, 1}).face, CubePosX);
    EXPECT_EQ(cubeFaceLookup({-1, -1, -1}).face, CubeNegX);
    // On an edge both faces name the same point of the cube.
    for (glm::dvec3 r : {glm::dvec3(1, 1, 0), glm::dvec3(0, 1, -1), glm::dvec3(-1, 0, 1), glm::dvec3(1, -1, 1)}) {
        CubeLookup c = cubeFaceLookup(r);
        glm::dvec3 p = cubeFaceDirection(c.face, c.u, c.v);
        glm::dvec3 want = r / std::max({std::abs(r.x), std::abs(r.y), std::abs(r.z)});
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[k], want[k], 1e-12);
    }
}

TEST(CubeMapMath, InverseRoundTripAndZero) {
    for (int f = 0; f < 6; ++f)
        for (double u : {0.05, 0.3, 0.77})
            for (double v : {0.1, 0.5, 0.93}) {
                CubeLookup c = cubeFaceLookup(cubeFaceDirection(f, u, v));
                EXPECT_EQ(c.face, f);
                EXPECT_NEAR(c.u, u, 1e-12);
                EXPECT_NEAR(c.v, v, 1e-12);
            }
    CubeLookup z = cubeFaceLookup({0, 0, 0});
    EXPECT_TRUE(std::isfinite(z.u) && std::isfinite(z.v));
}

TEST(SphereMapMath, PolesAreFinite) {
    glm::dvec2 c = sphereMapUV({0, 0, 1});
    EXPECT_DOUBLE_EQ(c.x, 0.5);
    EXPECT_DOUBLE_EQ(c.y, 0.5);
    glm::dvec2 back = sphereMapUV({0, 0, -1});  // the rim; phi = 0 by definition
    EXPECT_DOUBLE_EQ(back.x, 1.0);
    EXPECT_DOUBLE_EQ(back.y, 0.5);
    for (glm::dvec3 r : {glm::dvec3(1e-300, 0, -1), glm::dvec3(0, 1e-12, -1), glm::dvec3(0, 0, 0),
                         glm::dvec3(-1e-15, 1e-15, 1)}) {
        glm::dvec2 uv = sphereMapUV(r);
        EXPECT_TRUE(std::isfinite(uv.x) && std::isfinite(uv.y));
        EXPECT_GE(uv.x, 0.0);
        EXPECT_LE(uv.x, 1.0);
    }
    // Equal to OpenGL's GL_SPHERE_MAP formula away from -Z.
    for (glm::dvec3 r : {glm::dvec3(1, 0, 0), glm::dvec3(0.3, -0.5, 0.2), glm::dvec3(-0.4, 0.1, -0.6)}) {
        r = glm::normalize(r);
        double m = 2 * std::sqrt(r.x * r.x + r.y * r.y + (r.z + 1) * (r.z + 1));
        glm::dvec2 uv = sphereMapUV(r);
        EXPECT_NEAR(uv.x, r.x / m + 0.5, 1e-12);
        EXPECT_NEAR(uv.y, r.y / m + 0.5, 1e-12);
    }
}

TEST(EquirectMath, AxesAndPoles) {
    EXPECT_NEAR(equirectUV({0, 0, -1}).x, 0.5, 1e-12);
    EXPECT_NEAR(equirectUV({1, 0, 0}).x, 0.75, 1e-12);
    EXPECT_NEAR(equirectUV({-1, 0, 0}).x, 0.25, 1e-12);
    EXPECT_NEAR(equirectUV({0, 0, -1}).y, 0.5, 1e-12);
    glm::dvec2 up = equirectUV({0, 1, 0}), down = equirectUV({0, -2, 0});
    EXPECT_DOUBLE_EQ(up.x, 0.5);
    EXPECT_DOUBLE_EQ(up.y, 1.0);
    EXPECT_DOUBLE_EQ(down.y, 0.0);
}

// ---- rendered pixels ------------------------------------------------------------

constexpr int kFace = 16;  // face size of the synthetic cube map

// Face k's texel (x, y) holds (k / 5, u, v) of its centre.
std::array<Image, 6> uvCube() {
    std::array<Image, 6> faces;
    for (int k = 0; k < 6; ++k)
        faces[k] = test::makeImage(
            kFace, kFace, 3,
            [k](int x, int y, int c) { return c == 0 ? k / 5.0 : c == 1 ? (x + 0.5) / kFace : (y + 0.5) / kFace; }, 32,
            true);
    return faces;
}

// Linear colour of the centre pixel of a 33 x 33 background looking along d
// (an odd size puts that pixel's centre exactly on the view axis).
glm::dvec3 centreColour(const Environment& env, glm::dvec3 d) {
    glm::dvec3 up = std::abs(d.y) > 0.9 * glm::length(d) ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    DrawInputs in;
    in.environment = &env;
    in.camera = test::lookAt({0, 0, 0}, d, 10, 33, 33, up);
    OffscreenOptions o;
    o.width = o.height = 33;
    auto r = renderOffscreen(renderer(), in, RenderSettings{}, o);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    if (!r.ok()) return glm::dvec3(-1);
    return {test::pixel(r->color, 16, 16, 0), test::pixel(r->color, 16, 16, 1), test::pixel(r->color, 16, 16, 2)};
}

// What the synthetic cube shows at (face, u, v): u, v clamped to the texel
// centres of the face (bilinear clamps there).
glm::dvec3 cubeExpect(int face, double u, double v) {
    double lo = 0.5 / kFace, hi = 1 - lo;
    return {face / 5.0, std::clamp(u, lo, hi), std::clamp(v, lo, hi)};
}

TEST(CubeMapRender, LectureExamplePixel) {
    ASSERT_TRUE(context());
    TextureOptions o;
    o.srgb = false;
    auto env = Environment::fromCube(uvCube(), o);
    ASSERT_TRUE(env.ok()) << env.error().message;
    glm::dvec3 r(0.6, 0.3, 0.8);
    CubeLookup c = cubeFaceLookup(r);
    glm::dvec3 got = centreColour(env.value(), r);
    glm::dvec3 want = cubeExpect(c.face, c.u, c.v);
    EXPECT_NEAR(got.x, want.x, 1e-3) << "face";
    EXPECT_NEAR(got.y, 0.875, 2e-3) << "u";
    EXPECT_NEAR(got.z, 0.6875, 2e-3) << "v";
}

TEST(CubeMapRender, EveryFaceAndOffAxisDirections) {
    ASSERT_TRUE(context());
    TextureOptions o;
    auto env = Environment::fromCube(uvCube(), o);
    ASSERT_TRUE(env.ok()) << env.error().message;
    for (glm::dvec3 r : {glm::dvec3(1, 0.2, -0.3), glm::dvec3(-1, -0.4, 0.25), glm::dvec3(0.3, 1, 0.1),
                         glm::dvec3(-0.2, -1, -0.35), glm::dvec3(0.1, -0.3, 1), glm::dvec3(0.45, 0.2, -1)}) {
        CubeLookup c = cubeFaceLookup(r);
        glm::dvec3 got = centreColour(env.value(), r), want = cubeExpect(c.face, c.u, c.v);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], 2e-3) << "r = " << r.x << "," << r.y << "," << r.z;
    }
}

// Ties: the GPU may round the pixel's direction onto either face; it must
// show one of the two (face, u, v) that name the point on the edge/corner.
TEST(CubeMapRender, TiesShowThePointOnTheEdge) {
    ASSERT_TRUE(context());
    auto env = Environment::fromCube(uvCube(), TextureOptions{});
    ASSERT_TRUE(env.ok()) << env.error().message;
    for (glm::dvec3 r : {glm::dvec3(1, 1, 0), glm::dvec3(0, 1, -1), glm::dvec3(-1, 0, -1), glm::dvec3(1, 1, 1)}) {
        glm::dvec3 got = centreColour(env.value(), r);
        int face = static_cast<int>(std::lround(got.x * 5));
        ASSERT_GE(face, 0);
        ASSERT_LT(face, 6);
        // The (u, v) on that face of the same cube point, for the face the GPU used.
        glm::dvec3 p = r / std::max({std::abs(r.x), std::abs(r.y), std::abs(r.z)});
        glm::dvec3 q = p;  // nudge the point onto `face` so the lookup picks it
        const glm::dvec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        q += 1e-9 * axes[face];
        CubeLookup c = cubeFaceLookup(q);
        ASSERT_EQ(c.face, face) << "the GPU used face " << face << ", which does not touch r";
        glm::dvec3 want = cubeExpect(face, c.u, c.v);
        EXPECT_NEAR(got.y, want.y, 2e-3);
        EXPECT_NEAR(got.z, want.z, 2e-3);
        // And the CPU's own tie rule picks one of the faces that touch the
        // point: one of its largest components.
        const CubeLookup own = cubeFaceLookup(r);
        const double m = std::max({std::abs(r.x), std::abs(r.y), std::abs(r.z)});
        EXPECT_EQ(std::abs(r[own.face / 2]), m) << "face " << own.face;
        EXPECT_EQ(r[own.face / 2] > 0, own.face % 2 == 0) << "face " << own.face;
    }
}

TEST(SphereMapRender, PolesWithoutNaN) {
    ASSERT_TRUE(context());
    const int n = 64;
    Image img = test::makeImage(n, n, 3, [](int x, int y, int c) {
        return c == 0 ? (x + 0.5) / n : c == 1 ? (y + 0.5) / n : 1.0;
    }, 32, true);
    auto env = Environment::fromSphere(img, TextureOptions{});
    ASSERT_TRUE(env.ok()) << env.error().message;
    for (glm::dvec3 r : {glm::dvec3(0, 0, 1), glm::dvec3(0, 0, -1), glm::dvec3(1e-7, 0, -1), glm::dvec3(0.5, 0.3, 0.8),
                         glm::dvec3(-0.6, 0.2, -0.3)}) {
        glm::dvec3 got = centreColour(env.value(), r);
        for (int k = 0; k < 3; ++k) ASSERT_TRUE(std::isfinite(got[k])) << "NaN at r = " << r.z;
        EXPECT_NEAR(got.z, 1.0, 1e-3);
        if (r.z < -0.99) {
            // The -Z pole is the whole rim: neighbouring pixels look up points
            // all around it, so the filter blends the rim. Finite and on it.
            EXPECT_GT(std::hypot(got.x - 0.5, got.y - 0.5), 0.3);
            continue;
        }
        glm::dvec2 uv = sphereMapUV(r);
        double lo = 0.5 / n, hi = 1 - lo;
        EXPECT_NEAR(got.x, std::clamp(uv.x, lo, hi), 3e-3) << r.x << "," << r.y << "," << r.z;
        EXPECT_NEAR(got.y, std::clamp(uv.y, lo, hi), 3e-3) << r.x << "," << r.y << "," << r.z;
    }
}

TEST(EquirectRender, PixelsMatchTheCpuFormulaAndPolesAreFinite) {
    ASSERT_TRUE(context());
    const int w = 64, h = 32;
    Image img = test::makeImage(w, h, 3, [](int x, int y, int c) {
        return c == 0 ? (x + 0.5) / w : c == 1 ? (y + 0.5) / h : 1.0;
    }, 32, true);
    auto env = Environment::fromEquirect(img, TextureOptions{});
    ASSERT_TRUE(env.ok()) << env.error().message;
    for (glm::dvec3 r : {glm::dvec3(0, 0, -1), glm::dvec3(0.7, 0.2, -0.4), glm::dvec3(-0.5, -0.6, 0.3)}) {
        glm::dvec3 got = centreColour(env.value(), r);
        glm::dvec2 uv = equirectUV(r);
        EXPECT_NEAR(got.x, uv.x, 3e-3);
        EXPECT_NEAR(got.y, uv.y, 3e-3);
    }
    for (glm::dvec3 r : {glm::dvec3(0, 1, 0), glm::dvec3(0, -1, 0)}) {
        glm::dvec3 got = centreColour(env.value(), r);
        for (int k = 0; k < 3; ++k) EXPECT_TRUE(std::isfinite(got[k]));
    }
}

// Every picture of an environment is decoded by its own kind: the faces of
// one cube may mix 8-bit (sRGB) and float (linear) files; the first face's
// kind used to decide for all six.
TEST(EnvironmentFiles, EachCubeFaceIsDecodedByItsOwnKind) {
    ASSERT_TRUE(context());
    for (int floatFace : {5, 0}) {
        std::array<Image, 6> faces;
        for (int k = 0; k < 6; ++k)
            faces[k] = k == floatFace ? test::makeImage(8, 8, 3, [](int, int, int) { return 0.5; }, 32, true)
                                      : test::makeImage(8, 8, 3, [](int, int, int) { return 128 / 255.0; });
        TextureOptions o;
        o.srgb = true;
        auto env = Environment::fromCube(faces, o);
        ASSERT_TRUE(env.ok()) << env.error().message;
        const double px = centreColour(env.value(), {1, 0, 0}).x, nz = centreColour(env.value(), {0, 0, -1}).x;
        const double srgb = srgbToLinear(128 / 255.0);
        EXPECT_NEAR(px, floatFace == 0 ? 0.5 : srgb, 2e-3) << "float face " << floatFace;
        EXPECT_NEAR(nz, floatFace == 5 ? 0.5 : srgb, 2e-3) << "float face " << floatFace;
    }
}

// A sphere map must be square and an equirectangular one 2:1 (they were
// stretched over the directions silently); negative light in a float file
// is clamped to none.
TEST(EnvironmentFiles, ShapesAreCheckedAndNegativeLightClamped) {
    ASSERT_TRUE(context());
    auto grey = [](int w, int h, double v) { return test::makeImage(w, h, 3, [v](int, int, int) { return v; }, 32, true); };
    auto sphere = Environment::fromSphere(grey(64, 48, 0.5), {});
    ASSERT_FALSE(sphere.ok());
    EXPECT_EQ(sphere.error().message, "<test image>: sphere map is 64x48; it must be square (the picture of a mirrored ball)");
    auto eq = Environment::fromEquirect(grey(32, 32, 0.5), {});
    ASSERT_FALSE(eq.ok());
    EXPECT_EQ(eq.error().message,
              "<test image>: equirectangular map is 32x32; it must be twice as wide as high (360 x 180 degrees)");
    auto negative = Environment::fromEquirect(grey(64, 32, -1.0), {});
    ASSERT_TRUE(negative.ok()) << negative.error().message;
    const glm::dvec3 c = centreColour(negative.value(), {0.3, 0.2, -0.9});
    for (int k = 0; k < 3; ++k) EXPECT_EQ(c[k], 0.0);
}

// Reflection on a surface: a mirror quad (n = +Z) seen by a camera on its
// axis. At every pixel the colour is the cube lookup of r = 2(n.v)n - v for
// that pixel's surface point, computed here from the pixel's ray: r mirrors
// the view vector's x and y, so it differs from a lookup of n (the same
// colour everywhere) and of v (u and v flipped) off the centre.
TEST(Reflection, MirrorQuadReflectsTheViewDirection) {
    ASSERT_TRUE(context());
    auto env = Environment::fromCube(uvCube(), TextureOptions{});
    ASSERT_TRUE(env.ok());
    auto mesh = GpuMesh::upload(test::quadMesh());
    ASSERT_TRUE(mesh.ok());
    Material m;
    m.params.reflectivity = 1.0f;
    DrawInputs in;
    in.mesh = &mesh.value();
    in.material = &m;
    in.environment = &env.value();
    in.camera = test::lookAt({0, 0, 3}, {0, 0, 0}, 20, 33, 33);
    OffscreenOptions o;
    o.width = o.height = 33;
    auto r = renderOffscreen(renderer(), in, RenderSettings{}, o);
    ASSERT_TRUE(r.ok()) << r.error().message;
    const glm::dvec3 eye = in.camera.eye, n{0, 0, 1};
    int checked = 0;
    double spreadU = 0;
    for (int py = 2; py < 31; py += 4)
        for (int px = 2; px < 31; px += 4) {
            const glm::dvec3 d = test::pixelRay(in.camera, px, py);
            const glm::dvec3 p = eye + (-eye.z / d.z) * d;  // on the quad's plane z = 0
            const glm::dvec3 v = glm::normalize(eye - p);
            const CubeLookup c = cubeFaceLookup(reflectView(n, v));
            ASSERT_EQ(c.face, CubePosZ);
            EXPECT_NEAR(test::pixel(r->color, px, py, 0), c.face / 5.0, 1e-3) << px << "," << py;
            EXPECT_NEAR(test::pixel(r->color, px, py, 1), c.u, 2e-3) << px << "," << py;
            EXPECT_NEAR(test::pixel(r->color, px, py, 2), c.v, 2e-3) << px << "," << py;
            spreadU = std::max(spreadU, std::abs(c.u - 0.5));
            ++checked;
        }
    EXPECT_EQ(checked, 64);
    EXPECT_GT(spreadU, 0.05);  // the lookups span many texels: n or v would be told apart
}

}  // namespace
}  // namespace subdisp
