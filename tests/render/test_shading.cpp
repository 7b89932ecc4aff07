// Blinn-Phong and the material maps, pixel by pixel against the CPU formulas
// of core/shading_math.h (an independent computation in double).
#include "render_test_support.h"

#include <glm/trigonometric.hpp>

#include "core/shading_math.h"
#include "render/render_target.h"

namespace subdisp {
namespace {

using test::context;
using test::renderer;

struct QuadScene {
    Camera cam = test::lookAt({0, 0, 3}, {0, 0, 0}, 40, 64, 64);
    Lights lights;
    MaterialParams params;
    glm::dvec3 albedoTexel{153 / 255.0, 102 / 255.0, 51 / 255.0};  // sRGB-encoded bytes
    double roughnessTexel = 128 / 255.0;
    double aoTexel = 100 / 255.0;
    bool useMaps = true;
    std::optional<glm::dvec3> normalTexel;  // constant normal-map colour c
};

// CPU radiance at the quad point seen through pixel (px, py); false off the quad.
bool expectedRadiance(const QuadScene& q, int px, int py, glm::dvec3& out) {
    glm::dvec3 d = test::pixelRay(q.cam, px, py);
    double t = -q.cam.eye.z / d.z;
    glm::dvec3 p = q.cam.eye + t * d;
    if (std::abs(p.x) > 0.95 || std::abs(p.y) > 0.95) return false;  // keep off the edges
    const MaterialParams& m = q.params;
    glm::dvec3 n(0, 0, 1);
    if (q.normalTexel) n = decodeNormal(*q.normalTexel, m.normalYUp, m.normalStrength);  // T=+X, B=+Y, N=+Z
    glm::dvec3 A = glm::dvec3(m.baseColor);
    double exponent = m.shininess, ao = 1;
    if (q.useMaps) {
        A *= glm::dvec3(srgbToLinear(q.albedoTexel.x), srgbToLinear(q.albedoTexel.y), srgbToLinear(q.albedoTexel.z));
        exponent = specularExponent(q.roughnessTexel, m.specularKind, m.shininessMax);
        ao = 1.0 + (q.aoTexel - 1.0) * m.aoStrength;
    }
    BlinnPhongTerms b;
    b.n = n;
    b.v = glm::normalize(q.cam.eye - p);
    b.l = glm::normalize(q.lights.direction);
    b.albedo = A;
    b.ambient = q.lights.ambient;
    b.light = q.lights.color * q.lights.intensity;
    b.ka = m.ka;
    b.kd = m.kd;
    b.ks = m.ks;
    b.exponent = exponent;
    b.aoAmbient = ao;
    b.aoDiffuse = m.aoDiffuse ? ao : 1.0;
    out = blinnPhong(b);
    if (q.lights.point) {
        glm::dvec3 L = q.lights.pointPosition - p;
        double d2 = glm::dot(L, L);
        b.l = L / std::sqrt(d2);
        b.ambient = glm::dvec3(0);
        b.light = q.lights.pointColor * q.lights.pointIntensity / d2;
        out += blinnPhong(b);
    }
    return true;
}

Material makeMaterial(const QuadScene& q) {
    Material m;
    m.params = q.params;
    if (q.useMaps) {
        TextureOptions srgb;
        srgb.srgb = true;
        m.albedo = std::move(uploadTexture2D(test::makeImage(4, 4, 3, [&](int, int, int c) { return q.albedoTexel[c]; }),
                                             srgb)
                                 .value());
        m.specular =
            std::move(uploadTexture2D(test::makeImage(4, 4, 1, [&](int, int, int) { return q.roughnessTexel; }), {})
                          .value());
        m.ao = std::move(uploadTexture2D(test::makeImage(4, 4, 1, [&](int, int, int) { return q.aoTexel; }), {}).value());
    }
    if (q.normalTexel)
        m.normal = std::move(
            uploadTexture2D(test::makeImage(4, 4, 3, [&](int, int, int c) { return (*q.normalTexel)[c]; }), {}).value());
    return m;
}

// Renders the quad and compares every interior pixel with the CPU, after
// both are quantised to 8-bit sRGB.
void checkQuad(const QuadScene& q, RenderMode mode, double tolerance255) {
    ASSERT_TRUE(context());
    auto mesh = GpuMesh::upload(test::quadMesh());
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    Material mat = makeMaterial(q);
    DrawInputs in;
    in.mesh = &mesh.value();
    in.material = &mat;
    in.camera = q.cam;
    in.lights = q.lights;
    RenderSettings s;
    s.mode = mode;
    OffscreenOptions o;
    o.width = q.cam.width;
    o.height = q.cam.height;
    auto r = renderOffscreen(renderer(), in, s, o);
    ASSERT_TRUE(r.ok()) << r.error().message;
    Image shown = toDisplay(r->color, true);
    int checked = 0;
    double worst = 0;
    for (int py = 0; py < q.cam.height; ++py)
        for (int px = 0; px < q.cam.width; ++px) {
            glm::dvec3 I;
            if (!expectedRadiance(q, px, py, I)) continue;
            for (int c = 0; c < 3; ++c) {
                double want = std::lround(255.0 * linearToSrgb(I[c]));
                double got = 255.0 * test::pixel(shown, px, py, c);
                worst = std::max(worst, std::abs(want - got));
                ASSERT_LE(std::abs(want - got), tolerance255)
                    << "pixel (" << px << ", " << py << ") channel " << c << ": CPU " << want << " GPU " << got;
            }
            ++checked;
        }
    EXPECT_GT(checked, 1500);  // most of the 64 x 64 image is quad
    ::testing::Test::RecordProperty("max_abs_diff_255", std::to_string(worst));
}

QuadScene litScene() {
    QuadScene q;
    q.params.baseColor = {0.9f, 1.0f, 0.8f};
    q.params.ka = 0.9f;
    q.params.kd = 0.8f;
    q.params.ks = 0.5f;
    q.params.shininess = 20;
    q.params.shininessMax = 200;
    q.params.aoStrength = 0.8f;
    q.params.aoDiffuse = true;
    q.lights.ambient = {0.1, 0.12, 0.15};
    return q;
}

TEST(Shading, FlatQuadLitHeadOnMatchesCpuBlinnPhong) {
    QuadScene q = litScene();
    q.lights.direction = {0, 0, 1};  // from the camera
    q.lights.color = {1.0, 0.95, 0.9};
    checkQuad(q, RenderMode::Displaced, 2.0);
}

TEST(Shading, ObliqueAndPointLightMatchCpu) {
    QuadScene q = litScene();
    q.lights.direction = {-0.3, 0.4, 0.85};
    q.lights.point = true;
    q.lights.pointPosition = {0.5, 0.4, 1.2};
    q.lights.pointColor = {0.8, 0.9, 1.0};
    q.lights.pointIntensity = 0.6;
    checkQuad(q, RenderMode::Displaced, 2.0);
}

TEST(Shading, SpecularKindsMatchCpu) {
    for (SpecularKind k : {SpecularKind::Exponent, SpecularKind::Gloss}) {
        QuadScene q = litScene();
        q.params.specularKind = k;
        q.roughnessTexel = 0.25;  // exponent 50 / gloss -> roughness 0.75
        q.lights.direction = {0.2, -0.1, 1.0};
        checkQuad(q, RenderMode::Displaced, 2.0);
    }
}

TEST(Shading, FlatModeIgnoresMaps) {
    QuadScene q = litScene();
    q.lights.direction = {0.3, 0.3, 1.0};
    QuadScene cpu = q;
    cpu.useMaps = false;  // what flat mode must show even though maps are bound
    ASSERT_TRUE(context());
    auto mesh = GpuMesh::upload(test::quadMesh());
    ASSERT_TRUE(mesh.ok());
    Material mat = makeMaterial(q);
    DrawInputs in;
    in.mesh = &mesh.value();
    in.material = &mat;
    in.camera = q.cam;
    in.lights = q.lights;
    RenderSettings s;
    s.mode = RenderMode::Flat;
    OffscreenOptions o;
    o.width = o.height = 64;
    auto r = renderOffscreen(renderer(), in, s, o);
    ASSERT_TRUE(r.ok()) << r.error().message;
    Image shown = toDisplay(r->color, true);
    glm::dvec3 I;
    ASSERT_TRUE(expectedRadiance(cpu, 32, 32, I));
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(255.0 * test::pixel(shown, 32, 32, c), std::lround(255.0 * linearToSrgb(I[c])), 2.0);
}

// ---- normal maps -------------------------------------------------------------

TEST(NormalMap, EncodingRoundTripOnCpu) {
    // c = 255 (n/2 + 0.5), n = 2c - 1: 8-bit quantisation moves n by < 1/255 per component.
    for (glm::dvec3 n : {glm::dvec3(0, 0, 1), glm::dvec3(0.3, -0.2, 0.93), glm::dvec3(-0.7, 0.1, 0.7),
                         glm::dvec3(0.99, 0.0, 0.14)}) {
        n = glm::normalize(n);
        glm::ivec3 c = encodeNormal8(n);
        glm::dvec3 back = decodeNormal(glm::dvec3(c) / 255.0);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], n[k], 2.0 / 255.0) << "component " << k;
        EXPECT_GT(glm::dot(back, n), std::cos(glm::radians(0.6)));
    }
    // The flat normal is the familiar (128, 128, 255).
    EXPECT_EQ(encodeNormal8({0, 0, 1}), glm::ivec3(128, 128, 255));
    // -Y maps flip green; strength scales the tilt.
    glm::dvec3 c(0.7, 0.7, 0.9);
    EXPECT_NEAR(decodeNormal(c, false).y, -decodeNormal(c, true).y, 1e-12);
    EXPECT_LT(std::abs(decodeNormal(c, true, 0.5).x), std::abs(decodeNormal(c, true, 1.0).x));
}

