// Adaptive tessellation: the measured error meets the tolerance on real
// models with real height maps, from several views; culling is sound;
// results are deterministic.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <span>

#include "core/accuracy.h"
#include "core/lod.h"
#include "core/order_stat.h"
#include "core/pipeline.h"
#include "test_support.h"

using namespace subdisp;

namespace {

struct View {
    const char* name;
    glm::dvec3 eye, target;
};

struct Model {
    const char* mesh;
    const char* height;
    double scale;
    glm::dvec2 uvScale;
    std::vector<View> views;
};

const char* kRock = "/textures/rocks011/Rocks011_1K-JPG_Displacement.jpg";
const char* kPlate = "/textures/metal_plate/metal_plate_disp_1k.png";

std::vector<Model> models() {
    return {
        {"/opensubdiv/catmark_torus.obj", kRock, 0.05, {1.25, 2.5},
         {{"front", {0, 0.6, 3.2}, {0, 0, 0}},
          {"grazing", {0.3, 0.42, 1.7}, {0.0, 0.3, 0.8}},
          {"offscreen", {0.9, 0.3, 1.6}, {0.9, 0.0, 0.7}}}},
        {"/spot/spot_control_mesh.obj", kRock, 0.02, {2, 2},
         {{"front", {0, 0.3, 3.0}, {0, 0.2, 0}},
          {"grazing", {0.9, 0.55, 0.9}, {0.2, 0.3, 0.1}},
          {"offscreen", {0.5, 0.3, 1.2}, {0.5, 0.3, 0.0}}}},
        {"/opensubdiv/catmark_cube.obj", kPlate, 0.05, {1, 1},
         {{"front", {1.0, 1.2, 2.6}, {0, 0, 0}},
          {"grazing", {0.3, 0.62, 1.4}, {0.0, 0.5, 0.0}},
          {"offscreen", {0.35, 0.2, 1.1}, {0.35, 0.2, 0.0}}}},
    };
}

struct LodRun {
    PreparedScene ps;
    const Subdivision* sd = nullptr;
    Camera cam;
};

LodRun prepare(const Model& m, const View& v, int width = 640, int height = 360) {
    Scene s;
    s.mesh = std::string(SUBDISP_MODELS) + m.mesh;
    s.height.map = std::string(SUBDISP_MODELS) + m.height;
    s.height.scale = m.scale;
    s.height.midlevel = 0.5;
    s.uvScale = m.uvScale;
    auto ps = prepareScene(s);
    EXPECT_TRUE(ps.ok()) << (ps.ok() ? "" : ps.error().message);
    LodRun r{std::move(ps.value()), nullptr, {}};
    auto patches = r.ps.patches(autoPatchLevel(*r.ps.subdivision));
    EXPECT_TRUE(patches.ok());
    r.sd = patches.value();
    auto cam = Camera::make(v.eye, v.target, {0, 1, 0}, 40.0, width, height);
    EXPECT_TRUE(cam.ok());
    r.cam = cam.value();
    r.cam.fitClipPlanes(r.ps.displacedBounds);
    return r;
}

LodOptions lod(double tol) {
    LodOptions o;
    o.tolerancePx = tol;
    o.maxRate = 256;
    return o;
}

}  // namespace

TEST(Lod, MeasuredErrorMeetsToleranceOnEveryModelAndView) {
    for (const Model& m : models())
        for (const View& v : m.views) {
            LodRun r = prepare(m, v);
            for (double tol : {1.0, 2.0}) {
                AdaptiveResult a = tessellateAdaptive(*r.sd, r.ps.displacement(), r.cam, lod(tol));
                SCOPED_TRACE(std::string(m.mesh) + " " + v.name + " tol " + std::to_string(tol));
                EXPECT_EQ(a.lod.facesAtMaxRate, 0);
                EXPECT_LE(a.error.maxPx, tol);
                EXPECT_GT(a.error.samples, 1000);
                EXPECT_EQ(countBoundaryEdges(a.mesh), 0);
                EXPECT_TRUE(allFinite(a.mesh));
                if (std::string(v.name) == "offscreen") {
                    EXPECT_GT(a.lod.facesCulledFrustum, 0);
                }
            }
        }
}

TEST(Lod, LowerToleranceNeverGivesFewerVertices) {
    for (const Model& m : models()) {
        LodRun r = prepare(m, m.views[1]);
        size_t prev = SIZE_MAX;
        for (double tol : {0.5, 1.0, 2.0, 4.0}) {
            AdaptiveResult a = tessellateAdaptive(*r.sd, r.ps.displacement(), r.cam, lod(tol));
            EXPECT_LE(a.mesh.numVertices(), prev) << m.mesh << " tol " << tol;
            if (tol <= 1.0) {
                EXPECT_LE(a.error.maxPx, tol) << m.mesh << " tol " << tol;
            }
            prev = a.mesh.numVertices();
        }
    }
}

