// The viewer's LOD worker (src/apps/subdisp-view/lod_worker.h): its results
// equal the library computed directly, the newest request wins, scene loads
// are never lost and their failures come back as messages, and the
// "displaced rates" base mesh is the incremental Tessellator's output,
// bit-identical to a fresh tessellation.
#include <gtest/gtest.h>

#include <cstring>

#include "core/pipeline.h"
#include "lod_worker.h"

namespace subdisp::view {
namespace {

Scene torusScene() {
    Scene s;
    s.mesh = SUBDISP_MODELS "/opensubdiv/catmark_torus.obj";
    s.height.map = SUBDISP_MODELS "/textures/rocks011/Rocks011_1K-JPG_Displacement.jpg";
    s.height.scale = 0.05;
    s.height.midlevel = 0.5;
    s.uvScale = {2.5, 2.5};
    s.width = 160;
    s.height_px = 90;
    return s;
}

struct Fixture {
    std::shared_ptr<const PreparedScene> ps;
    Camera cam;
    Fixture() {
        auto p = prepareScene(torusScene());
        EXPECT_TRUE(p.ok()) << (p.ok() ? "" : p.error().message);
        ps = std::make_shared<const PreparedScene>(std::move(p.value()));
        cam = sceneCamera(*ps).value();
    }
    LodRequest request(double tolerance = 3.0) const {
        LodRequest r;
        r.camera = cam;
        r.lod.tolerancePx = tolerance;
        r.lod.maxRate = 16;
        r.heightScale = ps->scene.height.scale;
        r.midlevel = ps->scene.height.midlevel;
        r.undisplaced = true;
        return r;
    }
};

std::unique_ptr<LodResult> runOne(LodWorker& w, LodRequest r) {
    uint64_t id = w.submit(std::move(r));
    EXPECT_TRUE(w.waitIdle(600000));
    auto res = w.take();
    EXPECT_TRUE(res);
    if (res) {
        EXPECT_EQ(res->id, id);
    }
    return res;
}

TEST(LodWorker, ResultsEqualTheDirectComputation) {
    Fixture f;
    LodWorker w(f.ps);
    auto res = runOne(w, f.request());
    ASSERT_TRUE(res && res->ok() && res->errors.empty());
    ASSERT_TRUE(res->displaced && res->undisplaced);
    LodOptions lo = f.request().lod;
    auto direct = tessellateScene(*f.ps, f.cam, lo, true);
    auto base = tessellateScene(*f.ps, f.cam, lo, false);
    ASSERT_TRUE(direct.ok() && base.ok());
    EXPECT_EQ(res->displaced->rates.edge, direct->result.rates.edge);
    EXPECT_EQ(res->displaced->mesh.P, direct->result.mesh.P);
    EXPECT_EQ(res->displaced->mesh.indices, direct->result.mesh.indices);
    EXPECT_EQ(res->displaced->error.maxPx, direct->result.error.maxPx);
    EXPECT_EQ(res->undisplaced->mesh.P, base->result.mesh.P);
    EXPECT_EQ(res->patches, direct->patches->numFaces());
    // Per-triangle values: one per triangle, from the per-patch data.
    const SurfaceBuild& b = *res->displaced;
    ASSERT_EQ(b.rateTri.size(), b.mesh.numTriangles());
    ASSERT_EQ(b.errorTri.size(), b.mesh.numTriangles());
    ASSERT_EQ(b.culledTri.size(), b.mesh.numTriangles());
    for (size_t f2 = 0; f2 + 1 < b.mesh.faceTriStart.size(); ++f2)
        for (uint32_t t = b.mesh.faceTriStart[f2]; t < b.mesh.faceTriStart[f2 + 1]; ++t) {
            ASSERT_EQ(b.errorTri[t], b.faceErrorPx[f2]);
            ASSERT_EQ(b.culledTri[t], static_cast<float>(b.faceCulled[f2]));
        }
    EXPECT_GT(b.edgeLines.numSegments(), 0u);
    // The renderer's vertices come packed from the worker (the GL thread
    // only copies them): what packVertices gives for the mesh, bit for bit.
    for (const SurfaceBuild* sb : {&*res->displaced, &*res->undisplaced}) {
        PackedVertices want = packVertices(sb->mesh, 1);
        ASSERT_EQ(sb->packed.vertices.size(), sb->mesh.numVertices());
        EXPECT_EQ(sb->packed.origin, want.origin);
        EXPECT_EQ(0, std::memcmp(sb->packed.vertices.data(), want.vertices.data(),
                                 want.vertices.size() * sizeof(GpuVertex)));
    }
    EXPECT_FALSE(w.busy());
    EXPECT_FALSE(w.take()) << "a result is taken once";
}

TEST(LodWorker, TheNewestRequestWins) {
    Fixture f;
    LodWorker w(f.ps);
    uint64_t last = 0;
    for (double tol : {8.0, 6.0, 5.0, 4.0, 3.5}) last = w.submit(f.request(tol));
    ASSERT_TRUE(w.waitIdle(600000));
    EXPECT_EQ(w.lastFinished(), last);
    auto res = w.take();
    ASSERT_TRUE(res);
    EXPECT_EQ(res->id, last);
    EXPECT_EQ(res->request.lod.tolerancePx, 3.5);
}

TEST(LodWorker, LoadFailureIsAMessageAndTheSceneStays) {
    Fixture f;
    LodWorker w(f.ps);
    LodRequest r = f.request();
    Scene bad = f.ps->scene;
    bad.mesh = SUBDISP_TEST_DATA "/bad/nan_coordinate.obj";
    r.load = bad;
    auto res = runOne(w, r);
    ASSERT_TRUE(res);
    ASSERT_EQ(res->errors.size(), 1u);
    EXPECT_NE(res->errors[0].find("nan_coordinate.obj"), std::string::npos) << res->errors[0];
    EXPECT_FALSE(res->sceneChanged);
    EXPECT_EQ(res->scene, f.ps);
    EXPECT_FALSE(res->displaced);
    auto next = runOne(w, f.request());  // still working, on the old scene
    ASSERT_TRUE(next && next->ok() && next->errors.empty());
    EXPECT_EQ(next->scene, f.ps);
    EXPECT_TRUE(next->displaced);
}

TEST(LodWorker, AReplacedResultPassesItsErrorsOn) {
    Fixture f;
    LodWorker w(f.ps);
    LodRequest r = f.request();
    Scene bad = f.ps->scene;
    bad.mesh = "/nonexistent/mesh.obj";
    r.load = bad;
    w.submit(r);
    ASSERT_TRUE(w.waitIdle(600000));  // finished, not taken
    w.submit(f.request(5.0));
    ASSERT_TRUE(w.waitIdle(600000));
    auto res = w.take();
    ASSERT_TRUE(res && res->ok());
    ASSERT_EQ(res->errors.size(), 1u);
    EXPECT_NE(res->errors[0].find("/nonexistent/mesh.obj"), std::string::npos) << res->errors[0];
}

TEST(LodWorker, APendingLoadIsNotLostToALaterRequest) {
    Fixture f;
    LodWorker w(f.ps);
    LodRequest r = f.request();
    Scene cube = f.ps->scene;
    cube.mesh = SUBDISP_MODELS "/opensubdiv/catmark_cube.obj";
    cube.height.map.clear();
    r.load = cube;
    w.submit(r);
    w.submit(f.request(5.0));  // may replace the pending load request: the load must survive
    ASSERT_TRUE(w.waitIdle(600000));
    auto res = w.take();
    ASSERT_TRUE(res && res->ok() && res->errors.empty());
    EXPECT_EQ(res->scene->scene.mesh, cube.mesh);
    EXPECT_EQ(res->request.lod.tolerancePx, 5.0);
    // Without displacement there is one surface, serving every mode.
    EXPECT_TRUE(res->displaced);
    EXPECT_FALSE(res->undisplaced);
    EXPECT_FALSE(res->displaced->displaced);
}

TEST(LodWorker, DisplacedRatesBaseMeshIsIncrementalAndExact) {
    Fixture f;
    LodWorker w(f.ps);
    LodRequest r = f.request();
    r.baseRates = BaseRates::SameAsDisplaced;
    auto a = runOne(w, r);
    ASSERT_TRUE(a && a->displaced && a->undisplaced);
    EXPECT_TRUE(a->undisplaced->incremental);
    EXPECT_EQ(a->undisplaced->rates.edge, a->displaced->rates.edge);
    EXPECT_EQ(a->undisplaced->mesh.indices, a->displaced->mesh.indices);  // same triangles
    // A camera step: only what changed is evaluated, and the mesh is what a
    // fresh tessellation at those rates gives.
    r.camera.eye = r.camera.eye + glm::dvec3(0.05, 0.02, 0);
    auto b = runOne(w, r);
    ASSERT_TRUE(b && b->undisplaced);
    int level = autoPatchLevel(*f.ps->subdivision);
    const Subdivision* sd = f.ps->patches(level).value();  // the worker is idle: safe here
    TessMesh fresh = tessellate(*sd, b->displaced->rates, Displacement{});
    EXPECT_EQ(b->undisplaced->mesh.P, fresh.P);
    EXPECT_EQ(b->undisplaced->mesh.indices, fresh.indices);
    EXPECT_LT(b->undisplaced->pointsEvaluated, static_cast<int64_t>(fresh.numVertices()));
}

}  // namespace
}  // namespace subdisp::view