// The shading normal at the centre of a 64 x 64 normals view (n/2 + 1/2) of
// the mesh in normal-map mode; false (and a failure) when it did not render.
bool centreNormal(const GpuMesh& mesh, const Material& mat, const Camera& cam, glm::dvec3& out) {
    DrawInputs in;
    in.mesh = &mesh;
    in.material = &mat;
    in.camera = cam;
    RenderSettings s;
    s.mode = RenderMode::NormalMap;
    s.debug = DebugView::Normals;
    OffscreenOptions o;
    o.width = o.height = 64;
    auto r = renderOffscreen(renderer(), in, s, o);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    if (!r.ok()) return false;
    for (int k = 0; k < 3; ++k) out[k] = test::pixel(r->color, 32, 32, k);
    return true;
}

// The normals debug view shows the shading normal as n/2 + 1/2: on the
// quad (T = +X, B = +Y, N = +Z) that is the decoded texel itself.
TEST(NormalMap, RoundTripThroughTheGpu) {
    ASSERT_TRUE(context());
    auto mesh = GpuMesh::upload(test::quadMesh());
    ASSERT_TRUE(mesh.ok());
    for (bool yUp : {true, false}) {
        glm::dvec3 n = glm::normalize(glm::dvec3(0.35, -0.25, 0.9));
        glm::dvec3 c = glm::dvec3(encodeNormal8(n)) / 255.0;
        QuadScene q = litScene();
        q.normalTexel = c;
        q.params.normalYUp = yUp;
        Material mat = makeMaterial(q);
        glm::dvec3 got;
        ASSERT_TRUE(centreNormal(mesh.value(), mat, q.cam, got));
        glm::dvec3 want = decodeNormal(c, yUp) * 0.5 + 0.5;
        for (int c2 = 0; c2 < 3; ++c2) {
            EXPECT_NEAR(got[c2], want[c2], 2e-3) << "yUp " << yUp << " channel " << c2;
            // and close to the normal that was encoded (green mirrored for -Y)
            double orig = (c2 == 1 && !yUp ? -n[c2] : n[c2]) * 0.5 + 0.5;
            EXPECT_NEAR(got[c2], orig, 2.0 / 255.0);
        }
    }
}