TEST(Lod, IndependentDenserMeasurementAgrees) {
    // The rule's verification samples 4..16 points per triangle side; a
    // measurement twice as dense (8..32) finds at most 10% more.
    LodRun r = prepare(models()[0], models()[0].views[1]);
    AdaptiveResult a = tessellateAdaptive(*r.sd, r.ps.displacement(), r.cam, lod(1.0));
    MeasureOptions dense;
    dense.minSubdiv = 8;
    dense.maxSubdiv = 32;
    ErrorStats e = measureError(*r.sd, r.ps.displacement(), r.cam, a.mesh, a.rates, dense);
    EXPECT_LE(e.maxPx, 1.1);
    EXPECT_GT(e.samples, a.error.samples);
}

// The tolerance, checked without the measurement code: for every triangle
// of a face whose three vertices that face created (so their Bfr parameters
// are in its coordinates; a quad's ParamSpace is the identity) and whose
// positions have one vertex each (a UV seam's copies carry the first copy's
// position and height, so they are measured apart, as seam error),
// points on a barycentric grid of 8 subdivisions per side are compared with
// the exact displaced surface at the interpolated parameter (evalSurfacePosition,
// one call per point), both projected by Camera::project. The rule's own
// check samples 4..16 per side, so a little more than the tolerance may be
// found between its samples (the denser test above allows 10%).
TEST(Lod, BruteForceScreenErrorOfInteriorTrianglesMeetsTheTolerance) {
    for (const Model& m : {models()[0], models()[2]})
        for (const View& v : {m.views[0], m.views[1]}) {
            LodRun r = prepare(m, v);
            const double tol = 1.0;
            AdaptiveResult a = tessellateAdaptive(*r.sd, r.ps.displacement(), r.cam, lod(tol));
            const TessMesh& mesh = a.mesh;
            const Displacement disp = r.ps.displacement();
            FaceEvaluator ev(*r.sd);
            std::vector<int> copies(mesh.numPositions, 0);
            for (int32_t p : mesh.posId) ++copies[p];
            double worst = 0;
            int64_t triangles = 0, samples = 0;
            constexpr int n = 8;
            for (int f = 0; f < r.sd->numFaces(); ++f) {
                if (r.sd->base().GetFaceVertices(f).size() != 4 || !ev.bind(f)) continue;
                for (uint32_t t = mesh.faceTriStart[f]; t < mesh.faceTriStart[f + 1]; ++t) {
                    const uint32_t* tri = &mesh.indices[3 * static_cast<size_t>(t)];
                    bool own = true;
                    for (int k = 0; k < 3; ++k) own = own && mesh.face[tri[k]] == f && copies[mesh.posId[tri[k]]] == 1;
                    if (!own) continue;
                    ++triangles;
                    for (int i = 0; i <= n; ++i)
                        for (int j = 0; i + j <= n; ++j) {
                            const double b[3] = {double(i) / n, double(j) / n, double(n - i - j) / n};
                            glm::dvec3 L(0);
                            glm::dvec2 uv(0);
                            for (int k = 0; k < 3; ++k) {
                                L += b[k] * mesh.P[tri[k]];
                                uv += b[k] * glm::dvec2(mesh.param[tri[k]]);
                            }
                            const glm::dvec3 S = evalSurfacePosition(ev, uv.x, uv.y, disp);
                            glm::dvec2 ps, pl;
                            if (!r.cam.project(S, ps) || !r.cam.inImage(ps) || !r.cam.project(L, pl)) continue;
                            worst = std::max(worst, glm::length(ps - pl));
                            ++samples;
                        }
                }
            }
            SCOPED_TRACE(std::string(m.mesh) + " " + v.name);
            EXPECT_GT(triangles, static_cast<int64_t>(mesh.numTriangles() / 3));  // most are checked
            EXPECT_GT(samples, 100000);
            EXPECT_LE(worst, 1.1 * tol);
            EXPECT_GT(worst, 0.3 * tol);  // rates close to the smallest that pass, not far finer
            std::printf("%s %s: %lld triangles checked, %lld samples, worst %.3f px (rule: %.3f px)\n", m.mesh, v.name,
                        static_cast<long long>(triangles), static_cast<long long>(samples), worst, a.error.maxPx);
        }
}

