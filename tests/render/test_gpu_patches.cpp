// The hardware-tessellation backend (render/gpu_patches.h) on llvmpipe:
// OpenSubdiv's GLSL patches with screen-space factors, displaced in the
// evaluation shader, against the CPU path's adaptive tessellation of the
// same displaced surface, drawn by the same fragment shader.
#include "render_test_support.h"
#include "../test_support.h"

#include <algorithm>
#include <cmath>

#include <glm/trigonometric.hpp>

#include "core/pipeline.h"
#include "core/scene.h"
#include "core/silhouette.h"
#include "render/offscreen.h"
#include "render/render_target.h"

namespace subdisp {
namespace {

using test::context;
using test::renderer;

// The default scene at 320 x 180, prepared once.
struct Fixture {
    PreparedScene ps;
    SceneAssets assets;
    Camera camera;
    const Subdivision* cage = nullptr;  // the patch-level cage (2048 faces)
};

Fixture& fixture() {
    static std::unique_ptr<Fixture> f;
    if (!f) {
        context();
        auto ps = test::defaultScene(320, 180);
        EXPECT_TRUE(ps.ok()) << ps.error().message;
        auto assets = SceneAssets::load(ps.value());
        EXPECT_TRUE(assets.ok()) << assets.error().message;
        auto cam = sceneCamera(ps.value());
        EXPECT_TRUE(cam.ok()) << cam.error().message;
        f = std::make_unique<Fixture>(Fixture{std::move(ps.value()), std::move(assets.value()), cam.value()});
        auto cage = f->ps.patches(autoPatchLevel(*f->ps.subdivision));
        EXPECT_TRUE(cage.ok()) << cage.error().message;
        f->cage = cage.value();
    }
    return *f;
}

struct Drawn {
    Mask mask;
    Image display;
    Image color;  // linear (debug views: the data itself)
    int64_t primitives = -1;
};

// height: the fixture's map unless given.
Drawn draw(const GpuMesh* mesh, const GpuPatches* patches, RenderMode mode, const Camera& cam, float edgePx = 2.0f,
           DebugView dbg = DebugView::None, const HeightTexture* height = nullptr) {
    Fixture& f = fixture();
    DrawInputs in;
    in.mesh = mesh;
    in.patches = patches;
    in.material = &f.assets.material;
    in.height = height ? height : f.assets.height ? &*f.assets.height : nullptr;
    in.camera = cam;
    in.lights = Lights::fromScene(f.ps.scene.light);
    RenderSettings s;
    s.mode = mode;
    s.debug = dbg;
    s.tessEdgePx = edgePx;
    s.countPrimitives = patches != nullptr;
    OffscreenOptions o;
    o.width = cam.width;
    o.height = cam.height;
    o.samples = 1;
    o.coverage = true;
    auto r = renderOffscreen(renderer(), in, s, o);
    EXPECT_TRUE(r.ok()) << r.error().message;
    Drawn d;
    if (!r.ok()) return d;
    d.mask = maskFromCoverage(r->coverage);
    d.display = toDisplay(r->color, true);
    d.color = r->color;
    d.primitives = renderer().lastPrimitives();
    return d;
}

GpuPatches makePatches(const Subdivision& sd) {
    auto g = GpuPatches::create(sd);
    EXPECT_TRUE(g.ok()) << g.error().message;
    return g.ok() ? std::move(g.value()) : GpuPatches{};
}

TEST(GpuPatches, EveryFaceOfARegularCageIsOnePatchWithUVPatches) {
    ASSERT_TRUE(context());
    Fixture& f = fixture();
    GpuPatches g = makePatches(*f.cage);
    // A torus cage is all regular quads: one B-spline patch per face, no
    // isolation, and one 16-point UV patch per patch (smooth UVs).
    EXPECT_EQ(g.numPatches(), f.cage->numFaces());
    EXPECT_TRUE(g.hasUVs());
    EXPECT_EQ(g.fvarStride(), 16);
    EXPECT_EQ(g.numPoints(), f.cage->numVertices());
}

TEST(GpuPatches, DisplacedSilhouetteMatchesTheCpuPath) {
    ASSERT_TRUE(context());
    Fixture& f = fixture();
    GpuPatches g = makePatches(*f.cage);
    LodOptions lo;
    lo.tolerancePx = 0.5;
    auto disp = tessellateScene(f.ps, f.camera, lo, true);
    ASSERT_TRUE(disp.ok()) << disp.error().message;
    auto base = tessellateScene(f.ps, f.camera, lo, false);
    ASSERT_TRUE(base.ok()) << base.error().message;
    auto dm = GpuMesh::upload(disp->result.mesh);
    auto bm = GpuMesh::upload(base->result.mesh);
    ASSERT_TRUE(dm.ok() && bm.ok());

    Drawn cpuDisp = draw(&dm.value(), nullptr, RenderMode::Displaced, f.camera);
    Drawn cpuBase = draw(&bm.value(), nullptr, RenderMode::Flat, f.camera);
    Drawn gpuDisp = draw(nullptr, &g, RenderMode::Displaced, f.camera, 1.0f);
    Drawn gpuBase = draw(nullptr, &g, RenderMode::Flat, f.camera, 1.0f);
    ASSERT_GT(gpuDisp.primitives, 0);

    // The undisplaced limit surfaces: the same outline to within edge pixels.
    SilhouetteMetrics limit = compareSilhouettes(gpuBase.mask, cpuBase.mask);
    EXPECT_GT(limit.iou, 0.995);
    EXPECT_LE(limit.hausdorffMaxPx, 1.5);
    // Displaced: the GPU's outline follows the CPU's displaced one far more
    // closely than the undisplaced outline does (the rocks' bumps are there).
    SilhouetteMetrics gpuVsCpu = compareSilhouettes(gpuDisp.mask, cpuDisp.mask);
    SilhouetteMetrics baseVsCpu = compareSilhouettes(cpuBase.mask, cpuDisp.mask);
    EXPECT_GT(gpuVsCpu.iou, 0.99);
    EXPECT_LT(gpuVsCpu.symmetricDifference * 3, baseVsCpu.symmetricDifference)
        << "gpu " << gpuVsCpu.symmetricDifference << " px vs undisplaced " << baseVsCpu.symmetricDifference << " px";
    EXPECT_LE(gpuVsCpu.hausdorff95Px, 1.5);
    // The same fragment shader on the same surface: the shading agrees too.
    SilhouetteMetrics shade = compareSilhouettes(gpuDisp.mask, cpuDisp.mask, &gpuDisp.display, &cpuDisp.display);
    EXPECT_GT(shade.psnrDb, 24.0);
}

// Many patches with high factors in one frame (llvmpipe mixed up the
// patches of a single big draw; GpuPatches draws them in batches): the
// GPU's UVs, shown by the uv debug view, are the CPU path's everywhere.
TEST(GpuPatches, UVsMatchTheCpuPathAtHighFactors) {
    ASSERT_TRUE(context());
    Fixture& f = fixture();
    GpuPatches g = makePatches(*f.cage);
    Camera cam = f.camera;
    cam.width = 640;
    cam.height = 360;
    LodOptions lo;
    lo.tolerancePx = 0.5;
    auto base = tessellateScene(f.ps, cam, lo, false);
    ASSERT_TRUE(base.ok()) << base.error().message;
    auto bm = GpuMesh::upload(base->result.mesh);
    ASSERT_TRUE(bm.ok());
    Drawn cpu = draw(&bm.value(), nullptr, RenderMode::Flat, cam, 1.0f, DebugView::UV);
    Drawn gpu = draw(nullptr, &g, RenderMode::Flat, cam, 1.0f, DebugView::UV);
    ASSERT_GT(gpu.primitives, 200000);
    int64_t both = 0, off = 0;
    for (size_t i = 0; i < cpu.mask.v.size(); ++i) {
        if (!cpu.mask.v[i] || !gpu.mask.v[i]) continue;
        ++both;
        float worst = 0;
        for (int c = 0; c < 2; ++c) {  // fract(s), fract(t): compare on the circle
            float d = std::abs(cpu.color.texels[4 * i + c] - gpu.color.texels[4 * i + c]);
            worst = std::max(worst, std::min(d, 1.0f - d));
        }
        if (worst > 0.02f) ++off;
    }
    ASSERT_GT(both, 50000);
    EXPECT_LT(off * 100, both) << off << " of " << both << " pixels with UVs more than 0.02 apart";
}

TEST(GpuPatches, ScreenSpaceFactorsFollowTheEdgeLength) {
    ASSERT_TRUE(context());
    Fixture& f = fixture();
    GpuPatches g = makePatches(*f.cage);
    const int64_t coarse = draw(nullptr, &g, RenderMode::Flat, f.camera, 2.0f).primitives;
    const int64_t fine = draw(nullptr, &g, RenderMode::Flat, f.camera, 0.5f).primitives;
    // Edges 4x shorter: about 16x the triangles (integer factors of at
    // least 1 per edge make it less than 16x at the coarse end).
    ASSERT_GT(coarse, 0);
    EXPECT_GT(fine, 6 * coarse) << coarse << " -> " << fine;
    EXPECT_LT(fine, 17 * coarse) << coarse << " -> " << fine;
    // Factors are capped at gl_MaxTessGenLevel / 2 per patch edge: on the
    // 32 big faces of the unrefined cage a tiny target gives every patch
    // exactly that many segments squared.
    GLint maxLevel = 0;
    glGetIntegerv(GL_MAX_TESS_GEN_LEVEL, &maxLevel);
    GpuPatches big = makePatches(*f.ps.subdivision);
    const int64_t capped = draw(nullptr, &big, RenderMode::Flat, f.camera, 0.01f).primitives;
    EXPECT_EQ(capped, static_cast<int64_t>(big.numPatches()) * 2 * (maxLevel / 2) * (maxLevel / 2));
}

TEST(GpuPatches, WhatIsOffScreenGeneratesNothing) {
    ASSERT_TRUE(context());
    Fixture& f = fixture();
    GpuPatches g = makePatches(*f.cage);
    const int64_t seen = draw(nullptr, &g, RenderMode::Displaced, f.camera).primitives;
    Camera away = f.camera;
    away.target = away.eye + (away.eye - f.camera.target);  // looking straight away
    const Drawn behind = draw(nullptr, &g, RenderMode::Displaced, away);
    Camera half = f.camera;
    glm::dvec3 right = glm::normalize(glm::cross(f.camera.target - f.camera.eye, f.camera.up));
    half.target = f.camera.target + right * 2.0;  // about half of the torus left of the view
    const Drawn part = draw(nullptr, &g, RenderMode::Displaced, half);
    ASSERT_GT(seen, 0);
    EXPECT_EQ(behind.primitives, 0);
    EXPECT_EQ(behind.mask.count(), 0);
    EXPECT_GT(part.primitives, 0);
    EXPECT_LT(part.primitives, seen * 3 / 4) << part.primitives << " of " << seen;
}

// Irregular cages: extraordinary vertices (B-spline end caps after
// isolation), creases, non-quads, boundaries and holes. The undisplaced
// outline of the GPU's patches against the CPU's limit tessellation.
class GpuPatchesShapes : public ::testing::TestWithParam<const char*> {};

TEST_P(GpuPatchesShapes, LimitOutlineMatchesTheCpuPath) {
    ASSERT_TRUE(context());
    fixture();  // material and lights
    auto sd = test::makeSubdivision(test::loadMesh(std::string(SUBDISP_MODELS "/opensubdiv/") + GetParam()));
    ASSERT_TRUE(sd);
    GpuPatches g = makePatches(*sd);
    ASSERT_GT(g.numPatches(), 0);
    Camera cam = Camera::frame(bounds(sd->mesh()), 40.0, 320, 240);
    TessMesh tm = tessellate(*sd, uniformRates(*sd, 64), Displacement{});
    auto m = GpuMesh::upload(tm);
    ASSERT_TRUE(m.ok());
    Drawn cpu = draw(&m.value(), nullptr, RenderMode::Flat, cam);
    Drawn gpu = draw(nullptr, &g, RenderMode::Flat, cam, 1.0f);
    SilhouetteMetrics sm = compareSilhouettes(gpu.mask, cpu.mask);
    EXPECT_GT(sm.iou, 0.99) << GetParam();
    EXPECT_LE(sm.hausdorff95Px, 1.5) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Cages, GpuPatchesShapes,
                         ::testing::Values("catmark_cube_creases1.obj", "catmark_nonquads.obj", "catmark_hole_test1.obj",
                                           "catmark_edgecorner.obj", "catmark_pole64.obj"),
                         [](const auto& param) {
                             std::string n = param.param;
                             return n.substr(0, n.find('.'));
                         });

// Displaced mode without a height map draws the limit surface (as the CPU
// path does for a scene without one): the very pixels of a height map
// applied with a zero scale (p + 0 n, dS/du = Du + 0), which differ from the
// displaced surface's.
TEST(GpuPatches, DisplacedWithoutAHeightMapIsTheLimitSurface) {
    ASSERT_TRUE(context());
    Fixture& f = fixture();
    ASSERT_TRUE(f.assets.height);
    GpuPatches g = makePatches(*f.cage);
    Camera cam = f.camera;
    cam.width = 320;
    cam.height = 180;
    auto render = [&](const HeightTexture* h) {
        DrawInputs in;
        in.patches = &g;
        in.material = &f.assets.material;
        in.height = h;
        in.camera = cam;
        in.lights = Lights::fromScene(f.ps.scene.light);
        RenderSettings s;  // Displaced
        s.tessEdgePx = 4.0f;
        OffscreenOptions o;
        o.width = cam.width;
        o.height = cam.height;
        o.samples = 1;
        auto r = renderOffscreen(renderer(), in, s, o);
        EXPECT_TRUE(r.ok()) << r.error().message;
        return r.ok() ? r->color : Image{};
    };
    HeightTexture& h = *f.assets.height;
    const float scale = h.scale;
    const Image displaced = render(&h);
    h.scale = 0.0f;
    const Image flat = render(&h);
    h.scale = scale;
    const Image none = render(nullptr);
    ASSERT_FALSE(none.texels.empty());
    ASSERT_EQ(none.texels.size(), flat.texels.size());
    ASSERT_EQ(none.texels.size(), displaced.texels.size());
    size_t sameAsFlat = 0, sameAsDisplaced = 0;
    for (size_t i = 0; i < none.texels.size(); ++i) {
        sameAsFlat += none.texels[i] == flat.texels[i];
        sameAsDisplaced += none.texels[i] == displaced.texels[i];
    }
    EXPECT_EQ(sameAsFlat, none.texels.size());
    EXPECT_LT(sameAsDisplaced, none.texels.size() * 9 / 10);
}

// The displaced normal's curvature term s (h - m) n_u on patches of face
// level > 1 (every patch of the cube cage after isolation: each of its faces
// touches an extraordinary vertex): OpenSubdiv 3.5's OsdEvalPatchBezier
// scales its second derivatives by the level, not its square, so its n_u is
// 1/level of the true one (patch.tese corrects it). A smooth field with a
// large offset against the cage's curvature: the GPU's normals, through the
// normals view, against the CPU path's analytic ones on a dense
// tessellation of the same surface.
TEST(GpuPatches, DisplacedNormalsMatchTheCpuPathOnRefinedPatches) {
    ASSERT_TRUE(context());
    fixture();  // (makes the material and lights that draw() uses)
    auto sd = test::makeSubdivision(test::loadMesh(SUBDISP_MODELS "/opensubdiv/catmark_cube.obj"));
    ASSERT_TRUE(sd);
    GpuPatches g = makePatches(*sd);
    ASSERT_TRUE(g.hasUVs());
    constexpr int kMap = 256;
    std::vector<float> v(kMap * kMap);
    for (int y = 0; y < kMap; ++y)
        for (int x = 0; x < kMap; ++x)
            v[static_cast<size_t>(y) * kMap + x] =
                static_cast<float>(0.5 + 0.5 * std::sin(2 * M_PI * 2 * (x + 0.5) / kMap) * std::cos(2 * M_PI * 1.5 * (y + 0.5) / kMap));
    const HeightMap map = HeightMap::fromValues(kMap, kMap, std::move(v));
    const double scale = 0.3, mid = 0.5;
    auto ht = HeightTexture::create(map, scale, mid);
    ASSERT_TRUE(ht.ok()) << ht.error().message;
    Camera cam = Camera::frame(bounds(sd->mesh()), 40.0, 240, 240);
    TessMesh tm = tessellate(*sd, uniformRates(*sd, 48), Displacement{&map, scale, mid});
    auto cpuMesh = GpuMesh::upload(tm);
    ASSERT_TRUE(cpuMesh.ok());
    const Drawn cpuView = draw(&cpuMesh.value(), nullptr, RenderMode::Displaced, cam, 1.0f, DebugView::Normals, &ht.value());
    const Drawn gpuView = draw(nullptr, &g, RenderMode::Displaced, cam, 1.0f, DebugView::Normals, &ht.value());
    const Image &cpu = cpuView.color, &gpu = gpuView.color;
    ASSERT_FALSE(cpu.empty() || gpu.empty());
    std::vector<double> deg;  // angle between the two normals, per pixel
    for (int y = 1; y + 1 < cam.height; ++y)
        for (int x = 1; x + 1 < cam.width; ++x) {
            bool inside = true;  // away from the outline
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    inside = inside && cpuView.mask.at(x + dx, y + dy) && gpuView.mask.at(x + dx, y + dy);
            if (!inside) continue;
            glm::dvec3 a, b;
            for (int c = 0; c < 3; ++c) a[c] = 2.0 * cpu.at(x, y, c) - 1.0, b[c] = 2.0 * gpu.at(x, y, c) - 1.0;
            deg.push_back(glm::degrees(std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0))));
        }
    ASSERT_GT(deg.size(), 5000u);
    // The median: the UV seams, where each side's patches take their own
    // heights and the CPU path the primary side's, differ by tens of degrees
    // on a few percent of the pixels either way. Measured here: 0.59 degrees
    // with OpenSubdiv's n_u, 0.063 with the correction.
    std::nth_element(deg.begin(), deg.begin() + deg.size() / 2, deg.end());
    const double median = deg[deg.size() / 2];
    EXPECT_LT(median, 0.2) << "median angle between the GPU's and the CPU's displaced normals (degrees)";
    ::testing::Test::RecordProperty("median_deg", std::to_string(median));
}

