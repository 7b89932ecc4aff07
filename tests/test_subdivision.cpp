// Bfr limit surfaces against an independent computation: Far uniform
// refinement + PrimvarRefiner::Limit (limit masks at refined vertices).
#include <cmath>

#include <opensubdiv/far/primvarRefiner.h>

#include "core/tessellate.h"
#include "test_support.h"

using namespace subdisp;

namespace {

using test::V3;

struct FarLimit {
    std::vector<glm::dvec3> P, N;
    std::vector<bool> smooth;  // interior vertex with the smooth rule: the normal is unique
};

// Limit positions and normals of all level-L vertices, by Far.
FarLimit farLimit(const ControlMesh& mesh, int level) {
    auto refinerR = createRefiner(mesh);
    EXPECT_TRUE(refinerR.ok());
    Far::TopologyRefiner& refiner = *refinerR.value();
    Far::TopologyRefiner::UniformOptions uo(level);
    uo.fullTopologyInLastLevel = true;
    refiner.RefineUniform(uo);
    std::vector<V3> verts(refiner.GetNumVerticesTotal());
    for (int i = 0; i < mesh.numVertices(); ++i)
        for (int k = 0; k < 3; ++k) verts[i].v[k] = mesh.positions[i][k];
    Far::PrimvarRefinerReal<double> pr(refiner);
    V3* src = verts.data();
    for (int l = 1; l <= level; ++l) {
        V3* dst = src + refiner.GetLevel(l - 1).GetNumVertices();
        pr.Interpolate(l, src, dst);
        src = dst;
    }
    int n = refiner.GetLevel(level).GetNumVertices();
    std::vector<V3> lim(n), t1(n), t2(n);
    pr.Limit(src, lim, t1, t2);
    FarLimit out;
    const Far::TopologyLevel& last = refiner.GetLevel(level);
    for (int i = 0; i < n; ++i) {
        out.smooth.push_back(!last.IsVertexBoundary(i) && !last.IsVertexNonManifold(i) &&
                             last.GetVertexRule(i) == OpenSubdiv::Sdc::Crease::RULE_SMOOTH);
        out.P.push_back(lim[i].xyz());
        glm::dvec3 c = glm::cross(t1[i].xyz(), t2[i].xyz());
        out.N.push_back(glm::length(c) > 0 ? glm::normalize(c) : glm::dvec3(0));
    }
    return out;
}

struct Case {
    const char* path;
    int level;
    double relTol;
};

class BfrVsFar : public ::testing::TestWithParam<Case> {};

struct Divergence {
    double position = 0, normal = 0;  // worst, relative to the diagonal / as |dn|
    int unmatched = 0;
};

Divergence compare(const Case& c) {
    ControlMesh mesh = test::loadMesh(std::string(SUBDISP_MODELS "/") + c.path);
    auto sd = test::makeSubdivision(mesh);
    EXPECT_TRUE(sd);
    if (!sd) return {1e300, 1e300, 1};
    TessMesh tm = tessellate(*sd, uniformRates(*sd, 1 << c.level), Displacement{});
    FarLimit far = farLimit(mesh, c.level);
    double diag = bounds(mesh).diagonal();
    double tol = c.relTol * diag;
    test::PointGrid grid(tm.P, std::max(tol * 50, diag * 1e-3));
    // Every refined vertex of Far's level L is a point of the rate-2^L
    // tessellation (quads: the grid points; n-gons: sub-face grid points).
    double worst = 0, worstN = 0;
    int matched = 0;
    for (size_t i = 0; i < far.P.size(); ++i) {
        int j = -1;
        double d = grid.nearest(far.P[i], &j);
        worst = std::max(worst, d);
        if (d <= tol && j >= 0) {
            ++matched;
            if (far.smooth[i] && glm::length(far.N[i]) > 0) worstN = std::max(worstN, glm::length(glm::dvec3(tm.N[j]) - far.N[i]));
        }
    }
    EXPECT_EQ(tm.numPositions, static_cast<int32_t>(far.P.size())) << c.path;
    return {worst / diag, worstN, static_cast<int>(far.P.size()) - matched};
}

}  // namespace