// The measurement evaluates its samples in batches (evalSurfacePositionBatch);
// one evalSurfacePosition call per sample gives the same errors to rounding:
// every face's statistics, each model and view (the grazing views have
// contours; the cube's faces are partly off screen), and measureTriangles
// too. Sample counts, triangle counts and the contour classification exactly.
TEST(Lod, BatchedMeasurementAgreesWithPerPointSamples) {
    for (const Model& m : models())
        for (const View& v : {m.views[0], m.views[1]}) {
            LodRun r = prepare(m, v);
            SCOPED_TRACE(std::string(m.mesh) + " " + v.name);
            LodOptions o = lod(1.5);
            o.measure = false;
            AdaptiveResult a = tessellateAdaptive(*r.sd, r.ps.displacement(), r.cam, o);
            const std::vector<uint8_t> seam = seamVertices(a.mesh, r.ps.displacement());
            const std::vector<uint32_t> off = faceEdgeOffsets(*r.sd);
            std::vector<FaceError> fb, fs;
            std::vector<float> eb, es;
            std::vector<std::vector<float>> sb, ss;
            MeasureOptions batch, scalar;
            scalar.batch = false;
            measureFaces(*r.sd, r.ps.displacement(), r.cam, a.mesh, a.rates, seam, batch, nullptr, fb, off, eb, &sb);
            measureFaces(*r.sd, r.ps.displacement(), r.cam, a.mesh, a.rates, seam, scalar, nullptr, fs, off, es, &ss);
            int64_t samples = 0;
            double worst = 0;
            for (int f = 0; f < r.sd->numFaces(); ++f) {
                ASSERT_EQ(fb[f].samples, fs[f].samples) << f;
                ASSERT_EQ(fb[f].trianglesOver, fs[f].trianglesOver) << f;
                ASSERT_EQ(fb[f].silhouettePx > 0, fs[f].silhouettePx > 0) << f;
                ASSERT_EQ(sb[f].size(), ss[f].size()) << f;
                for (size_t k = 0; k < sb[f].size(); ++k) worst = std::max(worst, double(std::abs(sb[f][k] - ss[f][k])));
                for (float d : {fb[f].maxPx - fs[f].maxPx, fb[f].interiorPx - fs[f].interiorPx,
                                fb[f].seamPx - fs[f].seamPx, fb[f].silhouettePx - fs[f].silhouettePx})
                    worst = std::max(worst, double(std::abs(d)));
                samples += fb[f].samples;
            }
            for (size_t k = 0; k < eb.size(); ++k) worst = std::max(worst, double(std::abs(eb[k] - es[k])));
            EXPECT_GT(samples, 100000);
            EXPECT_LT(worst, 1e-4);  // pixels; the samples are floats
            // measureTriangles on the same triangles (each in its face).
            std::vector<glm::dvec3> P(a.mesh.P.begin(), a.mesh.P.end());
            std::vector<uint32_t> idx(a.mesh.indices.begin(), a.mesh.indices.end());
            std::vector<int32_t> triFace(a.mesh.numTriangles());
            std::vector<glm::dvec2> corner(idx.size());
            for (int f = 0; f < r.sd->numFaces(); ++f)
                for (uint32_t t = a.mesh.faceTriStart[f]; t < a.mesh.faceTriStart[f + 1]; ++t) triFace[t] = f;
            for (size_t k = 0; k < idx.size(); ++k) corner[k] = glm::dvec2(a.mesh.param[idx[k]]);
            ErrorStats tb = measureTriangles(*r.sd, r.ps.displacement(), r.cam, P, idx, triFace, corner, {}, batch);
            ErrorStats tsc = measureTriangles(*r.sd, r.ps.displacement(), r.cam, P, idx, triFace, corner, {}, scalar);
            EXPECT_EQ(tb.samples, tsc.samples);
            EXPECT_NEAR(tb.maxPx, tsc.maxPx, 1e-6);
            EXPECT_NEAR(tb.meanPx, tsc.meanPx, 1e-9);
            EXPECT_NEAR(tb.p99Px, tsc.p99Px, 1e-4);
        }
}

TEST(Lod, SameBitsForOneAndTwoThreads) {
    LodRun r = prepare(models()[1], models()[1].views[0]);
    LodOptions one = lod(1.0), two = lod(1.0);
    one.threads = 1;
    two.threads = 2;
    AdaptiveResult a = tessellateAdaptive(*r.sd, r.ps.displacement(), r.cam, one);
    AdaptiveResult b = tessellateAdaptive(*r.sd, r.ps.displacement(), r.cam, two);
    EXPECT_EQ(a.rates.edge, b.rates.edge);
    EXPECT_EQ(a.rates.inner, b.rates.inner);
    ASSERT_EQ(a.mesh.P.size(), b.mesh.P.size());
    EXPECT_EQ(0, std::memcmp(a.mesh.P.data(), b.mesh.P.data(), a.mesh.P.size() * sizeof(a.mesh.P[0])));
    EXPECT_EQ(0, std::memcmp(a.mesh.N.data(), b.mesh.N.data(), a.mesh.N.size() * sizeof(a.mesh.N[0])));
    EXPECT_EQ(a.mesh.indices, b.mesh.indices);
    EXPECT_EQ(a.error.maxPx, b.error.maxPx);
    EXPECT_EQ(a.error.p99Px, b.error.p99Px);
}