// The tangent frame's handedness: a cage whose UVs run mirrored (s along
// -u: every frame left-handed, w = -1) shows the same tangents view (t/2 +
// 1/2, halved where w < 0) from the GPU's patches as from the CPU path, and
// that view is the halved one.
TEST(GpuPatches, MirroredUVsGiveLeftHandedFramesAsTheCpuPath) {
    ASSERT_TRUE(context());
    fixture();  // material and lights
    ControlMesh cage = test::loadMesh(SUBDISP_MODELS "/opensubdiv/catmark_cube.obj");
    ASSERT_TRUE(cage.hasUVs());
    for (glm::dvec2& uv : cage.uvs) uv.x = 1.0 - uv.x;
    auto sd = test::makeSubdivision(cage);
    ASSERT_TRUE(sd);
    GpuPatches g = makePatches(*sd);
    Camera cam = Camera::frame(bounds(sd->mesh()), 40.0, 160, 160);
    TessMesh tm = tessellate(*sd, uniformRates(*sd, 32), Displacement{});
    size_t left = 0;
    for (const glm::vec4& t : tm.T) left += t.w < 0;
    ASSERT_EQ(left, tm.T.size()) << "the mirrored cage's frames are all left-handed on the CPU";
    auto m = GpuMesh::upload(tm);
    ASSERT_TRUE(m.ok());
    Drawn cpu = draw(&m.value(), nullptr, RenderMode::Flat, cam, 1.0f, DebugView::Tangents);
    Drawn gpu = draw(nullptr, &g, RenderMode::Flat, cam, 1.0f, DebugView::Tangents);
    int64_t both = 0, close = 0;
    double brightest = 0;
    for (size_t i = 0; i < cpu.mask.v.size(); ++i) {
        if (!cpu.mask.v[i] || !gpu.mask.v[i]) continue;
        ++both;
        float worst = 0;
        for (int c = 0; c < 3; ++c) {
            worst = std::max(worst, std::abs(cpu.color.texels[4 * i + c] - gpu.color.texels[4 * i + c]));
            brightest = std::max(brightest, static_cast<double>(gpu.color.texels[4 * i + c]));
        }
        close += worst < 0.05f;
    }
    ASSERT_GT(both, 3000);
    EXPECT_GT(close * 100, both * 95) << close << " of " << both << " pixels within 0.05";
    EXPECT_LE(brightest, 0.5 + 1e-6) << "every frame is left-handed: the view is halved everywhere";
}

TEST(GpuPatches, ErrorsAreMessagesNotCrashes) {
    ASSERT_TRUE(context());
    Fixture& f = fixture();
    GpuPatchesOptions bad;
    bad.isolation = 0;
    auto g = GpuPatches::create(*f.cage, bad);
    ASSERT_FALSE(g.ok());
    EXPECT_NE(g.error().message.find("isolation"), std::string::npos) << g.error().message;
    GpuPatches ok = makePatches(*f.cage);
    DrawInputs in;
    in.patches = &ok;
    in.camera = f.camera;
    RenderSettings s;
    OffscreenOptions o;
    o.width = 32;
    o.height = 18;
    in.height = f.assets.height ? &*f.assets.height : nullptr;
    s.tessEdgePx = 0.0f;
    auto r2 = renderOffscreen(renderer(), in, s, o);
    ASSERT_FALSE(r2.ok());
    EXPECT_NE(r2.error().message.find("edge length"), std::string::npos) << r2.error().message;
}

}  // namespace
}  // namespace subdisp