TEST_P(BfrVsFar, LimitPositionsAndNormalsAgreeAtSharedPoints) {
    const Case c = GetParam();
    Divergence d = compare(c);
    EXPECT_EQ(d.unmatched, 0) << c.path << ": worst distance " << d.position << " of diagonal";
    EXPECT_LE(d.position, c.relTol) << c.path;
    // Normals: Far's limit tangents are exact; Bfr's Gregory patches at
    // extraordinary vertices are approximations (kApproxLevelSmooth).
    EXPECT_LE(d.normal, 2.5e-3) << c.path << " normals";
}

// Cases where Bfr (OpenSubdiv 3.5.0) and Far disagree by more than the
// tolerance above. They are kept as tests with their measured bound so a
// change in either direction is noticed; docs/hard_cases.md explains them.
TEST(BfrVsFarKnown, DivergencesStayBounded) {
    // Dart vertex next to infinitely sharp creases: 9.8e-5 of the diagonal.
    // Bounds on both sides: a fix in either library shows as a value below
    // the lower one, comparing the wrong points as a value far off.
    Divergence dart = compare({"opensubdiv/catmark_inf_crease0.obj", 3, 1e-3});
    EXPECT_EQ(dart.unmatched, 0);
    EXPECT_GE(dart.position, 5e-5);
    EXPECT_LE(dart.position, 1.5e-4);
    // Semi-sharp creases (0.1 and 5) at cube corners: positions exact, normals 6.1e-3.
    Divergence semi = compare({"opensubdiv/catmark_cube_creases1.obj", 5, 1e-5});
    EXPECT_EQ(semi.unmatched, 0);
    EXPECT_LE(semi.position, 1e-5);
    EXPECT_GE(semi.normal, 3e-3);
    EXPECT_LE(semi.normal, 1e-2);
}

INSTANTIATE_TEST_SUITE_P(Models, BfrVsFar,
                         ::testing::Values(Case{"opensubdiv/catmark_cube.obj", 3, 1e-5},
                                           Case{"opensubdiv/catmark_torus.obj", 3, 1e-5},
                                           Case{"spot/spot_control_mesh.obj", 2, 1e-5},
                                           // Semi-sharp creases: Far's limit masks are exact only once
                                           // the sharpness has decayed (level >= sharpness).
                                           Case{"opensubdiv/catmark_cube_creases0.obj", 3, 1e-5},

                                           Case{"opensubdiv/catmark_torus_creases0.obj", 5, 1e-5},
                                           Case{"opensubdiv/catmark_smoothtris0.obj", 3, 1e-5},
                                           Case{"opensubdiv/catmark_nonquads.obj", 2, 1e-5},
                                           Case{"opensubdiv/catmark_pole64.obj", 2, 1e-5},
                                           Case{"opensubdiv/catmark_car.obj", 1, 1e-3}),
                         [](const auto& pinfo) {
                             std::string s = pinfo.param.path;
                             s = s.substr(s.find('/') + 1);
                             s = s.substr(0, s.find('.'));
                             return s;
                         });

TEST(Subdivision, TopologySummaryOfRealShapes) {
    auto sd = test::makeSubdivision(test::loadMesh(SUBDISP_MODELS "/opensubdiv/catmark_nonman_edges.obj"));
    ASSERT_TRUE(sd);
    EXPECT_GT(sd->summary().nonManifoldEdges, 0);
    auto hole = test::makeSubdivision(test::loadMesh(SUBDISP_MODELS "/opensubdiv/catmark_hole_test1.obj"));
    ASSERT_TRUE(hole);
    EXPECT_EQ(hole->summary().holes, 1);
    EXPECT_FALSE(hole->faceHasLimit(1));
    auto cube = test::makeSubdivision(test::loadMesh(SUBDISP_MODELS "/opensubdiv/catmark_cube.obj"));
    ASSERT_TRUE(cube);
    EXPECT_EQ(cube->summary().boundaryEdges, 0);
    EXPECT_GT(cube->summary().uvSeamEdges, 0);
}