// Culled faces really are invisible: every densely sampled point of a
// frustum-culled face projects outside the image, and every point of a
// back-facing face has a displaced normal facing away from the eye.
TEST(Lod, CulledFacesAreOffScreenOrFacingAway) {
    for (const Model& m : models())
        for (const View& v : m.views) {
            LodRun r = prepare(m, v);
            // Undisplaced too: back-face culling is only possible without the tilt.
            for (bool displaced : {true, false}) {
                Displacement d = displaced ? r.ps.displacement() : Displacement{};
                AdaptiveResult a = tessellateAdaptive(*r.sd, d, r.cam, lod(2.0));
                Projector proj(r.cam);
                FaceEvaluator ev(*r.sd);
                int frustum = 0, back = 0;
                for (int f = 0; f < r.sd->numFaces(); ++f) {
                    if (!a.faceCulled[f] || !ev.bind(f)) continue;
                    (a.faceCulled[f] == 1 ? frustum : back)++;
                    for (int i = 0; i <= 12; ++i)
                        for (int j = 0; j <= 12; ++j) {
                            SurfacePoint sp;
                            evalSurface(ev, i / 12.0, j / 12.0, d, sp, true);
                            glm::dvec2 px;
                            if (a.faceCulled[f] == 1) {
                                ASSERT_FALSE(proj.project(sp.P, px) && proj.inImage(px))
                                    << m.mesh << " " << v.name << " face " << f;
                            } else {
                                ASSERT_LT(glm::dot(sp.N, r.cam.eye - sp.P), 0.0) << m.mesh << " " << v.name << " face " << f;
                            }
                        }
                }
                if (!displaced && std::string(v.name) == "front") {
                    EXPECT_GT(back, 0) << m.mesh;
                }
                if (std::string(v.name) == "offscreen") {
                    EXPECT_GT(frustum, 0) << m.mesh;
                }
            }
        }
}

// The loop only raises rates, so how far it steps past the smallest rates
// that meet the tolerance stays in the mesh. With every rate lowered by a
// factor 1.25 (rounded down), most faces (those with inner rates of 3 or
// more) must then fail the full measurement: the rule did not leave them a
// quarter or more above what they need. (Measured: 28-36% still pass; with
// the estimate loop's steps of at least 1.5, the rule before 2026-12-17,
// 45-53% did, which fails this.)
TEST(Lod, RatesAreCloseToTheSmallestThatMeetTheTolerance) {
    for (const Model& m : models()) {
        LodRun r = prepare(m, m.views[0], 1280, 720);
        const LodOptions o = lod(1.0);
        AdaptiveResult a = tessellateAdaptive(*r.sd, r.ps.displacement(), r.cam, o);
        ASSERT_EQ(a.lod.facesAtMaxRate, 0);
        TessRates lower = a.rates;
        for (int& e : lower.edge) e = std::max(1, static_cast<int>(e / 1.25));
        for (int& i : lower.inner) i = std::max(1, static_cast<int>(i / 1.25));
        const TessMesh mesh = tessellate(*r.sd, lower, r.ps.displacement());
        MeasureOptions mo;
        mo.tolerancePx = o.tolerancePx;
        mo.contourWeight = 1.0 / o.silhouetteFactor;
        std::vector<FaceError> faceErr(r.sd->numFaces());
        const std::vector<uint32_t> edgeOff = faceEdgeOffsets(*r.sd);
        std::vector<float> edgeErr(edgeOff.back());
        measureFaces(*r.sd, r.ps.displacement(), r.cam, mesh, lower, seamVertices(mesh, r.ps.displacement()), mo,
                     nullptr, faceErr, edgeOff, edgeErr, nullptr);
        int lowered = 0, stillPass = 0;
        for (int f = 0; f < r.sd->numFaces(); ++f) {
            if (a.faceCulled[f] || a.rates.inner[2 * f] < 3 || a.rates.inner[2 * f + 1] < 3) continue;
            ++lowered;
            const FaceError& e = faceErr[f];
            stillPass += std::max<double>(e.maxPx, e.silhouettePx / o.silhouetteFactor) <= o.tolerancePx;
        }
        SCOPED_TRACE(m.mesh);
        ASSERT_GT(lowered, 40);
        EXPECT_LT(stillPass, 0.4 * lowered) << stillPass << " of " << lowered << " faces pass with their rates / 1.25";
    }
}

