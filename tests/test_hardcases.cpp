// The hard-case suite (issue 8), through the library: every case of
// build/hardcases/manifest.json (tests/hardcases/generate.py) either goes
// through -- every output finite, normals and tangents unit, closed inputs
// watertight with and without displacement, no face silently dropped, the
// boundary exactly where the control mesh predicts it -- or is rejected with
// one line naming the file and the problem. The CLI side of the same cases is
// tests/cli/hardcases.cmake; docs/hard_cases.md is checked against what these
// tests see (HardDocs.TableIsCurrent).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include <opensubdiv/bfr/tessellation.h>

#include "core/accuracy.h"
#include "core/camera.h"
#include "core/lod.h"
#include "core/pipeline.h"
#include "hardcases/hard_support.h"
#include "test_support.h"

using namespace subdisp;
using namespace subdisp::hard;

namespace {

bool matches(const std::string& s, const std::string& re) { return std::regex_search(s, std::regex(re)); }

Displacement heightOf(const json& c) {
    Displacement d;
    if (!c.contains("height")) return d;
    d.map = &bumps();
    d.scale = c["height"]["scale"].get<double>();
    d.midlevel = c["height"]["midlevel"].get<double>();
    return d;
}

Scene sceneOf(const json& c, bool withHeight) {
    Scene s;
    s.mesh = path(c["file"].get<std::string>());
    s.scheme = c.value("scheme", "catmark");
    if (withHeight && c.contains("height")) {
        s.height.map = path(c["height"]["map"].get<std::string>());
        s.height.scale = c["height"]["scale"].get<double>();
        s.height.midlevel = c["height"]["midlevel"].get<double>();
    }
    s.width = 320;
    s.height_px = 240;
    return s;
}

// Checks one tessellation of `sd` against the predictions; `what` names it.
void checkTessellation(const Subdivision& sd, const TessRates& rates, const TessMesh& tm, const TessStats* st,
                       const std::string& what) {
    SCOPED_TRACE(what);
    EXPECT_TRUE(frameIsSound(tm));
    const int64_t expectOpen = expectedBoundaryEdges(sd, rates);
    int64_t overShared = 0;
    EXPECT_EQ(countBoundaryEdges(tm, &overShared), expectOpen);
    // No edge of more than two triangles where the cage has none.
    if (sd.summary().nonManifoldEdges == 0) {
        EXPECT_EQ(overShared, 0);
    }
    // The same, welding by the bits of the positions: a crack of one ulp
    // shows. Only where distinct control vertices do not coincide (else
    // welding merges what the topology keeps apart).
    if (!hasCoincidentVertices(sd.mesh())) {
        EXPECT_EQ(boundaryEdgesByPosition(tm), expectOpen);
    }
    // No face silently dropped: every face with a limit surface emits
    // triangles (none is dropped here), every face without one emits none.
    int limitFaces = 0;
    for (int f = 0; f < sd.numFaces(); ++f) {
        uint32_t tris = tm.faceTriStart[f + 1] - tm.faceTriStart[f];
        if (sd.faceHasLimit(f)) {
            ++limitFaces;
            EXPECT_GT(tris, 0u) << "face " << f;
        } else {
            EXPECT_EQ(tris, 0u) << "face " << f;
        }
    }
    if (st) {
        EXPECT_EQ(st->facesTessellated, limitFaces);
        EXPECT_EQ(st->facesTessellated + st->facesWithoutLimit + st->facesDropped, sd.numFaces());
    }
}

class HardMesh : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST(HardSuite, ManifestIsThere) {
    // The generator runs at configure time; without it every suite is empty.
    ASSERT_TRUE(manifest().contains("meshes")) << dir() << "/manifest.json missing: re-run cmake";
    EXPECT_GE(names("meshes").size(), 80u);
    EXPECT_GE(names("textures").size(), 12u);
    EXPECT_GE(names("views").size(), 10u);
}

TEST_P(HardMesh, ReadSubdivideTessellateUniform) {
    const json& c = entry("meshes", GetParam());
    MeshReadOptions o;
    o.scheme = schemeOf(c);
    auto r = readMesh(path(c["file"].get<std::string>()), o);
    // Rejected by the reader, or (stage "subdivision") read whole and then
    // refused by Subdivision::create().
    const bool rejectedLater = c.value("stage", "") == "subdivision";
    if (c["expect"] == "error" && !rejectedLater) {
        ASSERT_FALSE(r.ok()) << "must be rejected";
        const std::string& msg = r.error().message;
        EXPECT_TRUE(matches(msg, c["error"].get<std::string>())) << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
        return;
    }
    ASSERT_TRUE(r.ok()) << r.error().message;
    const ControlMesh& m = r->mesh;
    ASSERT_EQ(m.numFaces(), c["faces"].get<int>()) << "the reader dropped or invented faces";
    std::vector<std::string> warnings;
    auto sdr = Subdivision::create(m, &warnings);
    if (c["expect"] == "error") {
        ASSERT_FALSE(sdr.ok()) << "must be rejected";
        const std::string& msg = sdr.error().message;
        EXPECT_TRUE(matches(msg, c["error"].get<std::string>())) << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
        return;
    }
    ASSERT_TRUE(sdr.ok()) << sdr.error().message;
    const Subdivision& sd = *sdr.value();
    for (const std::string& w : warnings) EXPECT_EQ(w.find('\n'), std::string::npos) << w;
    EXPECT_EQ(sd.numFaces(), c["faces"].get<int>());
    const int noLimit = c["faces"].get<int>() - c["limit_faces"].get<int>();
    EXPECT_EQ(sd.summary().facesWithoutLimit, noLimit);
    // Holes as the file tags them (not Far's, which include the faces that
    // boundary interpolation "none" leaves without a limit), and a warning
    // for every face without a limit that is not a hole.
    EXPECT_EQ(sd.summary().holes, c["holes"].get<int>());
    if (noLimit > sd.summary().holes) {
        bool warned = false;
        for (const std::string& w : warnings) warned |= w.find("have no limit surface") != std::string::npos;
        EXPECT_TRUE(warned);
    }
    const int openEdges = c["open_edges"].get<int>();
    for (int rate : {1, 2, 5}) {
        TessRates rates = uniformRates(sd, rate);
        // The generator's prediction from the raw face list, and Far's (at
        // rate 1 edges that join the same vertex pair pool their segment).
        if (rate >= 2) {
            EXPECT_EQ(expectedBoundaryEdges(sd, rates),
                      static_cast<int64_t>(rate) * openEdges);
        }
        for (bool displaced : {false, true}) {
            Displacement d = displaced ? heightOf(c) : Displacement{};
            if (displaced && !d.active()) continue;
            TessStats st;
            TessMesh tm = tessellate(sd, rates, d, {}, &st);
            checkTessellation(sd, rates, tm, &st, "rate " + std::to_string(rate) + (displaced ? " displaced" : ""));
            // Exact triangle counts where the pattern is simple: quads 2r^2,
            // Loop triangles r^2.
            for (int f = 0; f < sd.numFaces(); ++f) {
                if (!sd.faceHasLimit(f)) continue;
                auto type = sd.factory().GetFaceParameterization(f).GetType();
                uint32_t tris = tm.faceTriStart[f + 1] - tm.faceTriStart[f];
                if (type == Bfr::Parameterization::QUAD) {
                    EXPECT_EQ(tris, 2u * rate * rate) << "face " << f;
                } else if (type == Bfr::Parameterization::TRI) {
                    EXPECT_EQ(tris, 1u * rate * rate) << "face " << f;
                }
            }
        }
    }
}

TEST_P(HardMesh, AdaptiveThroughThePipeline) {
    const json& c = entry("meshes", GetParam());
    if (c["expect"] == "error") {
        // Rejected by the reader: the pipeline passes the same one line on.
        auto ps = prepareScene(sceneOf(c, true));
        ASSERT_FALSE(ps.ok());
        EXPECT_TRUE(matches(ps.error().message, c["error"].get<std::string>())) << ps.error().message;
        return;
    }
    for (bool withHeight : {false, true}) {
        SCOPED_TRACE(withHeight ? "with height" : "without height");
        Scene s = sceneOf(c, withHeight);
        auto ps = prepareScene(s);
        if (withHeight && c.contains("height_error")) {
            ASSERT_FALSE(ps.ok());
            EXPECT_TRUE(matches(ps.error().message, c["height_error"].get<std::string>())) << ps.error().message;
            continue;
        }
        if (withHeight && !c.contains("height")) continue;
        ASSERT_TRUE(ps.ok()) << ps.error().message;
        auto cam = sceneCamera(ps.value());
        ASSERT_TRUE(cam.ok()) << cam.error().message;
        const int level = autoPatchLevel(*ps->subdivision);
        auto patches = ps->patches(level);
        ASSERT_TRUE(patches.ok()) << patches.error().message;
        const Subdivision& sd = *patches.value();
        LodOptions lo;
        lo.tolerancePx = 1.0;
        lo.maxRate = 16;
        AdaptiveResult res = tessellateAdaptive(sd, ps->displacement(), cam.value(), lo);
        checkTessellation(sd, res.rates, res.mesh, nullptr, "adaptive");
        EXPECT_EQ(res.lod.facesVisible + res.lod.facesCulledFrustum + res.lod.facesCulledBackfacing, limitFaces(sd));
        EXPECT_TRUE(std::isfinite(res.error.maxPx) && std::isfinite(res.error.meanPx) && std::isfinite(res.error.p99Px))
            << res.error.maxPx;
        for (int e : res.rates.edge) ASSERT_TRUE(e >= 1 && e <= lo.maxRate) << e;
    }
}

INSTANTIATE_TEST_SUITE_P(Cases, HardMesh, ::testing::ValuesIn(names("meshes")), [](const auto& p) {
    std::string s = p.param;
    for (char& ch : s)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    return s;
});

// ---- precision --------------------------------------------------------------

namespace {
struct Tess {
    std::unique_ptr<Subdivision> sd;
    TessMesh tm;
};
Tess uniformOf(const std::string& name, int rate, bool displaced) {
    const json& c = entry("meshes", name);
    Tess t;
    auto sd = Subdivision::create(loadCase(c));
    EXPECT_TRUE(sd.ok());
    if (!sd.ok()) return t;
    t.sd = std::move(sd.value());
    t.tm = tessellate(*t.sd, uniformRates(*t.sd, rate), displaced ? heightOf(c) : Displacement{});
    return t;
}
}  // namespace

// Scaling or moving the model changes nothing but the coordinates: the
// tessellation of pole5 at 1e-6, 1e6, and 1e6 away from the origin, mapped
// back, matches the original to the stated fractions of the model size.
TEST(HardPrecision, ScaleAndOffsetInvariance) {
    Tess ref = uniformOf("pole5", 4, true);
    // Tolerances: pure scaling is exact to a few ulps of the model size;
    // with an offset the coordinates carry 1e6 and the error is a few tens of
    // ulps of 1e6 (2.3e-10 each), i.e. 1e-9 of a size-3.5 model and 1e-6 of
    // a size-3.5e-3 one. Normals are floats.
    struct C { const char* name; double scale; glm::dvec3 offset; double posTol, normalTol; };
    for (C c : {C{"scale_1e-6", 1e-6, {0, 0, 0}, 1e-14, 1e-6}, C{"scale_1e6", 1e6, {0, 0, 0}, 1e-14, 1e-6},
                C{"offset_1e6", 1.0, {1e6, 1e6, 1e6}, 4e-9, 1e-6},
                C{"offset_1e6_scale_1e-3", 1e-3, {1e6, 0, 0}, 4e-6, 1e-3}}) {
        Tess t = uniformOf(c.name, 4, true);
        ASSERT_EQ(t.tm.numVertices(), ref.tm.numVertices()) << c.name;
        ASSERT_EQ(t.tm.indices, ref.tm.indices) << c.name;
        double worstP = 0, worstN = 0;
        for (size_t i = 0; i < ref.tm.numVertices(); ++i) {
            glm::dvec3 back = (t.tm.P[i] - c.offset) / c.scale;
            worstP = std::max(worstP, glm::length(back - ref.tm.P[i]));
            worstN = std::max(worstN, static_cast<double>(glm::length(t.tm.N[i] - ref.tm.N[i])));
        }
        const double diag = 2 * std::sqrt(3.0);  // pole5 spans [-1, 1]^3
        EXPECT_LE(worstP / diag, c.posTol) << c.name;
        EXPECT_LE(worstN, c.normalTol) << c.name;
        EXPECT_EQ(countBoundaryEdges(t.tm), 0) << c.name;
        EXPECT_TRUE(frameIsSound(t.tm)) << c.name;
        std::printf("%-22s position error %.3g of the size, normal error %.3g\n", c.name, worstP / diag, worstN);
    }
}

// Height scale 0 displaces nothing: the same bits as no height map. A huge
// scale (5000x the model) stays finite and closed.
TEST(HardPrecision, HeightScaleZeroAndHuge) {
    Tess plain = uniformOf("pole5", 4, false);
    Tess zero = uniformOf("height_scale_0", 4, true);
    EXPECT_TRUE(sameBits(plain.tm, zero.tm));
    Tess huge = uniformOf("height_scale_huge", 4, true);
    EXPECT_TRUE(frameIsSound(huge.tm));
    EXPECT_EQ(countBoundaryEdges(huge.tm), 0);
    EXPECT_EQ(boundaryEdgesByPosition(huge.tm), 0);
    double maxOff = 0;
    for (float o : huge.tm.offset) maxOff = std::max(maxOff, std::abs(static_cast<double>(o)));
    EXPECT_GT(maxOff, 1e3);  // it really is displaced by thousands of model sizes
}

// ---- textures -----------------------------------------------------------------

namespace {
class HardTexture : public ::testing::TestWithParam<std::string> {};
}

TEST_P(HardTexture, LoadsOrSaysWhy) {
    const json& t = entry("textures", GetParam());
    auto img = loadImage(path(t["file"].get<std::string>()));
    if (t["expect"] == "error") {
        ASSERT_FALSE(img.ok());
        EXPECT_TRUE(matches(img.error().message, t["error"].get<std::string>())) << img.error().message;
        EXPECT_EQ(img.error().message.find('\n'), std::string::npos);
        return;
    }
    ASSERT_TRUE(img.ok()) << img.error().message;
    EXPECT_EQ(img->width, t["width"].get<int>());
    EXPECT_EQ(img->height, t["height"].get<int>());
    EXPECT_EQ(img->channels, t["channels"].get<int>());
    EXPECT_EQ(img->bitsPerChannel, t["bits"].get<int>());
    auto hm = HeightMap::fromImage(img.value());
    ASSERT_TRUE(hm.ok());
    EXPECT_NEAR(hm->minValue(), t["min"].get<double>(), 1e-6);
    EXPECT_NEAR(hm->maxValue(), t["max"].get<double>(), 1e-6);
    // Displacing the closed pole5 sphere with it: finite and closed.
    auto sd = Subdivision::create(loadCase(entry("meshes", "pole5")));
    ASSERT_TRUE(sd.ok());
    Displacement d{&hm.value(), 0.1, 0.5};
    TessMesh tm = tessellate(*sd.value(), uniformRates(*sd.value(), 3), d);
    EXPECT_TRUE(frameIsSound(tm));
    EXPECT_EQ(countBoundaryEdges(tm), 0);
    EXPECT_EQ(boundaryEdgesByPosition(tm), 0);
}

INSTANTIATE_TEST_SUITE_P(Cases, HardTexture, ::testing::ValuesIn(names("textures")));

// Exact texel values where the format is exact: 16-bit PNG, 1x1, 1000x3.
TEST(HardTextureValues, SixteenBitAndOddSizes) {
    auto img = loadImage(path("textures/ramp16.png"));
    ASSERT_TRUE(img.ok());
    // File row y (from the top) is Image row H-1-y; value x*4096 + y.
    for (int y : {0, 7, 15})
        for (int x : {0, 1, 15})
            EXPECT_FLOAT_EQ(img->at(x, 15 - y, 0), static_cast<float>((x * 4096 + y) / 65535.0)) << x << "," << y;
    auto one = loadImage(path("textures/one_by_one.png"));
    ASSERT_TRUE(one.ok());
    auto h1 = HeightMap::fromImage(one.value());
    ASSERT_TRUE(h1.ok());
    for (double s : {-3.7, 0.0, 0.5, 1.0, 12.25}) EXPECT_FLOAT_EQ(static_cast<float>(h1->sample(s, s * 0.3)), 200.0f / 255);
    HeightSample g = h1->sampleGrad(0.3, 0.9);
    EXPECT_EQ(g.dhds, 0.0);
    EXPECT_EQ(g.dhdt, 0.0);
    auto wide = loadImage(path("textures/wide_1000x3.png"));
    ASSERT_TRUE(wide.ok());
    EXPECT_FLOAT_EQ(wide->at(999, 1, 0), 1.0f);
    EXPECT_FLOAT_EQ(wide->at(500, 2, 0), static_cast<float>((500 * 255 / 999) / 255.0));
}

// More channels than a picture has (5, as EXR allows): the height is still
// the Rec. 709 luminance of the first three; a single-channel float EXR
// keeps values far outside [0, 1].
TEST(HardTextureValues, FiveChannelsAndUnboundedFloats) {
    Image img;
    img.width = 3;
    img.height = 2;
    img.channels = 5;
    for (int i = 0; i < 6; ++i)
        for (float v : {1.0f, 0.5f, 0.25f, 7.0f, -3.0f}) img.texels.push_back(v * (i + 1));
    const std::string p = dir() + "/five_channels.exr";
    ASSERT_TRUE(saveImage(img, p).ok());
    auto back = loadImage(p);
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(back->channels, 5);
    auto hm = HeightMap::fromImage(back.value());
    ASSERT_TRUE(hm.ok());
    const double lum = 0.2126 * 1.0 + 0.7152 * 0.5 + 0.0722 * 0.25;
    EXPECT_NEAR(hm->minValue(), lum * 1, 1e-6);
    EXPECT_NEAR(hm->maxValue(), lum * 6, 1e-6);
    Image one;
    one.width = one.height = 2;
    one.channels = 1;
    one.texels = {-1e6f, 0.0f, 3.5f, 1e6f};
    const std::string q = dir() + "/unbounded.exr";
    ASSERT_TRUE(saveImage(one, q).ok());
    auto h1 = HeightMap::fromImage(loadImage(q).value());
    ASSERT_TRUE(h1.ok());
    EXPECT_EQ(h1->minValue(), -1e6);
    EXPECT_EQ(h1->maxValue(), 1e6);
}

// ---- views ----------------------------------------------------------------------

namespace {
class HardView : public ::testing::TestWithParam<std::string> {};
glm::dvec3 vec3(const json& a) { return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()}; }
}  // namespace