TEST(NormalMap, ShadedWithTheDecodedNormalMatchesCpu) {
    QuadScene q = litScene();
    q.normalTexel = glm::dvec3(encodeNormal8(glm::normalize(glm::dvec3(-0.3, 0.2, 0.93)))) / 255.0;
    q.lights.direction = {0.4, 0.2, 0.9};
    checkQuad(q, RenderMode::NormalMap, 2.0);
}

// The highlight needs the light above the surface: here n.l < 0 while n.h
// > 0 (a light just below the horizon, the viewer head-on), so only the
// ambient term is left. And an exponent of 0 is x^0 = 1 everywhere the light
// is above (GLSL leaves pow(0, 0) undefined; the shader does not use it).
TEST(Shading, NoHighlightFromBelowTheHorizonAndExponentZero) {
    QuadScene below = litScene();
    below.params.ks = 1.0f;
    below.lights.direction = {0.9, 0.0, -0.1};
    checkQuad(below, RenderMode::Displaced, 2.0);
    QuadScene flat = litScene();
    flat.useMaps = false;
    flat.params.shininess = 0;
    flat.params.ks = 0.3f;
    flat.lights.direction = {0.2, -0.3, 0.9};
    checkQuad(flat, RenderMode::Displaced, 2.0);
}

// The normal map's frame, seen from either side and with either handedness,
// through the normals debug view at the centre of the quad (T = dS/ds, B =
// dS/dt, N = +Z): a mirrored frame (s running along -X: T = -X, w = -1)
// turns the map's x; seen from behind, the mapped normal is the front one
// reversed (the maps describe one surface, where a bump is a dent from the
// other side), not the front one turned about T.
TEST(NormalMap, BackFacesAndMirroredFramesShowTheOrientedNormal) {
    ASSERT_TRUE(context());
    const glm::dvec3 nt = glm::normalize(glm::dvec3(0.35, -0.25, 0.9));  // tangent space
    const glm::dvec3 c = glm::dvec3(encodeNormal8(nt)) / 255.0;
    const glm::dvec3 decoded = decodeNormal(c, true);
    for (bool mirrored : {false, true})
        for (bool behind : {false, true}) {
            TessMesh tm = test::quadMesh();
            if (mirrored)
                for (size_t i = 0; i < tm.P.size(); ++i) {
                    tm.UV[i].x = 1.0f - tm.UV[i].x;
                    tm.T[i] = {-1, 0, 0, -1};
                }
            auto mesh = GpuMesh::upload(tm);
            ASSERT_TRUE(mesh.ok());
            QuadScene q = litScene();
            q.normalTexel = c;
            Material mat = makeMaterial(q);
            glm::dvec3 got;
            ASSERT_TRUE(centreNormal(mesh.value(), mat, test::lookAt({0, 0, behind ? -3.0 : 3.0}, {0, 0, 0}, 40, 64, 64), got));
            glm::dvec3 front = mirrored ? glm::dvec3(-decoded.x, decoded.y, decoded.z) : decoded;
            glm::dvec3 want = (behind ? -front : front) * 0.5 + 0.5;
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(got[k], want[k], 2e-3)
                    << (mirrored ? "mirrored" : "right-handed") << (behind ? ", behind" : ", in front") << ", channel " << k;
        }
}