// seamVertices flags the vertices whose position is shared by vertices with
// different heights (a UV seam across which the map jumps). Against the
// definition, computed independently: every vertex's scalar height, the
// range per position (std::map). The three models have shared positions
// that are seams (spot's UV atlas, the cube) and that are not (the torus's
// wrap-around, a few on the cube).
TEST(Lod, SeamVerticesAreThePositionsWhoseHeightsDiffer) {
    int flagged = 0, sharedNotSeam = 0;
    for (const Model& m : models()) {
        LodRun r = prepare(m, m.views[0]);
        AdaptiveResult a = tessellateAdaptive(*r.sd, r.ps.displacement(), r.cam, lod(2.0));
        const TessMesh& mesh = a.mesh;
        const Displacement disp = r.ps.displacement();
        const std::vector<uint8_t> seam = seamVertices(mesh, disp);
        ASSERT_EQ(seam.size(), mesh.numVertices());
        std::map<int32_t, std::pair<double, double>> range;
        std::map<int32_t, int> count;
        for (size_t i = 0; i < mesh.numVertices(); ++i) {
            const double h = disp.map->sample(mesh.UV[i].x, mesh.UV[i].y);
            auto [it, fresh] = range.try_emplace(mesh.posId[i], h, h);
            if (!fresh) it->second = {std::min(it->second.first, h), std::max(it->second.second, h)};
            ++count[mesh.posId[i]];
        }
        const double eps = 1e-4 * (disp.map->maxValue() - disp.map->minValue());
        int mismatches = 0;
        for (size_t i = 0; i < mesh.numVertices(); ++i) {
            const auto [lo, hi] = range[mesh.posId[i]];
            // The batch sampler agrees with sample() to rounding: a range
            // within 1e-9 of eps may go either way.
            if (std::abs((hi - lo) - eps) < 1e-9) continue;
            const bool expect = count[mesh.posId[i]] > 1 && hi - lo > eps;
            mismatches += (seam[i] != 0) != expect;
            flagged += seam[i] != 0;
            sharedNotSeam += count[mesh.posId[i]] > 1 && !expect;
        }
        EXPECT_EQ(mismatches, 0) << m.mesh;
    }
    EXPECT_GT(flagged, 100);
    EXPECT_GT(sharedNotSeam, 100);
}

TEST(Lod, FacesAtTheCapAreCounted) {
    LodRun r = prepare(models()[0], models()[0].views[1]);
    LodOptions o = lod(0.5);
    o.maxRate = 3;
    AdaptiveResult a = tessellateAdaptive(*r.sd, r.ps.displacement(), r.cam, o);
    EXPECT_GT(a.lod.facesAtMaxRate, 0);
    EXPECT_GT(a.error.maxPx, 0.5);
    for (int e : a.rates.edge) ASSERT_LE(e, 3);
}

TEST(Lod, DropModeOmitsCulledFaces) {
    LodRun r = prepare(models()[0], models()[0].views[2]);
    LodOptions reduce = lod(2.0), drop = lod(2.0);
    drop.cull = CullMode::Drop;
    AdaptiveResult a = tessellateAdaptive(*r.sd, r.ps.displacement(), r.cam, reduce);
    AdaptiveResult b = tessellateAdaptive(*r.sd, r.ps.displacement(), r.cam, drop);
    EXPECT_GT(b.lod.facesCulledFrustum, 0);
    EXPECT_LT(b.mesh.numTriangles(), a.mesh.numTriangles());
    for (int f = 0; f < r.sd->numFaces(); ++f)
        if (b.faceCulled[f]) {
            ASSERT_EQ(b.mesh.faceTriStart[f + 1], b.mesh.faceTriStart[f]);
        }
}