TEST(Subdivision, DegenerateNormalFallbackIsUnitAndFinite) {
    // Du = 0 at the sample: the Taylor fallback must give the direction of
    // (Duu x Dv + ...), never NaN.
    LimitSample s{};
    s.Du = {0, 0, 0};
    s.Dv = {0, 1, 0};
    s.Duu = {1, 0, 0};
    Bfr::Parameterization quad(OpenSubdiv::Sdc::SCHEME_CATMARK, 4);
    glm::dvec3 n = limitNormal(s, quad, 0.0, 0.0);
    EXPECT_NEAR(glm::length(n), 1.0, 1e-12);
    EXPECT_NEAR(n.z, 1.0, 1e-12);  // (1,0,0) x (0,1,0)
    LimitSample z{};
    glm::dvec3 m = limitNormal(z, quad, 0.3, 0.3);
    EXPECT_NEAR(glm::length(m), 1.0, 1e-12);
}

// A refined cage describes the same limit surface: evaluating refined face f
// at (u,v) and its base face at toBaseParam(f,(u,v)) gives the same point.
TEST(Subdivision, RefinedCageMapsBackToTheSameSurface) {
    struct C { const char* path; int level; double tol; };
    for (C c : {C{"/opensubdiv/catmark_torus.obj", 2, 1e-12}, C{"/spot/spot_control_mesh.obj", 1, 1e-4},
                C{"/opensubdiv/catmark_nonquads.obj", 2, 1e-4}, C{"/opensubdiv/catmark_cube_creases0.obj", 2, 1e-4},
                C{"/opensubdiv/catmark_hole_test1.obj", 1, 1e-4}}) {
        ControlMesh m = test::loadMesh(std::string(SUBDISP_MODELS) + c.path);
        auto base = test::makeSubdivision(m);
        ASSERT_TRUE(base);
        auto ref = Subdivision::refined(*base, c.level);
        ASSERT_TRUE(ref.ok()) << ref.error().message;
        const Subdivision& R = *ref.value();
        EXPECT_EQ(R.numBaseFaces(), base->numFaces());
        FaceEvaluator er(R), eb(*base);
        double diag = bounds(m).diagonal(), worst = 0, worstUV = 0;
        for (int f = 0; f < R.numFaces(); ++f) {
            if (!er.bind(f)) continue;
            ASSERT_TRUE(eb.bind(R.baseFaceOf(f))) << c.path << " face " << f;
            for (double u : {0.1, 0.5, 0.9})
                for (double v : {0.2, 0.7}) {
                    if (er.parameterization().GetType() == Bfr::Parameterization::TRI && u + v > 1) continue;
                    LimitSample a, b;
                    er.evaluate(u, v, a, false);
                    glm::dvec2 bu = R.toBaseParam(f, {u, v});
                    eb.evaluate(bu.x, bu.y, b, false);
                    worst = std::max(worst, glm::length(a.P - b.P) / diag);
                    if (m.hasUVs()) worstUV = std::max(worstUV, glm::length(a.uv - b.uv));
                }
        }
        // Exact where Bfr's patches are exact (regular regions, the torus);
        // around extraordinary vertices both cages carry Gregory
        // approximations of different depth.
        EXPECT_LE(worst, c.tol) << c.path;
        EXPECT_LE(worstUV, 1e-3) << c.path;
    }
}