TEST(Textures, SrgbDecodeOnUploadAndDataMapsUntouched) {
    ASSERT_TRUE(context());
    // A linear data map keeps 8-bit values exactly; an sRGB map is decoded.
    Image img = test::makeImage(2, 2, 1, [](int x, int y, int) { return (x + 2 * y) * 60 / 255.0; });
    auto data = uploadTexture2D(img, {});
    ASSERT_TRUE(data.ok());
    TextureOptions so;
    so.srgb = true;
    auto col = uploadTexture2D(img, so);
    ASSERT_TRUE(col.ok());
    float a[4 * 3] = {}, b[4 * 3] = {};
    glGetTextureImage(data->id(), 0, GL_RGB, GL_FLOAT, sizeof a, a);
    glGetTextureImage(col->id(), 0, GL_RGB, GL_FLOAT, sizeof b, b);
    for (int i = 0; i < 4; ++i) {
        double v = i * 60 / 255.0;
        EXPECT_NEAR(a[3 * i], v, 1e-6);
        EXPECT_NEAR(b[3 * i], srgbToLinear(v), 1e-3);
    }
}

// A grey picture with alpha (2 channels) fills RGB with the grey and keeps
// the alpha (its alpha went into green, and blue was 0); a role's range is
// enforced on upload (an AO of 3 or a colour of -1 from a float file).
TEST(Textures, GreyAndAlphaFillRgbAndValuesAreClampedToTheRole) {
    ASSERT_TRUE(context());
    Image ga = test::makeImage(2, 1, 2, [](int x, int, int c) { return c == 0 ? 0.25 * (x + 1) : 0.75; }, 32, true);
    TextureOptions o;
    o.channels = 4;
    auto t = uploadTexture2D(ga, o);
    ASSERT_TRUE(t.ok());
    float rgba[2 * 4] = {};
    glGetTextureImage(t->id(), 0, GL_RGBA, GL_FLOAT, sizeof rgba, rgba);
    for (int x = 0; x < 2; ++x) {
        for (int c = 0; c < 3; ++c) EXPECT_EQ(rgba[4 * x + c], 0.25f * (x + 1)) << x << " " << c;
        EXPECT_EQ(rgba[4 * x + 3], 0.75f);
    }
    Image wild = test::makeImage(3, 1, 1, [](int x, int, int) { return x == 0 ? -1.0 : x == 1 ? 0.5 : 3.0; }, 32, true);
    TextureOptions ao;
    ao.channels = 1;
    ao.minValue = 0;
    ao.maxValue = 1;
    auto a = uploadTexture2D(wild, ao);
    ASSERT_TRUE(a.ok());
    float r[3] = {};
    glGetTextureImage(a->id(), 0, GL_RED, GL_FLOAT, sizeof r, r);
    EXPECT_EQ(r[0], 0.0f);
    EXPECT_EQ(r[1], 0.5f);
    EXPECT_EQ(r[2], 1.0f);
}

TEST(Textures, EmptyImageIsAnError) {
    ASSERT_TRUE(context());
    auto t = uploadTexture2D(Image{}, {});
    ASSERT_FALSE(t.ok());
    EXPECT_NE(t.error().message.find("empty"), std::string::npos);
}

}  // namespace
}  // namespace subdisp