// The measurement's p99 is counted where the samples lie (kthSmallest over
// the per-face lists, no copy): the same value std::nth_element gives on
// their concatenation, for every face and for a mask, on a real model.
TEST(Lod, SummarizedP99IsTheOrderStatisticOfTheKeptSamples) {
    LodRun r = prepare(models()[1], models()[1].views[0]);
    LodOptions o = lod(1.0);
    o.measure = false;
    AdaptiveResult a = tessellateAdaptive(*r.sd, r.ps.displacement(), r.cam, o);
    const std::vector<uint8_t> seam = seamVertices(a.mesh, r.ps.displacement());
    const std::vector<uint32_t> off = faceEdgeOffsets(*r.sd);
    std::vector<FaceError> faces;
    std::vector<float> edges;
    std::vector<std::vector<float>> samples;
    measureFaces(*r.sd, r.ps.displacement(), r.cam, a.mesh, a.rates, seam, MeasureOptions{}, nullptr, faces, off,
                 edges, &samples);
    std::vector<uint8_t> odd(faces.size(), 0);
    for (size_t f = 1; f < odd.size(); f += 2) odd[f] = 1;
    for (const std::vector<uint8_t>& mask : {std::vector<uint8_t>{}, odd}) {
        std::vector<float> all;
        for (size_t f = 0; f < samples.size(); ++f)
            if (mask.empty() || mask[f]) all.insert(all.end(), samples[f].begin(), samples[f].end());
        ASSERT_GT(all.size(), 10000u);
        const size_t k = static_cast<size_t>(std::ceil(0.99 * all.size())) - 1;
        std::nth_element(all.begin(), all.begin() + k, all.end());
        EXPECT_EQ(summarize(faces, mask, &samples).p99Px, all[k]) << all.size() << " samples";
        EXPECT_LT(all[k], *std::max_element(all.begin(), all.end()));  // a p99, not the maximum
    }
}

// kthSmallest against std::nth_element, exactly, on values made to be
// awkward: ties, one value only, zeros of both signs, negatives,
// subnormals, infinities, every value in one counting bucket (the second
// pass decides), and parts of every size including empty ones.
TEST(OrderStat, KthSmallestIsNthElement) {
    std::mt19937 rng(7);
    auto check = [&](const std::vector<float>& values, const char* what) {
        // Random cuts into parts, some empty.
        std::vector<std::vector<float>> parts(1);
        for (float x : values) {
            while (rng() % 7 == 0) parts.emplace_back();
            parts.back().push_back(x);
        }
        auto forEach = [&](auto&& visit) {
            for (const std::vector<float>& p : parts) visit(std::span<const float>(p));
        };
        const size_t n = values.size();
        for (size_t k : {size_t(0), n - 1, n / 2, quantileRank(n, 0.99), size_t(rng() % n), size_t(rng() % n)}) {
            std::vector<float> v = values;
            std::nth_element(v.begin(), v.begin() + k, v.end());
            EXPECT_EQ(kthSmallest(forEach, k), v[k]) << what << ", k = " << k << " of " << n;
        }
    };
    std::uniform_real_distribution<float> u(0.f, 1000.f);
    std::vector<float> a(20000);
    for (float& x : a) x = u(rng);
    check(a, "uniform");
    for (float& x : a) x = static_cast<float>(rng() % 5) * 0.25f;
    check(a, "five values");
    check(std::vector<float>(777, 3.5f), "one value");
    for (float& x : a) x = 1.f + std::ldexp(static_cast<float>(rng() % 65536), -23);  // one bucket of keys
    check(a, "one bucket");
    for (float& x : a) {
        const float specials[] = {0.f, -0.f, -2.5f, 1e-42f, -1e-42f, INFINITY, -INFINITY, u(rng), -u(rng)};
        x = specials[rng() % 9];
    }
    check(a, "signs, subnormals, infinities");
    check({42.f}, "a single value");
    // Too few values: 0 rather than a read past the counts.
    EXPECT_EQ(kthSmallest([](auto&& visit) { visit(std::span<const float>()); }, 0), 0.f);
}

TEST(OrderStat, QuantileRankIsTheCeilingRank) {
    for (size_t n = 1; n < 5000; ++n) {
        const size_t want = std::min(n - 1, static_cast<size_t>(std::ceil(0.99 * n)) - 1);
        ASSERT_EQ(quantileRank(n, 0.99), want) << n;
    }
    EXPECT_EQ(quantileRank(1, 0.5), 0u);
    EXPECT_EQ(quantileRank(10, 1.0), 9u);
}

// Blocks fill to kBlock before the next begins; every value is visited once,
// in order.
TEST(OrderStat, FloatChunksKeepOrderAndBlockSize) {
    FloatChunks c;
    const size_t n = 2 * FloatChunks::kBlock + 1234;
    for (size_t i = 0; i < n; ++i) c.push_back(static_cast<float>(i % 100003));
    EXPECT_EQ(c.size(), n);
    size_t seen = 0, parts = 0;
    bool inOrder = true;
    c.forEachPart([&](std::span<const float> p) {
        EXPECT_EQ(p.size(), parts < 2 ? FloatChunks::kBlock : size_t(1234));
        for (float x : p) inOrder &= x == static_cast<float>(seen++ % 100003);
        ++parts;
    });
    EXPECT_EQ(parts, 3u);
    EXPECT_EQ(seen, n);
    EXPECT_TRUE(inOrder);
}