TEST_P(HardView, AdaptiveOrClearError) {
    const json& v = entry("views", GetParam());
    auto cam = Camera::make(vec3(v["eye"]), vec3(v["target"]), vec3(v["up"]), v["fov"].get<double>(), 320, 240);
    if (v["expect"] == "error") {
        ASSERT_FALSE(cam.ok());
        EXPECT_TRUE(matches(cam.error().message, v["error"].get<std::string>())) << cam.error().message;
        EXPECT_EQ(cam.error().message.find('\n'), std::string::npos);
        return;
    }
    ASSERT_TRUE(cam.ok()) << cam.error().message;
    const json& c = entry("meshes", v["mesh"].get<std::string>());
    auto ps = prepareScene(sceneOf(c, true));
    ASSERT_TRUE(ps.ok()) << ps.error().message;
    Camera camera = cam.value();
    camera.fitClipPlanes(ps->displacedBounds);
    auto patches = ps->patches(autoPatchLevel(*ps->subdivision));
    ASSERT_TRUE(patches.ok());
    const Subdivision& sd = *patches.value();
    for (CullMode cull : {CullMode::Reduce, CullMode::Drop}) {
        LodOptions lo;
        lo.maxRate = 16;
        lo.cull = cull;
        AdaptiveResult res = tessellateAdaptive(sd, ps->displacement(), camera, lo);
        SCOPED_TRACE(cullModeName(cull));
        EXPECT_TRUE(frameIsSound(res.mesh));
        EXPECT_TRUE(std::isfinite(res.error.maxPx));
        const int culled = res.lod.facesCulledFrustum + res.lod.facesCulledBackfacing;
        EXPECT_EQ(res.lod.facesVisible + culled, limitFaces(sd));
        int faceCulledCount = 0;
        for (uint8_t k : res.faceCulled) faceCulledCount += k != 0;
        EXPECT_EQ(faceCulledCount, culled);
        if (cull == CullMode::Reduce) {
            // Nothing dropped: every face emits triangles; the only open edges
            // are the mesh's own.
            int64_t overShared = 0;
            EXPECT_EQ(countBoundaryEdges(res.mesh, &overShared), expectedBoundaryEdges(sd, res.rates));
            if (sd.summary().nonManifoldEdges == 0) {
                EXPECT_EQ(overShared, 0);
            }
            for (int f = 0; f < sd.numFaces(); ++f)
                EXPECT_GT(res.mesh.faceTriStart[f + 1], res.mesh.faceTriStart[f]) << "face " << f;
        } else {
            // Dropped faces are exactly the culled ones, and are counted.
            for (int f = 0; f < sd.numFaces(); ++f)
                EXPECT_EQ(res.mesh.faceTriStart[f + 1] == res.mesh.faceTriStart[f], res.faceCulled[f] != 0) << "face " << f;
        }
        if (v["name"] == "view_looking_away") {
            EXPECT_EQ(res.lod.facesCulledFrustum, limitFaces(sd));
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Cases, HardView, ::testing::ValuesIn(names("views")));

// ---- threads ----------------------------------------------------------------------

// Same output bits with 1 and N threads, uniform and adaptive, displaced, on
// cases chosen for irregularity: a valence-64 pole, 16-gons, a fin, a
// semi-sharp crease loop through poles, a model far from the origin, mirrored
// UVs and a hole.
TEST(HardThreads, SameBitsForOneAndManyThreads) {
    for (const char* name : {"pole64", "ngon16_prism", "nonmanifold_fin", "crease_loop_pole6_semi", "offset_1e6",
                             "uv_mirrored", "hole_middle", "catmark_nonman_verts"}) {
        SCOPED_TRACE(name);
        const json& c = entry("meshes", name);
        auto ps = prepareScene(sceneOf(c, true));
        ASSERT_TRUE(ps.ok()) << ps.error().message;
        const Subdivision& base = *ps->subdivision;
        std::vector<TessMesh> uni;
        for (int threads : {1, 2, 5}) {
            TessOptions to;
            to.threads = threads;
            uni.push_back(tessellate(base, uniformRates(base, 6), ps->displacement(), to));
        }
        EXPECT_TRUE(sameBits(uni[0], uni[1]));
        EXPECT_TRUE(sameBits(uni[0], uni[2]));
        auto cam = sceneCamera(ps.value());
        ASSERT_TRUE(cam.ok());
        auto patches = ps->patches(autoPatchLevel(base));
        ASSERT_TRUE(patches.ok());
        std::vector<AdaptiveResult> ad;
        for (int threads : {1, 3}) {
            LodOptions lo;
            lo.maxRate = 16;
            lo.threads = threads;
            ad.push_back(tessellateAdaptive(*patches.value(), ps->displacement(), cam.value(), lo));
        }
        EXPECT_EQ(ad[0].rates.edge, ad[1].rates.edge);
        EXPECT_EQ(ad[0].rates.inner, ad[1].rates.inner);
        EXPECT_TRUE(sameBits(ad[0].mesh, ad[1].mesh));
        EXPECT_EQ(ad[0].error.maxPx, ad[1].error.maxPx);
        EXPECT_EQ(ad[0].faceErrorPx, ad[1].faceErrorPx);
    }
}

// ---- bugs found by this suite, fixed (and one still open) -------------------------

// OpenSubdiv 3.5.0's Bfr::IrregularPatchBuilder reads uninitialised memory
// for faces 48 and 49 of catmark_val2_interior (lines 292-293: a hexagon and
// its neighbour, with valence-2 vertices, a boundary and sharpness-5 creases;
// OpenSubdiv PR 1301 fixed it upstream); FaceEvaluator::bind() on those
// faces segfaulted in about half of the runs. bfrUnsafeFaces() finds exactly
// these two on every regression shape and hard case (the manifest's other
// meshes go through), and Subdivision::create() refuses the mesh with one
// line instead of crashing.
TEST(HardFixedBugs, Val2InteriorFaces48And49AreRefusedNotCrashed) {
    ControlMesh m = test::loadMesh(SUBDISP_MODELS "/opensubdiv/catmark_val2_interior.obj");
    auto refiner = createRefiner(m);
    ASSERT_TRUE(refiner.ok());
    EXPECT_EQ(bfrUnsafeFaces(refiner.value()->GetLevel(0)), (std::vector<int>{48, 49}));
    auto sd = Subdivision::create(m);
    ASSERT_FALSE(sd.ok());
    EXPECT_NE(sd.error().message.find("faces 48, 49: a valence-2 interior vertex"), std::string::npos)
        << sd.error().message;
    EXPECT_EQ(sd.error().message.find('\n'), std::string::npos);
    // Without the three sharpness-5 creases every face evaluates, run after run.
    std::erase_if(m.creases, [](const Crease& c) { return c.sharpness == 5.0f; });
    ASSERT_EQ(m.creases.size(), 4u);
    for (int run = 0; run < 5; ++run) {
        auto ok = Subdivision::create(m);
        ASSERT_TRUE(ok.ok()) << ok.error().message;
        TessMesh tm = tessellate(*ok.value(), uniformRates(*ok.value(), 4), Displacement{});
        EXPECT_EQ(tm.faceTriStart.back(), tm.indices.size() / 3);
        EXPECT_TRUE(allFinite(tm));
    }
}

// Two faces that share both edges of an interior valence-2 vertex meet
// there at 180 degrees each. Where Bfr cut such a corner off with an ear
// (the corner and its two neighbours on the boundary ring), both faces
// emitted that triangle, wound opposite ways: a fin whose three edges had 4
// triangles each (val2_interior_uncreased at `--tolerance 1` said "4 edges
// of more than 2 triangles"; found by the tenth session's audit). Each face
// now takes the quad's other diagonal (flipCornerEars). Rates vary per edge
// and face, since ears come from edge rates unlike the inner ones; every
// path of the tessellator is checked, and its triangles are Bfr's facets
// after the flips (what the error measurement samples) at the limit surface.
TEST(HardFixedBugs, ValenceTwoCornersEmitNoTriangleTwice) {
    // Besides the two hard cases, a closed two-quad "pillow" (every corner
    // of both faces is such a corner; found by review: flipping every ear
    // turned each face's diagonal back and forth, and both faces ended on
    // the same one).
    const std::string pillow = ::testing::TempDir() + "subdisp_pillow.obj";
    {
        std::ofstream o(pillow);
        o << "v 0 0 0\nv 1 0 0\nv 1 1 0.2\nv 0 1 0\nf 1 2 3 4\nf 1 4 3 2\n";
    }
    for (const std::string name : {"valence2_interior", "val2_interior_uncreased", "pillow"}) {
        SCOPED_TRACE(name);
        auto sdr = Subdivision::create(name == "pillow" ? test::loadMesh(pillow) : loadCase(entry("meshes", name)));
        ASSERT_TRUE(sdr.ok()) << sdr.error().message;
        const Subdivision& sd = *sdr.value();
        const Far::TopologyLevel& L = sd.base();
        int twins = 0;
        std::vector<std::vector<uint8_t>> twin(sd.numFaces());  // twinEdgeCorners() per face
        std::vector<uint8_t> hasTwin(sd.numFaces());
        for (int f = 0; f < sd.numFaces(); ++f) {
            twin[f].resize(L.GetFaceEdges(f).size());
            hasTwin[f] = twinEdgeCorners(L, f, twin[f].data());
            for (uint8_t c : twin[f]) twins += c;
        }
        if (name == "pillow") {
            EXPECT_EQ(twins, 4);  // the first face's 4 corners
        } else {
            EXPECT_EQ(twins % 2, 0);  // one corner in each of the two faces
        }
        EXPECT_GE(twins, 2);
        int ears = 0;
        for (int seed = 0; seed < 6; ++seed) {
            TessRates r;
            r.edge.resize(sd.numEdges());
            for (int e = 0; e < sd.numEdges(); ++e) r.edge[e] = 1 + (7 * e + 3 * seed) % 9;
            r.inner.resize(2 * static_cast<size_t>(sd.numFaces()));
            for (int f = 0; f < sd.numFaces(); ++f) {
                r.inner[2 * f] = 1 + (5 * f + seed) % 7;
                r.inner[2 * f + 1] = 1 + (3 * f + 2 * seed) % 8;
            }
            // On even seeds the faces at such corners get rate 1 (Bfr's
            // two triangles of a quad have ears at corners 1 and 3), and
            // every third of their edges rate 4 (a strip, with ears too).
            if (seed % 2 == 0)
                for (int f = 0; f < sd.numFaces(); ++f) {
                    if (!hasTwin[f]) continue;
                    auto fe = L.GetFaceEdges(f);
                    for (int i = 0; i < fe.size(); ++i) r.edge[fe[i]] = seed == 2 && (fe[i] % 3 == 0) ? 4 : 1;
                    r.inner[2 * f] = r.inner[2 * f + 1] = 1;
                }
            TessRates other = uniformRates(sd, 3);  // an incremental run's previous rates
            for (int path = 0; path < 4; ++path) {
                TessOptions to;
                to.threads = 1 + path % 2;
                to.batch = path != 3;
                TessMesh tm;
                if (path < 2 || path == 3) {
                    tm = tessellate(sd, r, Displacement{}, to);
                } else {
                    Tessellator t(sd, Displacement{});
                    t.run(other, to);
                    t.run(r, to);
                    tm = t.takeMesh();
                }
                SCOPED_TRACE("seed " + std::to_string(seed) + " path " + std::to_string(path));
                int64_t over = 0;
                EXPECT_EQ(countBoundaryEdges(tm, &over), expectedBoundaryEdges(sd, r));
                EXPECT_EQ(over, 0);
                // Triangle t of face f is Bfr's facet t after the flips.
                FaceEvaluator ev(sd);
                Bfr::Tessellation::Options topts;
                topts.SetFacetSize(3);
                for (int f = 0; f < sd.numFaces(); ++f) {
                    if (!sd.faceHasLimit(f)) continue;
                    ASSERT_TRUE(ev.bind(f));
                    auto fe = L.GetFaceEdges(f);
                    const int n = fe.size();
                    std::vector<int> rates;
                    for (int i = 0; i < n; ++i) rates.push_back(r.edge[fe[i]]);
                    rates.push_back(r.inner[2 * f]);
                    if (ev.parameterization().GetType() == Bfr::Parameterization::QUAD) rates.push_back(r.inner[2 * f + 1]);
                    Bfr::Tessellation tess(ev.parameterization(), static_cast<int>(rates.size()), rates.data(), topts);
                    std::vector<double> coords(2 * static_cast<size_t>(tess.GetNumCoords()));
                    tess.GetCoords(coords.data());
                    std::vector<int> facets(3 * static_cast<size_t>(tess.GetNumFacets()));
                    tess.GetFacets(facets.data());
                    const int flipped =
                        flipCornerEars(facets.data(), tess.GetNumFacets(), rates.data(), n, twin[f].data());
                    if (path == 0) ears += flipped;
                    ASSERT_EQ(tm.faceTriStart[f + 1] - tm.faceTriStart[f], static_cast<uint32_t>(tess.GetNumFacets()));
                    for (size_t k = 0; k < facets.size(); ++k) {
                        const uint32_t v = tm.indices[3 * static_cast<size_t>(tm.faceTriStart[f]) + k];
                        LimitSample ls;
                        ev.evaluate(coords[2 * facets[k]], coords[2 * facets[k] + 1], ls, false);
                        ASSERT_LT(glm::length(tm.P[v] - ls.P), 1e-9) << "face " << f << " corner " << k;
                    }
                }
            }
        }
        EXPECT_GT(ears, 0);  // the rates above did make ears, and they were flipped
    }
}

// A face that lists a vertex twice in a row (`f a b b c`, found in
// OpenSubdiv's catmark_nonman_edges and catmark_nonman_quadpole64) has a
// self-edge b-b. tessellate() gave it r segments whose r-1 inner points had
// position ids of their own although point k and point r-k coincide, so the
// closed repeated_vertex tetrahedron came out with 5 open edges per face at
// rate 5 (countBoundaryEdges 20; `subdisp tessellate --uniform 2` said "16
// boundary edges (open)"), while welding by position found 0. The far half
// of a self-edge now takes the near half's positions and position ids
// (foldedPoint in tessellate.cpp), on every path of the tessellator.
TEST(HardFixedBugs, SelfEdgesFoldShut) {
    auto sdr = Subdivision::create(loadCase(entry("meshes", "repeated_vertex")));
    ASSERT_TRUE(sdr.ok());
    const Subdivision& sd = *sdr.value();
    for (int rate : {2, 3, 4, 5, 8}) {
        const TessRates r = uniformRates(sd, rate);
        for (int path = 0; path < 4; ++path) {
            SCOPED_TRACE("rate " + std::to_string(rate) + " path " + std::to_string(path));
            TessOptions to;
            to.threads = 1 + path % 2;
            to.batch = path != 3;
            TessMesh tm;
            if (path == 2) {
                Tessellator t(sd, Displacement{});
                t.run(uniformRates(sd, rate == 3 ? 4 : 3), to);  // cached blocks at other rates first
                t.run(r, to);
                tm = t.takeMesh();
            } else {
                tm = tessellate(sd, r, Displacement{}, to);
            }
            EXPECT_EQ(boundaryEdgesByPosition(tm), 0);
            EXPECT_EQ(countBoundaryEdges(tm), 0);
            // Position ids: the 4 corners, r - 1 on each of the 6 edges,
            // r / 2 on each of the 4 folded self-edges, (r - 1)^2 inside each
            // of the 4 quads; and never fewer distinct positions (by their
            // bits) than ids would allow: the fold's points are one position.
            EXPECT_EQ(tm.numPositions, 4 + 6 * (rate - 1) + 4 * (rate / 2) + 4 * (rate - 1) * (rate - 1));
            std::set<std::array<double, 3>> distinct;
            for (const glm::dvec3& p : tm.P) distinct.insert({p.x, p.y, p.z});
            EXPECT_LE(distinct.size(), static_cast<size_t>(tm.numPositions));
        }
    }
}

// With `t interpolateboundary 1/0/0 0` (boundary interpolation none) the 12
// boundary faces of a 4x4 plane have no limit surface and emit nothing. Far
// tags them as holes, so the summary used to say holes = 12 (the file tags
// none) and the warning "12 boundary faces have no limit surface" was never
// given. The summary now counts the mesh's own hole tags.
TEST(HardFixedBugs, BoundaryNoneFacesAreWarnedNotCountedAsHoles) {
    std::vector<std::string> warnings;
    auto sd = Subdivision::create(loadCase(entry("meshes", "boundary_none")), &warnings);
    ASSERT_TRUE(sd.ok());
    EXPECT_EQ(sd.value()->summary().facesWithoutLimit, 12);
    EXPECT_EQ(sd.value()->summary().holes, 0);
    bool warned = false;
    for (const std::string& w : warnings) warned |= w.find("12 boundary faces have no limit surface") != std::string::npos;
    EXPECT_TRUE(warned);
}

// Subdivision::refined() (the patches of the adaptive rule) read
// Refinement::_faceChildVertIndex out of range on a Loop mesh (Loop faces
// have no child vertex) and segfaulted: `subdisp tessellate --mesh
// tris_loop.obj --scheme loop` (default adaptive mode, auto patch level 3)
// died with SIGSEGV. Face children are now only asked for by Catmark and
// Bilinear; each Loop level splits every triangle in four.
TEST(HardFixedBugs, LoopPatchesDoNotCrash) {
    auto sd = Subdivision::create(loadCase(entry("meshes", "tris_loop")));
    ASSERT_TRUE(sd.ok());
    for (int level : {1, 2, 3}) {
        auto r = Subdivision::refined(*sd.value(), level);
        ASSERT_TRUE(r.ok()) << r.error().message;
        EXPECT_EQ(r.value()->numFaces(), 20 << (2 * level));
    }
}

// ---- docs/hard_cases.md -------------------------------------------------------------

namespace {
std::string md(std::string s) {  // one table cell
    for (char& ch : s)
        if (ch == '|' || ch == '\n') ch = ' ';
    return s;
}
// A library message with the absolute directories removed; warnings also
// lose the "FILE: " they start with (the row names the file).
std::string shortMessage(const std::string& m, const std::string& file) {
    std::string s = stripDirs(m);
    const std::string prefix = stripDirs(path(file)) + ": ";
    if (s.rfind(prefix, 0) == 0 && s.find(':', prefix.size()) == std::string::npos) s = s.substr(prefix.size());
    return s;
}
}  // namespace

// The behaviour tables of docs/hard_cases.md, regenerated from what the
// library does and compared with the file (SUBDISP_UPDATE_DOCS=1 rewrites).
TEST(HardDocs, TablesAreCurrent) {
    std::ostringstream meshes;
    meshes << "| case | group | what | faces | result (undisplaced, uniform rate 4) |\n|---|---|---|---|---|\n";
    for (const json& c : manifest()["meshes"]) {
        const std::string file = c["file"].get<std::string>();
        meshes << "| `" << c["name"].get<std::string>() << "` | " << c["group"].get<std::string>() << " | "
               << md(c["what"].get<std::string>()) << " | " << c["faces"].get<int>() << " | ";
        if (c.contains("disabled")) {
            meshes << "**crashes** (not run): " << md(c["disabled"].get<std::string>()) << " |\n";
            continue;
        }
        MeshReadOptions o;
        o.scheme = schemeOf(c);
        auto r = readMesh(path(file), o);
        if (!r.ok()) {
            meshes << "rejected: `" << md(stripDirs(r.error().message)) << "` |\n";
            continue;
        }
        std::vector<std::string> warnings = r->warnings;
        auto sd = Subdivision::create(r->mesh, &warnings);
        if (!sd.ok()) {
            meshes << "rejected: `" << md(stripDirs(sd.error().message)) << "` |\n";
            continue;
        }
        TessMesh tm = tessellate(*sd.value(), uniformRates(*sd.value(), 4), Displacement{});
        const int64_t open = countBoundaryEdges(tm);
        meshes << tm.numVertices() << " vertices, " << tm.numTriangles() << " triangles, "
               << (open ? std::to_string(open) + " boundary edges" : std::string("watertight"));
        const int noLimit = sd.value()->summary().facesWithoutLimit;
        if (noLimit) meshes << "; faces without limit: " << noLimit;
        for (const std::string& w : warnings) meshes << "; warns `" << md(shortMessage(w, file)) << "`";
        if (c.contains("height_error")) {
            Scene s = sceneOf(c, true);
            auto ps = prepareScene(s);
            meshes << "; with a height map: `" << md(ps.ok() ? std::string("ok") : stripDirs(ps.error().message)) << "`";
        }
        meshes << " |\n";
    }
    EXPECT_TRUE(docsSection("meshes", meshes.str()));

    std::ostringstream tex;
    tex << "| case | what | result |\n|---|---|---|\n";
    for (const json& t : manifest()["textures"]) {
        tex << "| `" << t["name"].get<std::string>() << "` | " << md(t["what"].get<std::string>()) << " | ";
        auto img = loadImage(path(t["file"].get<std::string>()));
        if (!img.ok()) {
            tex << "rejected: `" << md(stripDirs(img.error().message)) << "` |\n";
            continue;
        }
        auto hm = HeightMap::fromImage(img.value());
        char buf[160];
        std::snprintf(buf, sizeof buf, "%dx%d, %d channel%s, %d-bit%s; heights [%.4g, %.4g]", img->width, img->height,
                      img->channels, img->channels > 1 ? "s" : "", img->bitsPerChannel, img->isFloat ? " float" : "",
                      hm.ok() ? hm->minValue() : 0.0, hm.ok() ? hm->maxValue() : 0.0);
        tex << buf << " |\n";
    }
    EXPECT_TRUE(docsSection("textures", tex.str()));

    std::ostringstream views;
    views << "| case | what | result (adaptive, 320x240, 1 px, max rate 16, cull reduce) |\n|---|---|---|\n";
    for (const json& v : manifest()["views"]) {
        views << "| `" << v["name"].get<std::string>() << "` | " << md(v["what"].get<std::string>()) << " | ";
        auto cam = Camera::make(vec3(v["eye"]), vec3(v["target"]), vec3(v["up"]), v["fov"].get<double>(), 320, 240);
        if (!cam.ok()) {
            views << "rejected: `" << md(cam.error().message) << "` |\n";
            continue;
        }
        auto ps = prepareScene(sceneOf(entry("meshes", v["mesh"].get<std::string>()), true));
        ASSERT_TRUE(ps.ok());
        Camera camera = cam.value();
        camera.fitClipPlanes(ps->displacedBounds);
        auto patches = ps->patches(autoPatchLevel(*ps->subdivision));
        ASSERT_TRUE(patches.ok());
        LodOptions lo;
        lo.maxRate = 16;
        AdaptiveResult res = tessellateAdaptive(*patches.value(), ps->displacement(), camera, lo);
        views << "`" << v["mesh"].get<std::string>() << "`: " << limitFaces(*patches.value()) << " patches, "
              << res.lod.facesVisible << " visible, " << res.lod.facesCulledFrustum << " frustum-culled, "
              << res.lod.facesCulledBackfacing << " back-facing; " << countBoundaryEdges(res.mesh) << " boundary edges |\n";
    }
    EXPECT_TRUE(docsSection("views", views.str()));
}