// The approximation level: out of range is an error, a refined cage keeps its
// base's unless told otherwise, and raising it moves the two cages' surfaces
// together around extraordinary vertices (each is Bfr's approximation of
// the same limit, of different depth: at a high level both are the limit).
TEST(Subdivision, HigherApproximationLevelsMeetOnTheLimit) {
    ControlMesh m = test::loadMesh(SUBDISP_MODELS "/spot/spot_control_mesh.obj");
    for (int bad : {-1, Subdivision::kApproxLevelMax + 1}) {
        auto r = Subdivision::create(m, nullptr, bad);
        ASSERT_FALSE(r.ok()) << bad;
        EXPECT_NE(r.error().message.find("approximation level " + std::to_string(bad) + " is out of range (0..10)"),
                  std::string::npos)
            << r.error().message;
    }
    auto worstAt = [&](int approx) {
        auto base = Subdivision::create(m, nullptr, approx);
        EXPECT_TRUE(base.ok());
        auto ref = Subdivision::refined(*base.value(), 1);
        EXPECT_TRUE(ref.ok());
        const Subdivision& B = *base.value();
        const Subdivision& R = *ref.value();
        EXPECT_EQ(B.approxLevelSmooth(), approx);
        EXPECT_EQ(R.approxLevelSmooth(), approx);  // inherited
        FaceEvaluator er(R), eb(B);
        double worst = 0;
        for (int f = 0; f < R.numFaces(); ++f) {
            if (!er.bind(f) || !eb.bind(R.baseFaceOf(f))) continue;
            // (1e-3 of a refined face is inside the region Bfr approximates
            // at level 8, about 2^-8 of a base face next to the vertex.)
            for (double u : {1e-3, 0.05, 0.3, 0.5})
                for (double v : {1e-3, 0.05, 0.3, 0.5}) {
                    LimitSample a, b;
                    er.evaluate(u, v, a, false);
                    glm::dvec2 bu = R.toBaseParam(f, {u, v});
                    eb.evaluate(bu.x, bu.y, b, false);
                    worst = std::max(worst, glm::length(a.P - b.P));
                }
        }
        return worst / bounds(m).diagonal();
    };
    const double w4 = worstAt(Subdivision::kApproxLevelSmooth), w6 = worstAt(6),
                 wExact = worstAt(Subdivision::kApproxLevelExact);
    std::printf("refined vs base cage, worst distance / diagonal: level 4 %.3g, 6 %.3g, %d %.3g\n", w4, w6,
                Subdivision::kApproxLevelExact, wExact);
    // Measured: 6.7e-4 at level 4, 2.3e-5 at 6, 7.3e-7 at 10 (the worst
    // point 1e-3 from an extraordinary vertex). Before create() raised the
    // sharp level with the smooth one, 8 and 10 gave 6's 2.3e-5: Bfr
    // refines to the sharp level (6) first and uses the smooth level only
    // below it.
    EXPECT_GT(w4, 1e-4);        // the approximation shows at the tessellator's level
    EXPECT_LT(w6, w4 / 10);
    EXPECT_LT(wExact, w6 / 10);  // and goes at the reference's (it stopped at 6)
    auto over = Subdivision::refined(*test::makeSubdivision(m), 1, 6);
    ASSERT_TRUE(over.ok());
    EXPECT_EQ(over.value()->approxLevelSmooth(), 6);  // given explicitly
}