// The per-face errors a result reports (the viewer's error overlay) are the
// errors of the mesh it returns: measured again on that mesh -- with the
// full density after the verified rule, the estimate's sparse one after the
// preview -- every visible face's maximum comes out the same. The rule's
// loops measure only what a raise changed and skip measurements nothing
// reads; a pass skipped where its result is shown would fail here.
TEST(Lod, ReportedFaceErrorsAreThoseOfTheReturnedMesh) {
    for (int m : {0, 1})
        for (bool verified : {true, false}) {
            LodRun r = prepare(models()[m], models()[m].views[0]);
            SCOPED_TRACE(std::string(models()[m].mesh) + (verified ? " verified" : " preview"));
            LodOptions o = lod(1.0);
            o.measure = verified;
            o.maxIterations = 3;  // the loops run out: their last raise is what a skip would miss
            AdaptiveResult a = tessellateAdaptive(*r.sd, r.ps.displacement(), r.cam, o);
            MeasureOptions mo;
            if (!verified) {
                mo.minSubdiv = 3;
                mo.maxSubdiv = 6;
            }
            std::vector<float> faceMax;
            measureError(*r.sd, r.ps.displacement(), r.cam, a.mesh, a.rates, mo, &faceMax);
            ASSERT_EQ(a.faceErrorPx.size(), faceMax.size());
            int compared = 0, stale = 0;
            for (size_t f = 0; f < faceMax.size(); ++f) {
                if (a.faceCulled[f] || a.mesh.faceTriStart[f + 1] == a.mesh.faceTriStart[f]) continue;
                ++compared;
                stale += a.faceErrorPx[f] != faceMax[f];
            }
            EXPECT_GT(compared, 100);
            EXPECT_EQ(stale, 0) << "of " << compared << " faces";
        }
}

// A refinement whose next rates would not fit in LodOptions::memoryLimitBytes
// stops there, with the rates undone: the mesh is the one-shot tessellation
// of the returned rates, within the limit, and its reported errors are its
// own (the rule used to pass the Tessellator's check on its meshes alone and
// be killed by the kernel, its sample errors taking as much again).
TEST(Lod, MemoryLimitStopsTheRefinementWithConsistentResults) {
    LodRun r = prepare(models()[0], models()[0].views[0]);
    const Displacement disp = r.ps.displacement();
    LodOptions o = lod(0.25);
    const AdaptiveResult full = tessellateAdaptive(*r.sd, disp, r.cam, o);
    EXPECT_FALSE(full.lod.memoryLimited);
    EXPECT_TRUE(memoryLimitWarning(full, o.tolerancePx).empty());
    // What the rule's check counts for a mesh (tessellate.cpp, lod.cpp): the
    // streams, 1.5 times the cached points and facets, the sample errors.
    auto need = [](const TessMesh& m) {
        return m.numVertices() * (TessMesh::kBytesPerVertex + 1.5 * 88) +
               m.numTriangles() * (2.5 * 12 + measureBytesPerTriangle());
    };
    o.memoryLimitBytes = static_cast<uint64_t>(need(full.mesh) / 4);
    const AdaptiveResult cut = tessellateAdaptive(*r.sd, disp, r.cam, o);
    ASSERT_TRUE(cut.lod.memoryLimited);
    EXPECT_NE(cut.lod.memoryMessage.find("of memory allowed"), std::string::npos) << cut.lod.memoryMessage;
    const std::string w = memoryLimitWarning(cut, o.tolerancePx);
    EXPECT_EQ(w.rfind("refinement stopped at " + std::to_string(cut.mesh.numVertices()) + " vertices, short of the 0.25 px", 0), 0u) << w;
    EXPECT_GT(cut.mesh.numVertices(), 0u);
    EXPECT_LT(cut.mesh.numVertices(), full.mesh.numVertices());
    EXPECT_LE(need(cut.mesh), static_cast<double>(o.memoryLimitBytes));
    // The mesh is that of the rates returned.
    const TessMesh fresh = tessellate(*r.sd, cut.rates, disp);
    ASSERT_EQ(fresh.numVertices(), cut.mesh.numVertices());
    EXPECT_EQ(fresh.indices, cut.mesh.indices);
    EXPECT_EQ(0, std::memcmp(fresh.P.data(), cut.mesh.P.data(), fresh.P.size() * sizeof(fresh.P[0])));
    // ... and the errors reported are that mesh's.
    std::vector<float> faceMax;
    const ErrorStats e = measureError(*r.sd, disp, r.cam, cut.mesh, cut.rates, MeasureOptions{}, &faceMax);
    EXPECT_EQ(e.maxPx, cut.error.maxPx);
    int stale = 0;
    for (size_t f = 0; f < faceMax.size(); ++f) stale += !cut.faceCulled[f] && cut.faceErrorPx[f] != faceMax[f];
    EXPECT_EQ(stale, 0);
    EXPECT_GT(cut.error.maxPx, o.tolerancePx);  // it stopped short
}

