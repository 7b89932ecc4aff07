// Reference images of the bundled default scene (models/default_scene.json),
// displaced and POM, 128 x 72 with 4x MSAA. The geometry is pinned to a
// uniform tessellation (rate 8) so that changes to the adaptive LOD do not
// move the pictures; what is tested is the renderer: materials, maps,
// environment, lights, parallax.
//
// Tolerance (8-bit sRGB, per channel): mean |difference| <= 1/255 and at
// most 0.5% of the values differ by more than 8/255. Drivers differ in
// rasterisation and filtering details; a change in shading moves far more.
//
// Regenerate after an intended change:
//   SUBDISP_UPDATE_REFERENCE=1 build/tests/render_test_reference
// which writes tests/data/render/default_{displaced,pom}.png (and, in any
// run, the current pictures next to the test binary as *_actual.png).
#include "render_test_support.h"

#include <cstdlib>
#include <filesystem>

#include "core/pipeline.h"
#include "core/scene.h"
#include "render/render_target.h"

namespace subdisp {
namespace {

using test::context;
using test::renderer;

struct Case {
    const char* name;
    RenderMode mode;
};

// The default scene rendered in `mode` at 128 x 72 (4x MSAA), as displayed,
// and its coverage fraction.
void renderDefault(RenderMode mode, Image& shown, double& coveredFraction) {
    ASSERT_TRUE(context());
    auto ps = test::defaultScene(128, 72);
    ASSERT_TRUE(ps.ok()) << ps.error().message;
    auto cam = sceneCamera(ps.value());
    ASSERT_TRUE(cam.ok()) << cam.error().message;
    auto assets = SceneAssets::load(ps.value());
    ASSERT_TRUE(assets.ok()) << assets.error().message;
    const Subdivision& sd = *ps->subdivision;
    Displacement disp = mode == RenderMode::Displaced ? ps->displacement() : Displacement{};
    TessMesh tm = tessellate(sd, uniformRates(sd, 8), disp);
    auto mesh = GpuMesh::upload(tm);
    ASSERT_TRUE(mesh.ok());
    DrawInputs in;
    in.mesh = &mesh.value();
    in.material = &assets->material;
    in.environment = &assets->environment;
    in.height = assets->height ? &*assets->height : nullptr;
    in.camera = cam.value();
    in.lights = Lights::fromScene(ps->scene.light);
    RenderSettings s;
    s.mode = mode;
    OffscreenOptions o;
    o.width = 128;
    o.height = 72;
    o.samples = 4;
    o.coverage = true;
    auto r = renderOffscreen(renderer(), in, s, o);
    ASSERT_TRUE(r.ok()) << r.error().message;
    shown = toDisplay(r->color, true);
    double covered = 0;
    for (float v : r->coverage.texels) covered += v;
    coveredFraction = covered / (128.0 * 72.0);
}

void checkReference(const Case& c) {
    Image shown;
    double covered = 0;
    renderDefault(c.mode, shown, covered);
    if (shown.empty()) return;  // renderDefault failed an assertion

    std::string ref = std::string(SUBDISP_TEST_DATA) + "/render/default_" + c.name + ".png";
    std::string actual = std::string(SUBDISP_BINARY_DIR) + "/tests/default_" + c.name + "_actual.png";
    std::filesystem::create_directories(std::filesystem::path(actual).parent_path());
    EXPECT_TRUE(saveImage(shown, actual).ok());
    if (const char* u = std::getenv("SUBDISP_UPDATE_REFERENCE"); u && *u && std::string(u) != "0") {
        ASSERT_TRUE(saveImage(shown, ref).ok());
        GTEST_SKIP() << "wrote " << ref;
    }
    auto want = loadImage(ref);
    ASSERT_TRUE(want.ok()) << want.error().message << " (regenerate: SUBDISP_UPDATE_REFERENCE=1)";
    ASSERT_EQ(want->width, shown.width);
    ASSERT_EQ(want->height, shown.height);
    ASSERT_GE(want->channels, 3);
    Image w3 = want.value();
    if (w3.channels != 3) w3 = toDisplay(w3, false);
    test::Diff d = test::diff(shown, w3, 8.0 / 255);
    double fraction = static_cast<double>(d.over) / (3.0 * shown.width * shown.height);
    EXPECT_LE(d.meanAbs, 1.0 / 255) << c.name << ": mean difference " << d.meanAbs * 255 << "/255 (see " << actual << ")";
    EXPECT_LE(fraction, 0.005) << c.name << ": " << fraction * 100 << "% of values off by > 8/255 (see " << actual
                               << ")";
    // Not trivially passing: the torus covers a good part of the picture.
    EXPECT_GT(covered, 0.2);
}

TEST(Reference, DefaultSceneDisplaced) { checkReference({"displaced", RenderMode::Displaced}); }
TEST(Reference, DefaultScenePom) { checkReference({"pom", RenderMode::Parallax}); }

// The displaced and POM renders (made here, not the stored references)
// describe the same surface: on average they agree to a few 8-bit steps, yet
// they are not the same picture (the silhouette and fine detail differ).
TEST(Reference, DisplacedAndPomAgree) {
    Image a, b;
    double ca = 0, cb = 0;
    renderDefault(RenderMode::Displaced, a, ca);
    renderDefault(RenderMode::Parallax, b, cb);
    ASSERT_FALSE(a.empty() || b.empty());
    test::Diff d = test::diff(a, b, 16.0 / 255);
    EXPECT_LT(d.meanAbs, 12.0 / 255);
    EXPECT_GT(d.meanAbs, 0.5 / 255);
    EXPECT_GT(d.over, 0);     // some values differ by more than 16/255: the silhouette
    EXPECT_NE(ca, cb);        // POM cannot move the silhouette: the coverage differs
}

}  // namespace
}  // namespace subdisp