// The batch kernels (FaceEvaluator::evaluateBatch, and evaluatePositionBatch
// for the error measurement) against Bfr's general evaluation, every
// derivative, with the points in the orders a
// tessellation gives them: a row of equal v, a column (v changing at every
// point, as on a face's u = 0 and u = 1 edges), single points between rows
// and an irregular scatter -- 64 points, one full batch, then the same
// batch's first 13 (a partial one). The kernels keep no state between
// points, so each point must agree on its own, to the tolerances of the
// scalar kernels' test below.
TEST(Subdivision, BatchKernelsAgreeWithBfrInAnyOrderOfPoints) {
    std::vector<double> us, vs;
    for (int i = 1; i < 9; ++i) us.push_back(i / 9.0), vs.push_back(4 / 9.0);           // a row
    for (int j = 0; j <= 8; ++j) us.push_back(0.0), vs.push_back(j / 8.0);             // the u = 0 edge
    for (int j = 0; j <= 8; ++j) us.push_back(1.0), vs.push_back(1.0 - j / 8.0);       // the u = 1 edge
    for (int k = 0; k < 6; ++k) us.push_back(0.5), vs.push_back(0.1 + 0.13 * k);      // singles
    while (us.size() < static_cast<size_t>(LimitBatch::kMax)) {                         // a scatter
        const double k = static_cast<double>(us.size());
        us.push_back(std::fmod(0.618034 * k, 1.0));
        vs.push_back(std::fmod(0.414214 * k + 0.05, 1.0));
    }
    int bsplinePositions = 0, bsplineUVs = 0;
    for (const char* path : {"/opensubdiv/catmark_torus.obj", "/spot/spot_control_mesh.obj",
                             "/opensubdiv/catmark_fvar_bound1.obj"}) {
        ControlMesh m = test::loadMesh(std::string(SUBDISP_MODELS) + path);
        auto base = test::makeSubdivision(m);
        ASSERT_TRUE(base) << path;
        auto fast = Subdivision::refined(*base, 1), slow = Subdivision::refined(*base, 1);
        ASSERT_TRUE(fast.ok() && slow.ok()) << path;
        slow.value()->setFastEvaluation(false);
        FaceEvaluator a(*fast.value()), b(*slow.value());
        for (int f = 0; f < fast.value()->numFaces(); ++f) {
            if (!a.bind(f) || !b.bind(f)) continue;
            if (a.parameterization().GetType() != Bfr::Parameterization::QUAD) continue;
            bsplinePositions += a.positionKernel() == 1;
            bsplineUVs += a.uvKernel() == 1;
            glm::dvec3 lo, hi;
            a.controlBounds(lo, hi);
            const double size = std::max(1e-300, glm::length(hi - lo));
            for (int n : {LimitBatch::kMax, 13}) {
                LimitBatch got;
                a.evaluateBatch(us.data(), vs.data(), n, got);
                for (int k = 0; k < n; ++k) {
                    LimitSample want;
                    b.evaluate(us[k], vs[k], want, true);
                    const glm::dvec3* w[] = {&want.P, &want.Du, &want.Dv, &want.Duu, &want.Duv, &want.Dvv};
                    const double(*g[])[LimitBatch::kMax] = {got.P, got.Du, got.Dv, got.Duu, got.Duv, got.Dvv};
                    for (int q = 0; q < 6; ++q) {
                        const glm::dvec3 d = glm::dvec3(g[q][0][k], g[q][1][k], g[q][2][k]) - *w[q];
                        ASSERT_LT(glm::length(d), 1e-11 * 64 * size)
                            << path << " face " << f << " point " << k << " of " << n << " quantity " << q;
                    }
                    const glm::dvec2* wt[] = {&want.uv, &want.uvDu, &want.uvDv};
                    const double(*gt[])[LimitBatch::kMax] = {got.uv, got.uvDu, got.uvDv};
                    for (int q = 0; q < 3; ++q) {
                        const glm::dvec2 d = glm::dvec2(gt[q][0][k], gt[q][1][k]) - *wt[q];
                        ASSERT_LT(glm::length(d), 1e-11) << path << " face " << f << " point " << k << " UV " << q;
                    }
                }
                // The measurement's kernels (P, Du, Dv and the UV value).
                PositionBatch pos;
                a.evaluatePositionBatch(us.data(), vs.data(), n, pos);
                for (int k = 0; k < n; ++k) {
                    LimitSample want;
                    b.evaluate(us[k], vs[k], want, false);
                    const glm::dvec3* w[] = {&want.P, &want.Du, &want.Dv};
                    const double(*g[])[PositionBatch::kMax] = {pos.P, pos.Du, pos.Dv};
                    for (int q = 0; q < 3; ++q) {
                        const glm::dvec3 d = glm::dvec3(g[q][0][k], g[q][1][k], g[q][2][k]) - *w[q];
                        ASSERT_LT(glm::length(d), 1e-11 * 64 * size)
                            << path << " face " << f << " point " << k << " of " << n << " position batch " << q;
                    }
                    ASSERT_LT(glm::length(glm::dvec2(pos.uv[0][k], pos.uv[1][k]) - want.uv), 1e-11)
                        << path << " face " << f << " point " << k << " position batch UV";
                }
            }
        }
    }
    EXPECT_GT(bsplinePositions, 500);  // both B-spline kernels were exercised
    EXPECT_GT(bsplineUVs, 100);
}