// Under displacement an infinitely sharp crease tears the exact surface (the
// normal jumps, the shared vertex follows one side), so no rate meets the
// tolerance beside it: such faces stop being raised once two raises in a row
// did not pay, and are counted; the others over the tolerance are counted
// by their reason, and the counts add up to the faces over it.
TEST(Lod, FacesBesideATearStopBeingRaisedAndAreCounted) {
    const auto pfm = std::filesystem::temp_directory_path() / "subdisp_one.pfm";
    {
        std::ofstream f(pfm, std::ios::binary);
        const float one = 1.0f;
        f << "Pf\n1 1\n-1.0\n";
        f.write(reinterpret_cast<const char*>(&one), sizeof one);
    }
    // A scene at 320 x 180, its patches and camera.
    auto setUp = [](const Scene& s, glm::dvec3 eye, glm::dvec3 target) {
        auto ps = prepareScene(s);
        EXPECT_TRUE(ps.ok()) << (ps.ok() ? "" : ps.error().message);
        LodRun run{std::move(ps.value()), nullptr, {}};
        run.sd = run.ps.patches(autoPatchLevel(*run.ps.subdivision)).value();
        run.cam = Camera::make(eye, target, {0, 1, 0}, 40, 320, 180).value();
        return run;
    };
    Scene s;
    s.mesh = std::string(SUBDISP_MODELS) + "/opensubdiv/catmark_single_crease.obj";
    s.height.map = pfm.string();
    s.height.scale = 0.02;
    const LodRun crease = setUp(s, {1.5, 2, 2.5}, {0, 0, 0});
    const Subdivision& sd = *crease.sd;
    const Camera& cam = crease.cam;
    const AdaptiveResult r = tessellateAdaptive(sd, crease.ps.displacement(), cam, lod(1.0));
    EXPECT_GT(r.lod.facesNotConverging, 0);
    std::vector<float> faceMax;
    (void)measureError(sd, crease.ps.displacement(), cam, r.mesh, r.rates, MeasureOptions{}, &faceMax);
    const Far::TopologyLevel& L = sd.base();
    int over = 0, besideTear = 0;
    for (int f = 0; f < sd.numFaces(); ++f) {
        if (r.faceCulled[f] || !(faceMax[f] > 1.0)) continue;
        ++over;
        bool tear = false;
        for (int e : L.GetFaceEdges(f)) tear |= L.GetEdgeSharpness(e) >= 10.0f && !L.IsEdgeBoundary(e);
        besideTear += tear;
    }
    EXPECT_EQ(over, r.lod.facesAtMaxRate + r.lod.facesNotConverging + r.lod.facesOverAtPassLimit);
    EXPECT_GE(besideTear, r.lod.facesNotConverging);  // only faces beside the crease stall
    const std::string w = toleranceWarning(r, 1.0);
    EXPECT_NE(w.find(std::to_string(r.lod.facesNotConverging) + " patches whose error stopped falling"), std::string::npos) << w;
    // An open plate has infinitely sharp boundary corners (Sdc's), but no
    // tear: none of its faces is taken for one.
    {
        Scene plate;
        const auto obj = std::filesystem::temp_directory_path() / "subdisp_plate.obj";
        std::ofstream(obj) << "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\nv 0 2 0\nv 1 2 0\nv 2 2 0\n"
                              "vt 0 0\nvt .5 0\nvt 1 0\nvt 0 .5\nvt .5 .5\nvt 1 .5\nvt 0 1\nvt .5 1\nvt 1 1\n"
                              "f 1/1 2/2 5/5 4/4\nf 2/2 3/3 6/6 5/5\nf 4/4 5/5 8/8 7/7\nf 5/5 6/6 9/9 8/8\n";
        plate.mesh = obj.string();
        plate.height.map = std::string(SUBDISP_MODELS) + kRock;
        plate.height.scale = 0.05;
        plate.height.midlevel = 0.5;
        const LodRun p = setUp(plate, {1, 1, 2.5}, {1, 1, 0});
        EXPECT_EQ(tessellateAdaptive(*p.sd, p.ps.displacement(), p.cam, lod(1.0)).lod.facesNotConverging, 0);
    }
    // Without displacement nothing tears and the tolerance is met.
    const AdaptiveResult flat = tessellateAdaptive(sd, Displacement{}, cam, lod(1.0));
    EXPECT_EQ(flat.lod.facesNotConverging, 0);
    EXPECT_LE(flat.error.maxPx, 1.0);
    EXPECT_TRUE(toleranceWarning(flat, 1.0).empty());
}
