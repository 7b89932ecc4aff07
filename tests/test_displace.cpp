// Height maps, displacement, analytic normals and tangent frames.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <tuple>

#include "core/displace.h"
#include "core/image.h"
#include "core/pipeline.h"
#include "core/tessellate.h"
#include "test_support.h"

using namespace subdisp;

namespace {

HeightMap sineMap(int w, int h) {
    std::vector<float> v(static_cast<size_t>(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            v[static_cast<size_t>(y) * w + x] =
                static_cast<float>(0.5 + 0.25 * std::sin(2 * M_PI * 3 * (x + 0.5) / w) * std::cos(2 * M_PI * 2 * (y + 0.5) / h));
    return HeightMap::fromValues(w, h, std::move(v));
}

HeightMap rockMap() {
    auto img = loadImage(SUBDISP_MODELS "/textures/rocks011/Rocks011_1K-JPG_Displacement.jpg");
    EXPECT_TRUE(img.ok());
    auto hm = HeightMap::fromImage(img.value());
    EXPECT_TRUE(hm.ok());
    return std::move(hm.value());
}

}  // namespace

TEST(HeightMap, BilinearHitsTexelCentresAndWraps) {
    HeightMap m = HeightMap::fromValues(4, 2, {0, 1, 2, 3, 10, 11, 12, 13});
    EXPECT_DOUBLE_EQ(m.sample(0.125, 0.25), 0.0);   // texel (0,0), bottom row
    EXPECT_DOUBLE_EQ(m.sample(0.375, 0.75), 11.0);  // texel (1,1)
    EXPECT_DOUBLE_EQ(m.sample(0.25, 0.25), 0.5);    // halfway between (0,0) and (1,0)
    EXPECT_DOUBLE_EQ(m.sample(1.125, 0.25), 0.0);   // repeat
    EXPECT_DOUBLE_EQ(m.sample(0.0, 0.25), 1.5);     // between texel 3 and texel 0 across the wrap
    HeightMap c = HeightMap::fromValues(4, 2, {0, 1, 2, 3, 10, 11, 12, 13}, Wrap::Clamp);
    EXPECT_DOUBLE_EQ(c.sample(0.0, 0.25), 0.0);
    EXPECT_DOUBLE_EQ(c.sample(-5.0, 9.0), 10.0);
    EXPECT_EQ(m.minValue(), 0.0);
    EXPECT_EQ(m.maxValue(), 13.0);
}

TEST(HeightMap, GradientMatchesFiniteDifferences) {
    HeightMap m = rockMap();
    for (double s : {0.1234, 0.5678, 0.9012})
        for (double t : {0.2345, 0.6789}) {
            HeightSample g = m.sampleGrad(s, t);
            double h = 1e-7;
            double fs = (m.sample(s + h, t) - m.sample(s - h, t)) / (2 * h);
            double ft = (m.sample(s, t + h) - m.sample(s, t - h)) / (2 * h);
            EXPECT_NEAR(g.h, m.sample(s, t), 1e-12);
            EXPECT_NEAR(g.dhds, fs, 1e-3 * (1 + std::abs(fs)));
            EXPECT_NEAR(g.dhdt, ft, 1e-3 * (1 + std::abs(ft)));
        }
}

TEST(HeightMap, RangeIsConservativeAgainstBruteForce) {
    HeightMap m = rockMap();
    const double rects[][4] = {{0.1, 0.1, 0.2, 0.15}, {0.9, 0.4, 1.3, 0.45}, {-0.2, -0.1, 0.05, 0.02}, {0.3, 0.3, 0.3005, 0.3005}};
    for (auto& r : rects) {
        auto [lo, hi] = m.range(r[0], r[1], r[2], r[3]);
        double blo = 1e9, bhi = -1e9;
        for (int i = 0; i <= 200; ++i)
            for (int j = 0; j <= 200; ++j) {
                double v = m.sample(r[0] + (r[2] - r[0]) * i / 200.0, r[1] + (r[3] - r[1]) * j / 200.0);
                blo = std::min(blo, v);
                bhi = std::max(bhi, v);
            }
        EXPECT_LE(lo, blo + 1e-7);
        EXPECT_GE(hi, bhi - 1e-7);
        EXPECT_LT(hi - lo, m.maxValue() - m.minValue() + 1e-9);
    }
}

TEST(HeightMap, CatmullRomInterpolatesTexelsWithAContinuousGradient) {
    auto img = loadImage(SUBDISP_MODELS "/textures/rocks011/Rocks011_1K-JPG_Displacement.jpg");
    ASSERT_TRUE(img.ok());
    auto hm = HeightMap::fromImage(img.value(), Wrap::Repeat, HeightFilter::CatmullRom);
    ASSERT_TRUE(hm.ok());
    const HeightMap& m = hm.value();
    const double W = m.width(), H = m.height();
    // Exact at texel centres.
    for (int k = 0; k < 50; ++k) {
        int x = (k * 97) % m.width(), y = (k * 389) % m.height();
        EXPECT_NEAR(m.sample((x + 0.5) / W, (y + 0.5) / H), m.texel(x, y), 1e-6);
    }
    // Gradient against central differences, and continuous across texel
    // borders (bilinear jumps there).
    double worstJumpCR = 0, worstJumpBL = 0;
    auto bl = HeightMap::fromImage(img.value(), Wrap::Repeat, HeightFilter::Bilinear);
    for (int k = 0; k < 50; ++k) {
        double s = (137 + k * 13 + 0.37) / W, t = (211 + k * 7 + 0.61) / H;
        HeightSample g = m.sampleGrad(s, t);
        double e = 1e-7;
        EXPECT_NEAR(g.dhds, (m.sample(s + e, t) - m.sample(s - e, t)) / (2 * e), 1e-3 * (1 + std::abs(g.dhds)));
        EXPECT_NEAR(g.dhdt, (m.sample(s, t + e) - m.sample(s, t - e)) / (2 * e), 1e-3 * (1 + std::abs(g.dhdt)));
        double border = (std::floor(s * W - 0.5) + 1.5) / W;  // a texel-centre line: a bilinear cell border
        double a = 1e-9;
        worstJumpCR = std::max(worstJumpCR, std::abs(m.sampleGrad(border + a, t).dhds - m.sampleGrad(border - a, t).dhds));
        worstJumpBL = std::max(worstJumpBL, std::abs(bl->sampleGrad(border + a, t).dhds - bl->sampleGrad(border - a, t).dhds));
    }
    EXPECT_LT(worstJumpCR, 1e-2);
    EXPECT_GT(worstJumpBL, 100 * worstJumpCR);  // the bilinear gradient does jump there
    // The range stays conservative despite the overshoot.
    auto [lo, hi] = m.range(0.1, 0.1, 0.12, 0.13);
    for (int i = 0; i <= 100; ++i)
        for (int j = 0; j <= 100; ++j) {
            double v = m.sample(0.1 + 0.02 * i / 100, 0.1 + 0.03 * j / 100);
            ASSERT_GE(v, lo - 1e-9);
            ASSERT_LE(v, hi + 1e-9);
        }
}

TEST(HeightMap, BottomRowIsTZero) {
    // A 2x2 PNG whose TOP row is white: t in (0.5, 1] must read 1.
    Image img;
    img.width = 2;
    img.height = 2;
    img.channels = 1;
    img.texels = {0, 0, 1, 1};  // row 0 = bottom (black), row 1 = top (white)
    std::string p = (std::filesystem::temp_directory_path() / "subdisp_rows.png").string();
    ASSERT_TRUE(saveImage(img, p).ok());
    auto back = loadImage(p);
    ASSERT_TRUE(back.ok());
    auto hm = HeightMap::fromImage(back.value(), Wrap::Clamp);
    ASSERT_TRUE(hm.ok());
    EXPECT_NEAR(hm->sample(0.5, 0.9), 1.0, 1e-6);
    EXPECT_NEAR(hm->sample(0.5, 0.1), 0.0, 1e-6);
}

TEST(HeightMap, RejectsNonFiniteAndMissingImages) {
    Image img;
    img.width = 3;
    img.height = 2;
    img.channels = 1;
    img.texels = {0, 0, 0, 0, NAN, 0};
    std::string p = (std::filesystem::temp_directory_path() / "subdisp_nan.exr").string();
    ASSERT_TRUE(saveImage(img, p).ok());
    auto r = loadImage(p);
    ASSERT_FALSE(r.ok());
    // Row 1 from the bottom is the top row of a 2-row file: y = 0 from the top.
    EXPECT_NE(r.error().message.find("texel (1, 0) channel 0 is NaN"), std::string::npos) << r.error().message;
    auto missing = loadImage("/no/such/map.png");
    ASSERT_FALSE(missing.ok());
    EXPECT_EQ(missing.error().message, "/no/such/map.png: no such file");
}

// A float file is written in 32-bit float whatever the case of its
// extension (x.Exr was written in half floats: 3.811240 read back as
// 3.810547).
TEST(Images, FloatFilesKeepFloatValuesWhateverTheExtensionCase) {
    Image img;
    img.width = 2;
    img.height = 1;
    img.channels = 1;
    img.texels = {3.811240f, -0.125f};
    for (const char* name : {"subdisp_case.exr", "subdisp_case.Exr", "subdisp_case.EXR"}) {
        std::string p = (std::filesystem::temp_directory_path() / name).string();
        ASSERT_TRUE(saveImage(img, p).ok()) << name;
        auto back = loadImage(p);
        ASSERT_TRUE(back.ok()) << name;
        EXPECT_TRUE(back->isFloat && back->bitsPerChannel == 32) << name;
        EXPECT_EQ(back->texels, img.texels) << name;
    }
}

// readImageHeader gives the size the file declares without decoding: the
// size loadImage then reads (a real JPEG and PNGs written here, 1 to 4
// channels), and the same refusals as loadImage for a missing file and a
// file that is no image (an OpenEXR header that claims more than the file
// holds: FuzzRegressions.AnExrHeaderCannotClaimMoreThanTheFileHolds).
TEST(Images, HeaderReadGivesTheSizeLoadImageReads) {
    auto rocks = readImageHeader(SUBDISP_MODELS "/textures/rocks011/Rocks011_1K-JPG_Displacement.jpg");
    ASSERT_TRUE(rocks.ok()) << rocks.error().message;
    auto full = loadImage(SUBDISP_MODELS "/textures/rocks011/Rocks011_1K-JPG_Displacement.jpg");
    ASSERT_TRUE(full.ok());
    EXPECT_EQ(rocks->width, full->width);
    EXPECT_EQ(rocks->height, full->height);
    EXPECT_EQ(rocks->channels, full->channels);
    for (int c = 1; c <= 4; ++c) {
        Image img;
        img.width = 5 + c;
        img.height = 3;
        img.channels = c;
        img.texels.assign(static_cast<size_t>(img.width) * img.height * c, 0.5f);
        const std::string p = (std::filesystem::temp_directory_path() / ("subdisp_head" + std::to_string(c) + ".png")).string();
        ASSERT_TRUE(saveImage(img, p).ok());
        auto h = readImageHeader(p);
        ASSERT_TRUE(h.ok()) << h.error().message;
        EXPECT_EQ(std::make_tuple(h->width, h->height, h->channels), std::make_tuple(img.width, 3, c));
        std::remove(p.c_str());
    }
    auto missing = readImageHeader("/no/such/map.png");
    ASSERT_FALSE(missing.ok());
    EXPECT_EQ(missing.error().message, "/no/such/map.png: no such file");
    const std::string junk = (std::filesystem::temp_directory_path() / "subdisp_head_junk.png").string();
    {
        std::FILE* f = std::fopen(junk.c_str(), "wb");
        ASSERT_NE(f, nullptr);
        std::fputs("not an image at all", f);
        std::fclose(f);
    }
    auto bad = readImageHeader(junk);
    std::remove(junk.c_str());
    ASSERT_FALSE(bad.ok());
    EXPECT_EQ(bad.error().message.rfind(junk + ": cannot read image: ", 0), 0u) << bad.error().message;
}

// dS/du, dS/dv and the normal of the displaced surface against central
// differences of S itself (points chosen away from texel borders, where the
// bilinear height is smooth).
TEST(Displacement, AnalyticNormalsMatchFiniteDifferences) {
    for (const char* path : {"/opensubdiv/catmark_torus.obj", "/spot/spot_control_mesh.obj"}) {
        ControlMesh m = test::loadMesh(std::string(SUBDISP_MODELS) + path);
        auto sd = test::makeSubdivision(m);
        ASSERT_TRUE(sd);
        for (bool rock : {false, true}) {
            HeightMap hm = rock ? rockMap() : sineMap(64, 64);
            Displacement d{&hm, 0.04, 0.5};
            FaceEvaluator ev(*sd);
            int checked = 0;
            double worstN = 0, worstD = 0;
            for (int f = 0; f < sd->numFaces(); f += 3) {
                if (!ev.bind(f)) continue;
                for (double u : {0.23, 0.61})
                    for (double v : {0.37, 0.79}) {
                        SurfacePoint sp;
                        SurfaceDerivs der;
                        evalSurface(ev, u, v, d, sp, true, &der);
                        // Skip points within 1e-3 texel of a texel border.
                        double tx = sp.uv.x * hm.width() - 0.5, ty = sp.uv.y * hm.height() - 0.5;
                        if (std::abs(tx - std::round(tx)) < 1e-3 || std::abs(ty - std::round(ty)) < 1e-3) continue;
                        const double h = 1e-7;
                        glm::dvec3 fu = (evalSurfacePosition(ev, u + h, v, d) - evalSurfacePosition(ev, u - h, v, d)) / (2 * h);
                        glm::dvec3 fv = (evalSurfacePosition(ev, u, v + h, d) - evalSurfacePosition(ev, u, v - h, d)) / (2 * h);
                        glm::dvec3 nfd = glm::normalize(glm::cross(fu, fv));
                        worstN = std::max(worstN, glm::length(nfd - sp.N));
                        worstD = std::max(worstD, glm::length(fu - der.dSdu) / (glm::length(fu) + 1e-12));
                        worstD = std::max(worstD, glm::length(fv - der.dSdv) / (glm::length(fv) + 1e-12));
                        EXPECT_NEAR(glm::length(sp.N), 1.0, 1e-12);
                        ++checked;
                    }
            }
            EXPECT_GT(checked, 10);
            EXPECT_LT(worstD, 1e-4) << path << (rock ? " rock" : " sine");
            EXPECT_LT(worstN, 1e-4) << path << (rock ? " rock" : " sine");
        }
    }
}

TEST(TangentFrame, PlaneMirroredAndDegenerateUVs) {
    glm::dvec3 du(1, 0, 0), dv(0, 1, 0), N(0, 0, 1);
    glm::dvec4 t = tangentFrame(du, dv, {1, 0}, {0, 1}, N);
    EXPECT_NEAR(t.x, 1.0, 1e-12);
    EXPECT_EQ(t.w, 1.0);
    // Mirrored in s: s = -x. T points along -x, B still +y: left-handed.
    glm::dvec4 m = tangentFrame(du, dv, {-1, 0}, {0, 1}, N);
    EXPECT_NEAR(m.x, -1.0, 1e-12);
    EXPECT_EQ(m.w, -1.0);
    // Rotated UVs (s along y): T = +y.
    glm::dvec4 r = tangentFrame(du, dv, {0, -1}, {1, 0}, N);
    EXPECT_NEAR(r.y, 1.0, 1e-12);
    EXPECT_EQ(r.w, 1.0);
    // Zero-area UV Jacobian (all UVs equal) and parallel UV derivatives.
    for (glm::dvec4 z : {tangentFrame(du, dv, {0, 0}, {0, 0}, N), tangentFrame(du, dv, {1, 1}, {2, 2}, N)}) {
        EXPECT_TRUE(std::isfinite(z.x + z.y + z.z + z.w));
        EXPECT_NEAR(glm::length(glm::dvec3(z)), 1.0, 1e-12);
        EXPECT_NEAR(glm::dot(glm::dvec3(z), N), 0.0, 1e-12);
        EXPECT_EQ(z.w, 1.0);
    }
    // Degenerate geometry too: zero derivatives.
    glm::dvec4 d = tangentFrame({0, 0, 0}, {0, 0, 0}, {1, 0}, {0, 1}, N);
    EXPECT_NEAR(glm::length(glm::dvec3(d)), 1.0, 1e-12);
}

// The UV scale is |dS/ds|, |dS/dt|: the object-space length of one unit of
// texture coordinate, from the same 2x2 solve as the tangent frame.
TEST(TangentFrame, UVScaleIsTheLengthOfOneUnitOfTextureCoordinate) {
    const glm::dvec3 N(0, 0, 1);
    glm::dvec2 sc(0);
    // S = (2u, 3v, 0), (s, t) = (u, v): 2 and 3 object units per unit.
    tangentFrame({2, 0, 0}, {0, 3, 0}, {1, 0}, {0, 1}, N, &sc);
    EXPECT_NEAR(sc.x, 2.0, 1e-14);
    EXPECT_NEAR(sc.y, 3.0, 1e-14);
    // Texture coordinates twice as fast (s = 2u): half the length per unit;
    // mirrored (s = -2u): the same lengths.
    for (double sign : {1.0, -1.0}) {
        tangentFrame({2, 0, 0}, {0, 3, 0}, {2 * sign, 0}, {0, 0.5}, N, &sc);
        EXPECT_NEAR(sc.x, 1.0, 1e-14) << sign;
        EXPECT_NEAR(sc.y, 6.0, 1e-14) << sign;
    }
    // Sheared UVs: (s, t) = M (u, v) with M = [0.5 0.1; 0 0.25] on a unit
    // square: dS/ds = column 0 of M^-1 = (2, 0), dS/dt = (-0.8, 4).
    tangentFrame({1, 0, 0}, {0, 1, 0}, {0.5, 0}, {0.1, 0.25}, N, &sc);
    EXPECT_NEAR(sc.x, 2.0, 1e-13);
    EXPECT_NEAR(sc.y, std::sqrt(0.64 + 16.0), 1e-13);
    // Degenerate UVs, and zero or non-finite derivatives: 1, never 0 or NaN.
    for (auto [du, dv, a, b] : {std::tuple{glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec2(0), glm::dvec2(0)},
                                std::tuple{glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec2(1, 1), glm::dvec2(2, 2)},
                                std::tuple{glm::dvec3(0), glm::dvec3(0), glm::dvec2(1, 0), glm::dvec2(0, 1)},
                                std::tuple{glm::dvec3(1e300, 0, 0), glm::dvec3(0, 1, 0), glm::dvec2(0.5, 0),
                                           glm::dvec2(0, 1)}}) {  // |T| = 2e300: its square overflows
        sc = glm::dvec2(-7);
        tangentFrame(du, dv, a, b, N, &sc);
        EXPECT_EQ(sc.x, 1.0);
        EXPECT_EQ(sc.y, 1.0);
    }
}

// On a plane whose UVs are an affine function of the position (and
// face-varying interpolation the same as the vertices'), the limit UVs are
// that function of the limit positions, so the UV scale is the same
// constant at every tessellated vertex, boundaries and corners included.
TEST(Displacement, UVScaleIsExactForAffineUVsOnAPlane) {
    // Sharp corners for both (a smooth valence-2 corner has a degenerate
    // parameterisation, where the UV scale falls back to 1).
    ControlMesh m;
    m.boundary = BoundaryInterp::EdgeAndCorner;
    m.fvarInterp = FVarInterp::CornersOnly;
    const int n = 4;
    const glm::dvec3 a = glm::normalize(glm::dvec3(1, 2, 2)), b = glm::normalize(glm::cross(glm::dvec3(0, 0, 1), a));
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            m.positions.push_back(glm::dvec3(5, -3, 1) + double(i) * a + double(j) * b);
            m.uvs.push_back({0.5 * i + 0.1 * j, 0.25 * j});  // M = [0.5 0.1; 0 0.25]
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            m.faceSizes.push_back(4);
            for (int c : {j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i}) {
                m.faceVerts.push_back(c);
                m.faceUVs.push_back(c);
            }
        }
    auto sd = test::makeSubdivision(m);
    ASSERT_TRUE(sd);
    const double wantS = 2.0, wantT = std::sqrt(0.64 + 16.0);
    for (int threads : {1, 2}) {
        TessOptions to;
        to.threads = threads;
        TessMesh tm = tessellate(*sd, uniformRates(*sd, 7), Displacement{}, to);
        ASSERT_EQ(tm.uvScale.size(), tm.numVertices());
        ASSERT_GT(tm.numVertices(), 700u);
        double worst = 0;
        for (const glm::vec2& s : tm.uvScale)
            worst = std::max({worst, std::abs(s.x - wantS) / wantS, std::abs(s.y - wantT) / wantT});
        EXPECT_LT(worst, 1e-6) << threads;  // float rounding of the stream
        EXPECT_TRUE(allFinite(tm));
    }
}

// Analytic against the renderer's old estimate from each vertex's triangles
// (an independent computation that converges to it as triangles shrink), on
// displaced and undisplaced surfaces with real UV layouts (seams, both
// handednesses).
TEST(Displacement, UVScaleAgreesWithTheTrianglesAroundEachVertex) {
    HeightMap hm = sineMap(64, 64);
    for (const char* path : {"/opensubdiv/catmark_torus.obj", "/spot/spot_control_mesh.obj"}) {
        ControlMesh m = test::loadMesh(std::string(SUBDISP_MODELS) + path);
        auto sd = test::makeSubdivision(m);
        ASSERT_TRUE(sd) << path;
        for (bool displaced : {false, true}) {
            Displacement d = displaced ? Displacement{&hm, 0.01, 0.5} : Displacement{};
            TessMesh tm = tessellate(*sd, uniformRates(*sd, 32), d);
            ASSERT_EQ(tm.uvScale.size(), tm.numVertices());
            std::vector<glm::vec2> fd = uvScalesFromTriangles(tm);
            std::vector<double> rel;
            for (size_t i = 0; i < fd.size(); ++i)
                for (int c = 0; c < 2; ++c) rel.push_back(std::abs(tm.uvScale[i][c] - fd[i][c]) / fd[i][c]);
            std::sort(rel.begin(), rel.end());
            const double median = rel[rel.size() / 2], p99 = rel[rel.size() * 99 / 100];
            std::printf("%s %s: uv scale vs triangles, median %.2g, p99 %.2g, max %.2g\n", path,
                        displaced ? "displaced" : "limit", median, p99, rel.back());
            EXPECT_LT(median, 2e-3) << path << displaced;
            EXPECT_LT(p99, 3e-2) << path << displaced;
            EXPECT_TRUE(allFinite(tm)) << path;
        }
    }
}

TEST(TangentFrame, SpotFramesAreOrthonormalWithBothHandedness) {
    // catmark_lefthanded.obj and Spot have real UV layouts; frames must be
    // unit, orthogonal to N, finite.
    ControlMesh m = test::loadMesh(SUBDISP_MODELS "/spot/spot_control_mesh.obj");
    auto sd = test::makeSubdivision(m);
    TessMesh tm = tessellate(*sd, uniformRates(*sd, 4), Displacement{});
    for (size_t i = 0; i < tm.numVertices(); ++i) {
        glm::vec3 T(tm.T[i]);
        ASSERT_NEAR(glm::length(T), 1.0f, 1e-5f);
        ASSERT_NEAR(glm::dot(T, tm.N[i]), 0.0f, 1e-5f);
        ASSERT_TRUE(tm.T[i].w == 1.0f || tm.T[i].w == -1.0f);
    }
}

TEST(Displacement, ClosedMeshesStayWatertightAndZeroScaleIsTheLimit) {
    HeightMap hm = rockMap();
    for (const char* path : {"/opensubdiv/catmark_torus.obj", "/spot/spot_control_mesh.obj", "/opensubdiv/catmark_cube.obj"}) {
        ControlMesh m = test::loadMesh(std::string(SUBDISP_MODELS) + path);
        auto sd = test::makeSubdivision(m);
        TessMesh a = tessellate(*sd, uniformRates(*sd, 8), Displacement{&hm, 0.05, 0.5});
        EXPECT_EQ(countBoundaryEdges(a), 0) << path;
        EXPECT_TRUE(allFinite(a)) << path;
        TessMesh zero = tessellate(*sd, uniformRates(*sd, 8), Displacement{&hm, 0.0, 0.5});
        TessMesh none = tessellate(*sd, uniformRates(*sd, 8), Displacement{});
        ASSERT_EQ(zero.P.size(), none.P.size());
        EXPECT_EQ(0, std::memcmp(zero.P.data(), none.P.data(), zero.P.size() * sizeof(zero.P[0]))) << path;
        // Displacement moves each point outward along the limit normal by
        // offset = scale (h(uv) - midlevel), h sampled here from the map at
        // the vertex's UV: p' = p + offset n (the same numbering: same rates).
        // (The copies of a position on a UV seam share the first copy's
        // position and offset, watertight by construction: the offset is
        // checked on positions with one vertex.)
        ASSERT_EQ(a.numVertices(), none.numVertices());
        std::vector<int> copies(a.numPositions, 0);
        for (int32_t p : a.posId) ++copies[p];
        double worstP = 0, worstOffset = 0;
        int64_t moved = 0, checked = 0;
        for (size_t i = 0; i < a.numVertices(); ++i) {
            const glm::dvec3 want = none.P[i] + static_cast<double>(a.offset[i]) * glm::dvec3(none.N[i]);
            worstP = std::max(worstP, glm::length(a.P[i] - want));
            if (copies[a.posId[i]] != 1) continue;
            ++checked;
            const double h = hm.sample(a.UV[i].x, a.UV[i].y);
            worstOffset = std::max(worstOffset, std::abs(a.offset[i] - 0.05 * (h - 0.5)));
            moved += std::abs(a.offset[i]) > 1e-3;
        }
        EXPECT_LT(worstP, 1e-7) << path;         // float normal and offset: about 1e-9
        EXPECT_LT(worstOffset, 2e-4) << path;    // UVs kept in float: a 1e-7 shift on the rock map
        EXPECT_GT(checked, static_cast<int64_t>(a.numVertices() * 3 / 4)) << path;
        EXPECT_GT(moved, checked / 2) << path;  // not a flat map
    }
}

// The batch paths (FaceEvaluator::evaluateBatch, HeightMap::sampleGradBatch,
// evalSurfaceBatch) are the tessellator's hot loop; they must give what the
// per-point functions give, fallbacks (poles, degenerate UVs, meshes without
// UVs, Bfr's general path) included. Points come in rows of equal v (a
// grid), in an irregular order and on the face borders (where the
// degenerate cases are). Not bit for bit: the batch kernels evaluate
// B-spline patches in power form in v, and their AVX2 and AVX-512 copies
// fuse multiply-adds (the scalar code rounds each product), so the two
// agree to rounding: positions, UVs and offsets within 1e-12 of
// their size, unit vectors within 1e-9, the handedness exactly -- but for the
// frame of a point on a bilinear height map's cell border, where the
// gradient has two one-sided values (14 of the 652,000 points).
TEST(Batch, EvaluationAgreesWithThePerPointFunctionsToRounding) {
    HeightMap rock = rockMap();
    auto rockCR = HeightMap::fromImage(loadImage(SUBDISP_MODELS "/textures/rocks011/Rocks011_1K-JPG_Displacement.jpg").value(),
                                       Wrap::Clamp, HeightFilter::CatmullRom);
    ASSERT_TRUE(rockCR.ok());
    std::vector<double> us, vs;
    for (int j = 0; j <= 8; ++j)
        for (int i = 0; i <= 8; ++i) {
            us.push_back(i / 8.0);
            vs.push_back(j / 8.0);
        }
    for (int k = 0; k < 40; ++k) {  // an irregular order, v changing at every point
        us.push_back(std::fmod(0.618034 * k, 1.0));
        vs.push_back(std::fmod(0.414214 * k + 0.1, 1.0));
    }
    int64_t fast = 0, general = 0, points = 0, identical = 0, borderPoints = 0;
    double worst[4] = {0, 0, 0, 0};  // positions, unit vectors, uv and offset, uv scale
    for (const char* path : {"/opensubdiv/catmark_torus.obj", "/spot/spot_control_mesh.obj", "/opensubdiv/catmark_pole64.obj",
                             "/opensubdiv/catmark_cube.obj", "/opensubdiv/catmark_nonquads.obj", "/opensubdiv/catmark_fvar_bound1.obj"}) {
        ControlMesh m = test::loadMesh(std::string(SUBDISP_MODELS) + path);
        auto base = test::makeSubdivision(m);
        ASSERT_TRUE(base) << path;
        auto refined = Subdivision::refined(*base, 1);  // more regular patches: the fast kernels
        ASSERT_TRUE(refined.ok()) << path;
        for (int which = 0; which < 6; ++which) {
            const Subdivision* sd = which < 3 ? base.get() : refined.value().get();
            const HeightMap* hm = which % 3 == 0 ? nullptr : which % 3 == 1 ? &rock : &rockCR.value();
            Displacement d{hm, hm ? 0.05 : 0.0, 0.5};
            FaceEvaluator a(*sd), b(*sd);
            SurfaceBatch batch;
            for (int f = 0; f < sd->numFaces(); ++f) {
                if (!a.bind(f) || !b.bind(f)) continue;
                (a.fastPositions() ? fast : general) += 1;
                const bool quad = a.parameterization().GetType() == Bfr::Parameterization::QUAD;
                std::vector<double> fu, fv;
                for (size_t k = 0; k < us.size(); ++k) {
                    if (!quad && us[k] + vs[k] > 1) continue;  // the unit triangle (and n-gon sub-face 0)
                    fu.push_back(us[k]);
                    fv.push_back(vs[k]);
                }
                for (size_t k0 = 0; k0 < fu.size(); k0 += SurfaceBatch::kMax) {
                    const int n = static_cast<int>(std::min<size_t>(SurfaceBatch::kMax, fu.size() - k0));
                    evalSurfaceBatch(a, fu.data() + k0, fv.data() + k0, n, d, batch);
                    for (int k = 0; k < n; ++k) {
                        SurfacePoint sp;
                        evalSurface(b, fu[k0 + k], fv[k0 + k], d, sp, true);
                        const double got[] = {batch.P[0][k], batch.P[1][k], batch.P[2][k], batch.N[0][k], batch.N[1][k],
                                              batch.N[2][k], batch.T[0][k], batch.T[1][k], batch.T[2][k], batch.T[3][k],
                                              batch.uv[0][k], batch.uv[1][k], batch.offset[k],
                                              batch.uvScale[0][k], batch.uvScale[1][k]};
                        const double want[] = {sp.P.x, sp.P.y, sp.P.z, sp.N.x, sp.N.y, sp.N.z, sp.T.x, sp.T.y,
                                               sp.T.z, sp.T.w, sp.uv.x, sp.uv.y, sp.offset, sp.uvScale.x, sp.uvScale.y};
                        // On a bilinear map's cell border (a line of texel
                        // centres) the height's gradient jumps, and which
                        // side a point falls on may differ between the two
                        // paths in the last bit of its UV: there the
                        // normal, tangent and UV scale may differ (each is
                        // a one-sided value), the rest may not.
                        bool border = false;
                        if (hm && hm->filter() == HeightFilter::Bilinear)
                            for (double x : {sp.uv.x * hm->width() - 0.5, sp.uv.y * hm->height() - 0.5}) {
                                const double frac = x - std::floor(x);
                                border = border || frac < 1e-9 || frac > 1 - 1e-9;
                            }
                        borderPoints += border;
                        for (int c = 0; c < 15; ++c) {
                            if (border && ((c >= 3 && c < 10) || c >= 13)) continue;
                            // P, N, T.xyz, T.w, uv, offset, uv scale (relative)
                            const double tol = c < 3    ? 1e-12 * (1 + std::abs(want[c]))
                                               : c < 9  ? 1e-9
                                               : c == 9 ? 0.0
                                               : c < 13 ? 1e-12
                                                        : 1e-9 * std::abs(want[c]);
                            const double dev = std::abs(got[c] - want[c]);
                            ASSERT_LE(dev, tol) << path << " face " << f << " (u,v) = (" << fu[k0 + k] << ", "
                                                << fv[k0 + k] << ") map " << which << " component " << c;
                            double& w = worst[c < 3 ? 0 : c < 9 ? 1 : c < 13 ? 2 : 3];
                            w = std::max(w, dev);
                        }
                        identical += std::memcmp(got, want, sizeof got) == 0;
                        ++points;
                    }
                }
            }
        }
    }
    EXPECT_GT(fast, 1000);    // both kernels were exercised
    EXPECT_GT(general, 100);
    EXPECT_GT(points, 100000);
    EXPECT_LT(borderPoints, points / 100);  // the exception stays one
    std::printf("batch vs per point: %lld of %lld points bit-identical; largest differences: position %.2g, unit "
                "vectors %.2g, uv/offset %.2g, uv scale %.2g; %lld on a bilinear cell border\n",
                static_cast<long long>(identical), static_cast<long long>(points), worst[0], worst[1], worst[2],
                worst[3], static_cast<long long>(borderPoints));
}

// A FaceEvaluator's row cache (the v-pass of the last v) serves its scalar
// code; the batch kernels, whose arithmetic differs in the last bits (power
// form in v; fused multiply-adds), must neither use it nor disturb it:
// whatever ran before at the same v, a batch's output and a scalar
// evaluation's must not depend on the history of the evaluator (an
// incremental tessellation would then differ from a fresh one).
TEST(Batch, RowCacheNeverServesTheOtherPathsRows) {
    ControlMesh m = test::loadMesh(SUBDISP_MODELS "/opensubdiv/catmark_torus.obj");
    auto base = test::makeSubdivision(m);
    auto sd = Subdivision::refined(*base, 1);
    ASSERT_TRUE(sd.ok());
    const int n = 9;
    double us[n], vs[n];
    for (int k = 0; k < n; ++k) {
        us[k] = (k + 0.5) / n;
        vs[k] = 0.375;  // one row
    }
    auto same = [](const LimitBatch& a, const LimitBatch& b) {
        for (int c = 0; c < 3; ++c)
            for (int k = 0; k < n; ++k) {
                const double x[] = {a.P[c][k], a.Du[c][k], a.Dv[c][k], a.Duu[c][k], a.Duv[c][k], a.Dvv[c][k]};
                const double y[] = {b.P[c][k], b.Du[c][k], b.Dv[c][k], b.Duu[c][k], b.Duv[c][k], b.Dvv[c][k]};
                if (std::memcmp(x, y, sizeof x) != 0) return false;
            }
        return true;
    };
    int faces = 0;
    for (int f = 0; f < sd.value()->numFaces(); ++f) {
        FaceEvaluator fresh(*sd.value()), used(*sd.value());
        ASSERT_TRUE(fresh.bind(f) && used.bind(f));
        if (!fresh.fastPositions()) continue;
        ++faces;
        LimitBatch want, got;
        fresh.evaluateBatch(us, vs, n, want);
        LimitSample s0, s1;
        used.evaluate(0.1, vs[0], s0, true);  // scalar rows at the batch's v
        used.evaluateBatch(us, vs, n, got);
        ASSERT_TRUE(same(want, got)) << "face " << f << ": batch after a scalar evaluation";
        // And the reverse: the scalar code after a batch at its v.
        FaceEvaluator scalar(*sd.value());
        ASSERT_TRUE(scalar.bind(f));
        scalar.evaluate(0.1, vs[0], s1, true);
        used.evaluate(0.1, vs[0], s0, true);
        ASSERT_EQ(0, std::memcmp(&s0, &s1, sizeof s0)) << "face " << f << ": scalar after a batch";
    }
    EXPECT_GT(faces, 100);
}

// The same for the height sampler: both filters' batch copies fuse
// multiply-adds, so h and its gradient agree to within 1e-12 of their size;
// the value-only batch gives the very bits of the batch with gradients.
TEST(Batch, HeightSamplesAgreeForEveryFilterAndWrap) {
    std::vector<float> vals(37 * 23);
    for (size_t i = 0; i < vals.size(); ++i) vals[i] = static_cast<float>(std::sin(0.37 * i) * 0.5 + 0.5);
    // Mixed: inside, on borders, far outside (wrapped or clamped). Inside:
    // every point's 4x4 block within the map (the batch's 4-point fetch),
    // but for every 5th.
    std::vector<double> s, t, si, ti;
    for (int k = 0; k < HeightMap::kBatch; ++k) {
        s.push_back(-2.3 + 0.077 * k);
        t.push_back(k % 7 == 0 ? 0.0 : k % 11 == 0 ? 1.0 : std::fmod(0.313 * k, 1.7) - 0.3);
        si.push_back(k % 5 == 4 ? 0.01 : 0.15 + std::fmod(0.137 * k, 0.7));
        ti.push_back(0.2 + std::fmod(0.291 * k, 0.6));
    }
    for (Wrap w : {Wrap::Repeat, Wrap::Clamp})
        for (HeightFilter flt : {HeightFilter::Bilinear, HeightFilter::CatmullRom})
            for (bool inside : {false, true})
                for (int n : {HeightMap::kBatch, HeightMap::kBatch - 1, 6, 3}) {
                    HeightMap m = HeightMap::fromValues(37, 23, vals, w, flt);
                    const double* ss = inside ? si.data() : s.data();
                    const double* tt = inside ? ti.data() : t.data();
                    double h[HeightMap::kBatch], hs[HeightMap::kBatch], ht[HeightMap::kBatch];
                    m.sampleGradBatch(ss, tt, n, h, hs, ht);
                    // The values alone (the error measurement's sampler): the
                    // same bits as the values with gradients.
                    double hv[HeightMap::kBatch];
                    m.sampleBatch(ss, tt, n, hv);
                    ASSERT_EQ(0, std::memcmp(h, hv, n * sizeof(double))) << "n " << n;
                    for (int k = 0; k < n; ++k) {
                        HeightSample r = m.sampleGrad(ss[k], tt[k]);
                        const double got[] = {h[k], hs[k], ht[k]}, want[] = {r.h, r.dhds, r.dhdt};
                        for (int c = 0; c < 3; ++c)
                            ASSERT_LE(std::abs(got[c] - want[c]), 1e-12 * (1 + std::abs(want[c])))
                                << "point " << k << " of " << n << " (" << ss[k] << ", " << tt[k] << ") value " << c;
                    }
                }
}