// subdisp's own patch kernels (bicubic B-spline, bilinear, affine UV grid)
// against Bfr's general evaluation of the same faces: every derivative, on
// a grid of points, to 64e-11 of the patch size (1e-11 for UVs). Each kernel
// must be used: the bilinear one by the bilinear scheme (positions) and by
// linear face-varying interpolation (UVs), the last two meshes.
TEST(Subdivision, FastKernelsAgreeWithBfr) {
    int used[4][2] = {};  // [kind][0 = positions, 1 = UVs]
    int fitted = 0;       // regular patches whose B-spline points were fitted from Bfr
    for (std::string path : {"/opensubdiv/catmark_torus.obj", "/spot/spot_control_mesh.obj",
                             "/opensubdiv/catmark_fvar_bound1.obj", "/opensubdiv/catmark_cube.obj",
                             "/opensubdiv/catmark_cube.obj bilinear", "/spot/spot_control_mesh.obj fvar-linear"}) {
        const size_t sp = path.find(' ');
        const std::string variant = sp == std::string::npos ? "" : path.substr(sp + 1);
        path = path.substr(0, sp);
        ControlMesh m = test::loadMesh(std::string(SUBDISP_MODELS) + path);
        if (variant == "bilinear") m.scheme = Scheme::Bilinear;
        if (variant == "fvar-linear") m.fvarInterp = FVarInterp::All;
        auto base = test::makeSubdivision(m);
        ASSERT_TRUE(base);
        for (int level : {1, 2}) {
            auto fast = Subdivision::refined(*base, level);
            auto slow = Subdivision::refined(*base, level);
            ASSERT_TRUE(fast.ok() && slow.ok());
            slow.value()->setFastEvaluation(false);
            FaceEvaluator a(*fast.value()), b(*slow.value());
            for (int f = 0; f < fast.value()->numFaces(); ++f) {
                if (!a.bind(f) || !b.bind(f)) continue;
                ASSERT_EQ(b.positionKernel(), 0);
                used[a.positionKernel()][0]++;
                used[a.uvKernel()][1]++;
                fitted += a.positionsFitted() + a.uvsFitted();
                if (a.isRegular()) {  // bicubic, or bilinear under the bilinear scheme
                    EXPECT_EQ(a.positionKernel(), variant == "bilinear" ? 2 : 1) << path << " face " << f;
                }
                if (a.positionsFitted()) {  // the fitted points' bounds hold the surface
                    glm::dvec3 lo, hi;
                    a.controlBounds(lo, hi);
                    for (double u : {0.0, 0.3, 1.0})
                        for (double v : {0.0, 0.6, 1.0}) {
                            LimitSample x;
                            a.evaluate(u, v, x, false);
                            for (int c = 0; c < 3; ++c) {
                                EXPECT_GE(x.P[c], lo[c] - 1e-12);
                                EXPECT_LE(x.P[c], hi[c] + 1e-12);
                            }
                        }
                }
                glm::dvec3 lo, hi;
                a.controlBounds(lo, hi);
                const double size = std::max(1e-300, glm::length(hi - lo));
                for (double u = 0; u <= 1.0; u += 0.125)
                    for (double v = 0; v <= 1.0; v += 0.125) {
                        if (a.parameterization().GetType() != Bfr::Parameterization::QUAD && u + v > 1) continue;
                        LimitSample x, y;
                        a.evaluate(u, v, x, true);
                        b.evaluate(u, v, y, true);
                        const glm::dvec3 dp[] = {x.P - y.P, x.Du - y.Du, x.Dv - y.Dv, x.Duu - y.Duu, x.Duv - y.Duv, x.Dvv - y.Dvv};
                        for (const glm::dvec3& d : dp) ASSERT_LT(glm::length(d), 1e-11 * 64 * size) << path << " face " << f;
                        const glm::dvec2 dt[] = {x.uv - y.uv, x.uvDu - y.uvDu, x.uvDv - y.uvDv};
                        for (const glm::dvec2& d : dt) ASSERT_LT(glm::length(d), 1e-11) << path << " face " << f << " UV";
                    }
            }
        }
    }
    EXPECT_GT(used[1][0], 1000);  // B-spline positions
    EXPECT_GT(used[1][1], 100);   // B-spline UVs
    EXPECT_GT(used[3][1], 100);   // affine UV grids
    EXPECT_GT(used[2][0], 100);   // bilinear positions (the bilinear scheme)
    EXPECT_GT(used[2][1], 100);   // bilinear UVs (linear face-varying interpolation)
    EXPECT_GT(used[0][0], 10);    // Bfr's general path (extraordinary faces)
    // Regular patches at a boundary (Bfr folds the missing rows into its
    // basis, so its 16 points are not the plain bicubic) fail the check in
    // bind() on Bfr's points and get fitted ones, which agree on the grids
    // above.
    EXPECT_GT(fitted, 50);
    std::printf("kernels: positions bspline %d bilinear %d bfr %d; UVs bspline %d bilinear %d affine %d bfr %d\n",
                used[1][0], used[2][0], used[0][0], used[1][1], used[2][1], used[3][1], used[0][1]);
}

// A vertex of very high valence, or a very large face, is said to be slow
// before the wait (OpenSubdiv's irregular patches there cost O(n^3) to set
// up: 2,000 faces around one vertex took a minute with no word; found by
// the thirteenth session's audit), and a mesh below the threshold is not.
TEST(Subdivision, VerySlowPolesAndFacesAreWarnedAbout) {
    auto fan = [](int n) {  // n triangles around vertex 0, an open fan
        ControlMesh m;
        m.positions.push_back({0, 0, 0});
        for (int i = 0; i < n; ++i) {
            const double a = 2 * M_PI * i / n;
            m.positions.push_back({std::cos(a), std::sin(a), 0});
        }
        for (int i = 0; i + 1 < n; ++i) {
            m.faceSizes.push_back(3);
            m.faceVerts.insert(m.faceVerts.end(), {0, i + 1, i + 2});
        }
        return m;
    };
    auto ngon = [](int n) {
        ControlMesh m;
        for (int i = 0; i < n; ++i) {
            const double a = 2 * M_PI * i / n;
            m.positions.push_back({std::cos(a), std::sin(a), 0});
            m.faceVerts.push_back(i);
        }
        m.faceSizes.push_back(n);
        return m;
    };
    auto warned = [](const ControlMesh& m, const std::string& what) {
        std::vector<std::string> w;
        auto sd = Subdivision::create(m, &w);
        EXPECT_TRUE(sd.ok());
        for (const std::string& line : w)
            if (line.find(what) != std::string::npos && line.find("growing with the cube") != std::string::npos)
                return true;
        return false;
    };
    const int slow = Subdivision::kSlowValence;
    EXPECT_TRUE(warned(fan(slow + 10), "a vertex with " + std::to_string(slow + 10) + " edges"));
    EXPECT_FALSE(warned(fan(slow - 10), "edges"));
    EXPECT_TRUE(warned(ngon(slow + 1), "a face of " + std::to_string(slow + 1) + " sides"));
    EXPECT_FALSE(warned(ngon(slow), "sides"));
}
