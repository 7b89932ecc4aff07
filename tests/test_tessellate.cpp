// Uniform tessellation: exact counts, watertightness, seams, thread invariance.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <malloc.h>
#include <random>
#include <set>

#include <opensubdiv/bfr/tessellation.h>

#include "core/gpu_vertex.h"
#include "core/io_write.h"
#include "core/image.h"
#include "core/texture.h"
#include "core/tessellate.h"
#include "test_support.h"

using namespace subdisp;

namespace {

// Expected vertex count computed from the control mesh alone (no Far, no
// Bfr): one vertex per distinct (base vertex, UV value) corner, per edge one
// run of r-1 points per distinct UV pair of its faces, (r-1)^2 interior
// points per quad.
size_t expectedQuadVertices(const ControlMesh& m, int r) {
    std::set<std::pair<int, int>> corners;
    std::map<std::pair<int, int>, std::set<std::pair<int, int>>> edges;
    size_t k = 0;
    for (int f = 0; f < m.numFaces(); ++f) {
        int n = m.faceSizes[f];
        for (int i = 0; i < n; ++i) {
            int a = m.faceVerts[k + i], b = m.faceVerts[k + (i + 1) % n];
            int ua = m.hasUVs() ? m.faceUVs[k + i] : -1, ub = m.hasUVs() ? m.faceUVs[k + (i + 1) % n] : -1;
            corners.insert({a, ua});
            if (a > b) { std::swap(a, b); std::swap(ua, ub); }
            edges[{a, b}].insert({ua, ub});
        }
        k += n;
    }
    size_t count = corners.size();
    for (auto& [e, sides] : edges) count += sides.size() * (r - 1);
    count += static_cast<size_t>(m.numFaces()) * (r - 1) * (r - 1);
    return count;
}

}  // namespace

TEST(Tessellate, CubeExactCountsAtEveryLevel) {
    ControlMesh cube = test::loadMesh(SUBDISP_MODELS "/opensubdiv/catmark_cube.obj");
    auto sd = test::makeSubdivision(cube);
    ASSERT_TRUE(sd);
    for (int L = 0; L <= 5; ++L) {
        const int r = 1 << L;
        TessMesh tm = tessellate(*sd, uniformRates(*sd, r), Displacement{});
        EXPECT_EQ(tm.numTriangles(), 6u * 2 * r * r) << L;
        // Positions of a closed quad mesh: V - E + F = 2 on the refined grid.
        EXPECT_EQ(tm.numPositions, 6 * (r - 1) * (r - 1) + 12 * (r - 1) + 8) << L;
        EXPECT_EQ(tm.numVertices(), expectedQuadVertices(cube, r)) << L;
        EXPECT_EQ(countBoundaryEdges(tm), 0) << L;
        EXPECT_TRUE(allFinite(tm));
    }
}

TEST(Tessellate, BundledModelsAreWatertightWithSharedBits) {
    for (const char* p : {"/spot/spot_control_mesh.obj", "/opensubdiv/catmark_torus.obj",
                          "/opensubdiv/catmark_lefthanded.obj", "/opensubdiv/catmark_smoothtris0.obj"}) {
        ControlMesh m = test::loadMesh(std::string(SUBDISP_MODELS) + p);
        auto sd = test::makeSubdivision(m);
        ASSERT_TRUE(sd);
        for (int L : {1, 3}) {
            TessMesh tm = tessellate(*sd, uniformRates(*sd, 1 << L), Displacement{});
            EXPECT_EQ(countBoundaryEdges(tm), 0) << p << " L" << L;
            EXPECT_TRUE(allFinite(tm)) << p;
            // Vertices that share a position id carry bit-identical positions.
            std::vector<int> first(tm.numPositions, -1);
            for (size_t i = 0; i < tm.numVertices(); ++i) {
                int& f = first[tm.posId[i]];
                if (f < 0) f = static_cast<int>(i);
                else ASSERT_EQ(0, std::memcmp(&tm.P[f], &tm.P[i], sizeof(glm::dvec3))) << p;
            }
            // No two distinct position ids at the same place (no duplicate evaluation).
            std::set<std::tuple<double, double, double>> seen;
            for (size_t i = 0; i < tm.numVertices(); ++i)
                if (first[tm.posId[i]] == static_cast<int>(i)) seen.insert({tm.P[i].x, tm.P[i].y, tm.P[i].z});
            EXPECT_EQ(seen.size(), static_cast<size_t>(tm.numPositions)) << p;
        }
    }
}

TEST(Tessellate, UvSeamsKeepBothSidesUVs) {
    // catmark_cube.obj has a UV layout with seams: the vertices on a seam
    // edge exist once per side with different (s,t) and the same position.
    ControlMesh cube = test::loadMesh(SUBDISP_MODELS "/opensubdiv/catmark_cube.obj");
    auto sd = test::makeSubdivision(cube);
    TessMesh tm = tessellate(*sd, uniformRates(*sd, 4), Displacement{});
    std::map<int, std::set<std::pair<float, float>>> uvsAtPos;
    for (size_t i = 0; i < tm.numVertices(); ++i) uvsAtPos[tm.posId[i]].insert({tm.UV[i].x, tm.UV[i].y});
    int seamPositions = 0;
    for (auto& [p, s] : uvsAtPos) seamPositions += s.size() > 1;
    EXPECT_GT(seamPositions, 0);
    EXPECT_EQ(tm.numVertices() - tm.numPositions, expectedQuadVertices(cube, 4) - tm.numPositions);
    // Within one face, UVs interpolate continuously: every triangle's UV
    // extent is small (a seam vertex with the other side's UV would jump).
    for (size_t t = 0; t < tm.numTriangles(); ++t) {
        glm::vec2 a = tm.UV[tm.indices[3 * t]], b = tm.UV[tm.indices[3 * t + 1]], c = tm.UV[tm.indices[3 * t + 2]];
        float ext = std::max({glm::length(a - b), glm::length(b - c), glm::length(c - a)});
        ASSERT_LT(ext, 0.2f) << "triangle " << t;
    }
}

TEST(Tessellate, PerEdgeRatesStayWatertight) {
    ControlMesh m = test::loadMesh(SUBDISP_MODELS "/spot/spot_control_mesh.obj");
    auto sd = test::makeSubdivision(m);
    TessRates r;
    r.edge.resize(sd->numEdges());
    for (int e = 0; e < sd->numEdges(); ++e) r.edge[e] = 1 + (e * 7919) % 13;  // arbitrary 1..13
    r.inner.resize(2 * sd->numFaces());
    for (int f = 0; f < sd->numFaces(); ++f) { r.inner[2 * f] = 1 + f % 9; r.inner[2 * f + 1] = 1 + (f * 3) % 11; }
    TessMesh tm = tessellate(*sd, r, Displacement{});
    EXPECT_EQ(countBoundaryEdges(tm), 0);
    EXPECT_TRUE(allFinite(tm));
}

TEST(Tessellate, SameBitsForOneAndManyThreads) {
    ControlMesh m = test::loadMesh(SUBDISP_MODELS "/spot/spot_control_mesh.obj");
    auto sd = test::makeSubdivision(m);
    TessOptions one, many;
    one.threads = 1;
    many.threads = 4;
    TessMesh a = tessellate(*sd, uniformRates(*sd, 8), Displacement{}, one);
    TessMesh b = tessellate(*sd, uniformRates(*sd, 8), Displacement{}, many);
    ASSERT_EQ(a.numVertices(), b.numVertices());
    EXPECT_EQ(0, std::memcmp(a.P.data(), b.P.data(), a.P.size() * sizeof(a.P[0])));
    EXPECT_EQ(0, std::memcmp(a.N.data(), b.N.data(), a.N.size() * sizeof(a.N[0])));
    ASSERT_EQ(a.uvScale.size(), b.uvScale.size());
    EXPECT_EQ(0, std::memcmp(a.uvScale.data(), b.uvScale.data(), a.uvScale.size() * sizeof(a.uvScale[0])));
    EXPECT_EQ(a.indices, b.indices);
}

// The batch path (vectorised kernels) against one
// evalSurface call per point, on the default scene's mesh and map at the
// patch level the pipeline uses, with non-uniform rates (so interiors are
// rectangular grids and edges differ from their faces' inner rates), and on
// Spot (UV seams, extraordinary vertices, no fast kernels at level 0). The
// same mesh, and the same values to rounding: the batch kernels fuse
// multiply-adds where the CPU has them (AVX2, AVX-512), the scalar code does
// not, so positions agree within 1e-12 of their size and the float
// attributes within a few of their ulps, the handedness exactly.
TEST(Tessellate, BatchAndPerPointEvaluationAgreeToRounding) {
    auto img = loadImage(SUBDISP_MODELS "/textures/rocks011/Rocks011_1K-JPG_Displacement.jpg");
    ASSERT_TRUE(img.ok());
    auto hm = HeightMap::fromImage(img.value(), Wrap::Repeat, HeightFilter::CatmullRom);
    ASSERT_TRUE(hm.ok());
    const Displacement disp{&hm.value(), 0.05, 0.5};
    for (const char* path : {"/opensubdiv/catmark_torus.obj", "/spot/spot_control_mesh.obj"}) {
        ControlMesh m = test::loadMesh(std::string(SUBDISP_MODELS) + path);
        auto base = test::makeSubdivision(m);
        auto patches = Subdivision::refined(*base, 2);
        ASSERT_TRUE(patches.ok());
        for (const Subdivision* sd : {base.get(), patches.value().get()}) {
            TessRates r = uniformRates(*sd, 1);
            for (size_t e = 0; e < r.edge.size(); ++e) r.edge[e] = 1 + static_cast<int>((e * 7) % 11);
            for (size_t i = 0; i < r.inner.size(); ++i) r.inner[i] = 2 + static_cast<int>((i * 5) % 13);
            TessOptions perPoint;
            perPoint.batch = false;
            TessMesh a = tessellate(*sd, r, disp), b = tessellate(*sd, r, disp, perPoint);
            ASSERT_EQ(a.numVertices(), b.numVertices()) << path;
            EXPECT_GT(a.numVertices(), 1000u);
            size_t bad = 0;
            for (size_t i = 0; i < a.numVertices(); ++i) {
                const double dp = glm::length(a.P[i] - b.P[i]), size = 1 + glm::length(b.P[i]);
                const float dn = glm::length(a.N[i] - b.N[i]), dt = glm::length(glm::vec3(a.T[i] - b.T[i]));
                const float duv = glm::length(a.UV[i] - b.UV[i]), doff = std::abs(a.offset[i] - b.offset[i]);
                const float dsc = glm::length(a.uvScale[i] - b.uvScale[i]);
                const bool ok = dp <= 1e-12 * size && dn <= 1e-6f && dt <= 1e-6f && a.T[i].w == b.T[i].w &&
                                duv <= 1e-6f * (1 + glm::length(b.UV[i])) && doff <= 1e-6f * (1 + std::abs(b.offset[i])) &&
                                dsc <= 1e-6f * glm::length(b.uvScale[i]);
                if (!ok && bad++ < 3)
                    ADD_FAILURE() << path << " vertex " << i << ": |dP| " << dp << " |dN| " << dn << " |dT| " << dt
                                  << " w " << a.T[i].w << "/" << b.T[i].w << " |dUV| " << duv << " |doffset| " << doff
                                  << " |duvScale| " << dsc;
            }
            EXPECT_EQ(bad, 0u) << path;
            EXPECT_EQ(a.posId, b.posId) << path;
            EXPECT_EQ(a.indices, b.indices) << path;
        }
    }
}

TEST(Tessellate, HolesAndDroppedFacesEmitNothing) {
    ControlMesh m = test::loadMesh(SUBDISP_MODELS "/opensubdiv/catmark_hole_test1.obj");
    auto sd = test::makeSubdivision(m);
    TessStats st;
    TessMesh tm = tessellate(*sd, uniformRates(*sd, 4), Displacement{}, {}, &st);
    EXPECT_EQ(st.facesWithoutLimit, 1);
    EXPECT_EQ(tm.faceTriStart[2] - tm.faceTriStart[1], 0u);  // face 1 is the hole
    EXPECT_EQ(countBoundaryEdges(tm), 4 * 4);                // the hole's rim
    TessRates r = uniformRates(*sd, 4);
    r.drop.assign(sd->numFaces(), 0);
    r.drop[0] = 1;
    TessMesh d = tessellate(*sd, r, Displacement{}, {}, &st);
    EXPECT_EQ(st.facesDropped, 1);
    EXPECT_EQ(d.numTriangles(), tm.numTriangles() - 32);
}

// The output streams are sized without being zeroed (NoInitVector), so every
// element must be written by the tessellator. With glibc's malloc filling
// fresh blocks with 0xfe bytes (and no block taken from mmap, which would be
// zero), an element left unwritten reads as -1.7e38 (a float), 0xfefefefe
// (an index) or a negative id, and fails the checks below, which every
// correct output passes: unit normals and tangents, handedness +-1,
// parameters in Bfr's domain, offsets within the map's range, ids and indices in
// range. Meshes with holes, n-gons, UV seams, non-manifold edges, dropped
// faces; with and without displacement; 1 and 2 threads. (Under
// AddressSanitizer its own malloc fills the first 4 KiB of a block with
// 0xbe bytes instead: a weaker check, but still one.)
TEST(Tessellate, EveryOutputElementIsWritten) {
#ifdef __GLIBC__
    struct Perturb {  // for this test only
        Perturb() {
            mallopt(M_MMAP_THRESHOLD, 32 << 20);  // the largest: blocks come from the heap
            mallopt(M_PERTURB, 0x01);             // fills fresh blocks with 0x01 ^ 0xff
        }
        ~Perturb() {
            mallopt(M_PERTURB, 0);
            mallopt(M_MMAP_THRESHOLD, 128 << 10);  // glibc's default
        }
    } perturb;
#endif
    auto img = loadImage(SUBDISP_MODELS "/textures/rocks011/Rocks011_1K-JPG_Displacement.jpg");
    ASSERT_TRUE(img.ok());
    auto hm = HeightMap::fromImage(img.value(), Wrap::Repeat, HeightFilter::CatmullRom);
    ASSERT_TRUE(hm.ok());
    const Displacement rock{&hm.value(), 0.05, 0.5};
    int checked = 0;
    for (const char* p : {"/opensubdiv/catmark_hole_test1.obj", "/opensubdiv/catmark_nonquads.obj",
                          "/spot/spot_control_mesh.obj", "/opensubdiv/catmark_nonman_edges.obj"}) {
        ControlMesh m = test::loadMesh(std::string(SUBDISP_MODELS) + p);
        auto sd = test::makeSubdivision(m);
        TessRates r = uniformRates(*sd, 1);
        for (size_t e = 0; e < r.edge.size(); ++e) r.edge[e] = 1 + static_cast<int>((e * 5) % 7);
        for (size_t i = 0; i < r.inner.size(); ++i) r.inner[i] = 1 + static_cast<int>((i * 3) % 6);
        r.drop.assign(sd->numFaces(), 0);
        r.drop[sd->numFaces() / 2] = 1;
        for (const Displacement& disp : {Displacement{}, rock})
            for (int threads : {1, 2}) {
                TessOptions o;
                o.threads = threads;
                TessMesh tm = tessellate(*sd, r, disp, o);
                const size_t nv = tm.numVertices();
                ASSERT_GT(nv, 0u) << p;
                ASSERT_EQ(tm.N.size(), nv);
                ASSERT_EQ(tm.posId.size(), nv);
                ASSERT_EQ(tm.uvScale.size(), nv);
                const double maxOff = disp.active() ? disp.maxAbsOffset() : 0.0;
                int bad = 0;
                for (size_t i = 0; i < nv; ++i) {
                    bad += !(std::abs(glm::length(tm.N[i]) - 1.0f) < 1e-4f);
                    bad += !(std::abs(glm::length(glm::vec3(tm.T[i])) - 1.0f) < 1e-4f);
                    bad += !(std::abs(tm.T[i].w) == 1.0f);
                    // Bfr's parameters: [0, 1] for quads, a grid
                    // of sub-faces (at most N per side) for an N-gon.
                    const int sides = tm.face[i] >= 0 && tm.face[i] < sd->numFaces()
                                          ? sd->base().GetFaceVertices(tm.face[i]).size()
                                          : 4;
                    const float pmax = sides == 4 ? 1.0f : static_cast<float>(sides);
                    bad += !(tm.param[i].x >= 0 && tm.param[i].x <= pmax && tm.param[i].y >= 0 && tm.param[i].y <= pmax);
                    bad += !(std::abs(tm.offset[i]) <= maxOff * (1 + 1e-6));
                    bad += !(tm.face[i] >= 0 && tm.face[i] < sd->numFaces());
                    bad += !(tm.posId[i] >= 0 && tm.posId[i] < tm.numPositions);
                    bad += !(std::isfinite(tm.P[i].x) && std::abs(tm.P[i].x) < 1e6 && std::abs(tm.P[i].y) < 1e6 &&
                             std::abs(tm.P[i].z) < 1e6);
                    bad += !(std::isfinite(tm.UV[i].x) && std::abs(tm.UV[i].x) < 1e6 && std::abs(tm.UV[i].y) < 1e6);
                    // A length per unit of texture coordinate: positive, finite.
                    bad += !(tm.uvScale[i].x > 0 && tm.uvScale[i].y > 0 && tm.uvScale[i].x < 1e30f &&
                             tm.uvScale[i].y < 1e30f);
                }
                EXPECT_EQ(bad, 0) << p << " threads " << threads << " displaced " << disp.active();
                int badIndices = 0;
                for (uint32_t idx : tm.indices) badIndices += idx >= nv;
                EXPECT_EQ(badIndices, 0) << p;
                EXPECT_EQ(tm.faceVertStart.back(), nv);
                EXPECT_EQ(3 * static_cast<size_t>(tm.faceTriStart.back()), tm.indices.size());
                ++checked;
            }
    }
    EXPECT_EQ(checked, 16);
}

// A face of many sides (more than a byte of rates): its rates, their count
// and the cache keyed by them hold every side.
TEST(Tessellator, AFaceOfThreeHundredSidesTessellatesWhole) {
    ControlMesh m;
    const int n = 300;
    for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * i / n;
        m.positions.push_back({std::cos(a), std::sin(a), 0.1 * std::sin(3 * a)});
        m.faceVerts.push_back(i);
    }
    m.faceSizes.push_back(n);
    auto sd = test::makeSubdivision(m);
    ASSERT_TRUE(sd);
    for (int rate : {1, 2, 3}) {
        // Edge rates that differ along the rim: each side must get its own.
        TessRates r = uniformRates(*sd, rate);
        int64_t rim = 0;
        for (int e = 0; e < sd->numEdges(); ++e) {
            r.edge[e] = rate + e % 3;
            rim += r.edge[e];
        }
        TessMesh a = tessellate(*sd, r, Displacement{});
        EXPECT_TRUE(allFinite(a)) << "rate " << rate;
        EXPECT_EQ(countBoundaryEdges(a), rim) << "rate " << rate;
        Tessellator inc(*sd, Displacement{});
        const TessMesh& b = inc.run(r);
        ASSERT_EQ(a.numVertices(), b.numVertices()) << "rate " << rate;
        EXPECT_EQ(a.indices, b.indices) << "rate " << rate;
        TessStats again;
        inc.run(r, {}, &again);
        EXPECT_EQ(again.pointsEvaluated, 0) << "rate " << rate;
    }
}

// Every face's triangles are Bfr's for that face's rates: each corner of
// each triangle lies on the limit surface at the coordinates Bfr's
// Tessellation gives for it (built here, per face, independently of the
// Tessellator's numbering and facet remapping). Rates vary per
// edge and face, so many distinct sets of rates are covered, on quads,
// triangles and an n-gon.
TEST(Tessellate, TrianglesAreBfrsForEveryFacesRates) {
    for (const char* name : {"catmark_torus.obj", "catmark_fvar_bound1.obj", "catmark_nonquads.obj"}) {
        ControlMesh m = test::loadMesh(std::string(SUBDISP_MODELS "/opensubdiv/") + name);
        auto sd = test::makeSubdivision(m);
        // Edge rates varying per edge, or all equal (sets that differ only in
        // their inner rates).
        for (bool equalEdges : {false, true}) {
            TessRates r;
            r.edge.resize(sd->numEdges());
            for (int e = 0; e < sd->numEdges(); ++e) r.edge[e] = equalEdges ? 5 : 1 + (7 * e) % 9;
            r.inner.resize(2 * static_cast<size_t>(sd->numFaces()));
            for (int f = 0; f < sd->numFaces(); ++f) {
                r.inner[2 * f] = 1 + (5 * f) % 7;
                r.inner[2 * f + 1] = 1 + (3 * f) % 8;
            }
            for (int threads : {1, 2}) {
                TessOptions to;
                to.threads = threads;
                const TessMesh tm = tessellate(*sd, r, Displacement{}, to);
                FaceEvaluator ev(*sd);
                std::set<std::vector<int>> distinct;
                Bfr::Tessellation::Options topts;
                topts.SetFacetSize(3);
                for (int f = 0; f < sd->numFaces(); ++f) {
                    if (!sd->faceHasLimit(f)) continue;
                    ASSERT_TRUE(ev.bind(f));
                    // Bfr's rate layout: edge rates, then 1 (non-quad) or 2 inner rates.
                    auto fe = sd->base().GetFaceEdges(f);
                    std::vector<int> rates;
                    for (int i = 0; i < fe.size(); ++i) rates.push_back(r.edge[fe[i]]);
                    const bool quad = ev.parameterization().GetType() == Bfr::Parameterization::QUAD;
                    rates.push_back(r.inner[2 * f]);
                    if (quad) rates.push_back(r.inner[2 * f + 1]);
                    distinct.insert(rates);
                    Bfr::Tessellation tess(ev.parameterization(), static_cast<int>(rates.size()), rates.data(), topts);
                    std::vector<double> coords(2 * static_cast<size_t>(tess.GetNumCoords()));
                    tess.GetCoords(coords.data());
                    std::vector<int> facets(3 * static_cast<size_t>(tess.GetNumFacets()));
                    tess.GetFacets(facets.data());
                    ASSERT_EQ(tm.faceTriStart[f + 1] - tm.faceTriStart[f], static_cast<uint32_t>(tess.GetNumFacets()))
                        << name << " face " << f;
                    for (size_t k = 0; k < facets.size(); ++k) {
                        const uint32_t v = tm.indices[3 * static_cast<size_t>(tm.faceTriStart[f]) + k];
                        LimitSample ls;
                        ev.evaluate(coords[2 * facets[k]], coords[2 * facets[k] + 1], ls, false);
                        ASSERT_LT(glm::length(tm.P[v] - ls.P), 1e-9)
                            << name << " face " << f << " corner " << k << " threads " << threads;
                    }
                }
                EXPECT_GT(distinct.size(), 8u) << name;  // the rates really do vary from face to face
            }
        }
    }
}

// The phase timings are laps of one clock whose last lap ends the run: each
// is non-negative, and they add up to the whole run (to rounding; a lap not
// reported among the five would be missing from the sum). A re-run with the
// same rates evaluates nothing.
TEST(Tessellator, PhaseTimingsAddUpToTheRun) {
    ControlMesh m = test::loadMesh(SUBDISP_MODELS "/opensubdiv/catmark_torus.obj");
    auto sd = test::makeSubdivision(m);
    Tessellator inc(*sd, Displacement{});
    const TessRates r = uniformRates(*sd, 24);
    TessStats first, again;
    inc.run(r, {}, &first);
    inc.run(r, {}, &again);
    for (const TessStats* st : {&first, &again}) {
        const double parts[] = {st->msPrepare, st->msBind, st->msNumber, st->msEvaluate, st->msWrite};
        double sum = 0;
        for (double x : parts) {
            EXPECT_GE(x, 0.0);
            sum += x;
        }
        EXPECT_NEAR(sum, st->milliseconds, 1e-9 * (1 + st->milliseconds));
    }
    EXPECT_EQ(first.pointsEvaluated, static_cast<int64_t>(inc.mesh().numVertices()));
    EXPECT_EQ(again.pointsEvaluated, 0);
}

// Rates that grow at every run move every cached block to the end of the
// pool; the pool is compacted (bounded by a small multiple of what the run
// needs) and the output stays the bits of a fresh tessellation.
TEST(Tessellator, GrowingRatesCompactTheCacheAndMatchFresh) {
    ControlMesh m = test::loadMesh(SUBDISP_MODELS "/opensubdiv/catmark_torus.obj");
    auto sd = test::makeSubdivision(m);
    Tessellator inc(*sd, Displacement{});
    size_t peak = 0;
    for (int rate = 2; rate <= 14; ++rate) {
        TessRates r = uniformRates(*sd, rate);
        const TessMesh& a = inc.run(r);
        TessMesh b = tessellate(*sd, r, Displacement{});
        ASSERT_EQ(a.numVertices(), b.numVertices()) << "rate " << rate;
        EXPECT_EQ(0, std::memcmp(a.P.data(), b.P.data(), a.P.size() * sizeof(a.P[0]))) << "rate " << rate;
        EXPECT_EQ(0, std::memcmp(a.N.data(), b.N.data(), a.N.size() * sizeof(a.N[0]))) << "rate " << rate;
        EXPECT_EQ(0, std::memcmp(a.uvScale.data(), b.uvScale.data(), a.uvScale.size() * sizeof(a.uvScale[0])))
            << "rate " << rate;
        EXPECT_EQ(a.indices, b.indices) << "rate " << rate;
        // Without compaction the pool would hold the sum of every rate's
        // blocks so far (about rate/3 times what this run needs).
        EXPECT_LE(inc.cachedPoints(), 3 * a.numVertices() + 4096) << "rate " << rate;
        EXPECT_GE(inc.cachedPoints(), a.numVertices() / 2) << "rate " << rate;
        peak = std::max(peak, inc.cachedPoints());
    }
    // Back to a low rate: nothing is lost (and the cache does not grow).
    TessRates low = uniformRates(*sd, 3);
    const TessMesh& a = inc.run(low);
    TessMesh b = tessellate(*sd, low, Displacement{});
    ASSERT_EQ(a.numVertices(), b.numVertices());
    EXPECT_EQ(0, std::memcmp(a.P.data(), b.P.data(), a.P.size() * sizeof(a.P[0])));
    EXPECT_LE(inc.cachedPoints(), peak);
}

// Rates that grow for a random part of the faces at each run (as the
// adaptive rule's passes do): the pool's blocks end up interleaved, some in
// place, some moved to the end, and the compaction slides them down over
// the abandoned space in place. Every run is a fresh tessellation's bits,
// and the pool shrinks when it compacts.
TEST(Tessellator, PartlyGrowingRatesCompactInPlaceAndMatchFresh) {
    ControlMesh m = test::loadMesh(SUBDISP_MODELS "/spot/spot_control_mesh.obj");
    auto sd = test::makeSubdivision(m);
    Tessellator inc(*sd, Displacement{});
    TessRates r = uniformRates(*sd, 2);
    std::mt19937 rng(11);
    int compactions = 0;
    size_t before = 0;
    for (int step = 0; step < 14; ++step) {
        for (int f = 0; f < sd->numFaces(); ++f)
            if (rng() % 3 == 0) {
                r.inner[2 * f] += 1 + rng() % 3;
                r.inner[2 * f + 1] += 1 + rng() % 2;
                for (int e : sd->base().GetFaceEdges(f)) r.edge[e] = std::max(r.edge[e], 1 + static_cast<int>(rng() % 12));
            }
        const TessMesh& a = inc.run(r);
        TessMesh b = tessellate(*sd, r, Displacement{});
        ASSERT_EQ(a.numVertices(), b.numVertices()) << "step " << step;
        EXPECT_EQ(0, std::memcmp(a.P.data(), b.P.data(), a.P.size() * sizeof(a.P[0]))) << "step " << step;
        EXPECT_EQ(0, std::memcmp(a.T.data(), b.T.data(), a.T.size() * sizeof(a.T[0]))) << "step " << step;
        EXPECT_EQ(0, std::memcmp(a.param.data(), b.param.data(), a.param.size() * sizeof(a.param[0])));
        EXPECT_EQ(a.indices, b.indices) << "step " << step;
        EXPECT_LE(inc.cachedPoints(), 2 * a.numVertices() + 4096) << "step " << step;
        compactions += inc.cachedPoints() < before;
        before = inc.cachedPoints();
    }
    EXPECT_GE(compactions, 2);
}

// The incremental Tessellator reuses what did not change and gives the same
// bits as a fresh tessellation, for any sequence of rate changes.
TEST(Tessellator, IncrementalRunsMatchFreshTessellations) {
    for (const char* p : {"/spot/spot_control_mesh.obj", "/opensubdiv/catmark_cube.obj", "/opensubdiv/catmark_nonquads.obj"}) {
        ControlMesh m = test::loadMesh(std::string(SUBDISP_MODELS) + p);
        auto sd = test::makeSubdivision(m);
        Tessellator inc(*sd, Displacement{});
        TessRates r = uniformRates(*sd, 2);
        r.drop.assign(sd->numFaces(), 0);
        int64_t firstEvaluated = 0;
        for (int step = 0; step < 5; ++step) {
            if (step > 0) {
                // Change a few edges and faces, drop one face.
                for (int e = step; e < sd->numEdges(); e += 7) r.edge[e] = 1 + (e + step) % 6;
                for (int f = step; f < sd->numFaces(); f += 5) r.inner[2 * f] = r.inner[2 * f + 1] = 1 + (f * step) % 5;
                r.drop[step % sd->numFaces()] ^= 1;
            }
            TessStats si, sf;
            const TessMesh& a = inc.run(r, {}, &si);
            TessMesh b = tessellate(*sd, r, Displacement{}, {}, &sf);
            ASSERT_EQ(a.numVertices(), b.numVertices()) << p << " step " << step;
            EXPECT_EQ(0, std::memcmp(a.P.data(), b.P.data(), a.P.size() * sizeof(a.P[0]))) << p << " step " << step;
            EXPECT_EQ(0, std::memcmp(a.N.data(), b.N.data(), a.N.size() * sizeof(a.N[0])));
            EXPECT_EQ(0, std::memcmp(a.T.data(), b.T.data(), a.T.size() * sizeof(a.T[0])));
            EXPECT_EQ(0, std::memcmp(a.UV.data(), b.UV.data(), a.UV.size() * sizeof(a.UV[0])));
            EXPECT_EQ(0, std::memcmp(a.uvScale.data(), b.uvScale.data(), a.uvScale.size() * sizeof(a.uvScale[0])));
            EXPECT_EQ(a.indices, b.indices);
            EXPECT_EQ(a.posId, b.posId);
            EXPECT_EQ(a.face, b.face);
            EXPECT_EQ(0, std::memcmp(a.param.data(), b.param.data(), a.param.size() * sizeof(a.param[0])));
            EXPECT_EQ(a.offset, b.offset);
            EXPECT_EQ(countBoundaryEdges(a), countBoundaryEdges(b));
            if (step == 0) firstEvaluated = si.pointsEvaluated;
            else EXPECT_LT(si.pointsEvaluated, sf.pointsEvaluated) << p << " step " << step;  // reuse happened
        }
        // Unchanged rates: nothing to evaluate.
        TessStats again;
        inc.run(r, {}, &again);
        EXPECT_EQ(again.pointsEvaluated, 0) << p;
        EXPECT_GT(firstEvaluated, 0);
    }
}

// The renderer's packed vertices are the streams, converted: positions
// relative to the centre of their bounds (to float rounding), every other
// attribute bit for bit, the analytic UV scale where the mesh has it and the
// estimate from the triangles where it does not; the same bytes on 1 or 2
// threads.
TEST(PackVertices, AreTheStreamsRelativeToTheirCentre) {
    ControlMesh cm = test::loadMesh(SUBDISP_MODELS "/spot/spot_control_mesh.obj");
    auto sd = test::makeSubdivision(cm);
    ASSERT_TRUE(sd);
    auto img = loadImage(SUBDISP_MODELS "/textures/rocks011/Rocks011_1K-JPG_Displacement.jpg");
    ASSERT_TRUE(img.ok());
    auto hm = HeightMap::fromImage(img.value());
    ASSERT_TRUE(hm.ok());
    TessMesh m = tessellate(*sd, uniformRates(*sd, 24), Displacement{&hm.value(), 0.03, 0.5});
    const size_t nv = m.numVertices();
    ASSERT_GT(nv, 100000u);  // several chunks of the parallel loops
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const glm::dvec3& p : m.P) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const double extent = glm::length(hi - lo);
    PackedVertices one = packVertices(m, 1), two = packVertices(m, 2);
    ASSERT_EQ(one.vertices.size(), nv);
    ASSERT_EQ(two.vertices.size(), nv);
    EXPECT_EQ(0, std::memcmp(one.vertices.data(), two.vertices.data(), nv * sizeof(GpuVertex)));
    EXPECT_EQ(one.origin, 0.5 * (lo + hi));
    double worstP = 0;
    size_t mismatched = 0;
    for (size_t i = 0; i < nv; ++i) {
        const GpuVertex& v = one.vertices[i];
        worstP = std::max(worstP, glm::length(glm::dvec3(v.p[0], v.p[1], v.p[2]) + one.origin - m.P[i]));
        const float want[] = {m.N[i].x, m.N[i].y, m.N[i].z, m.T[i].x, m.T[i].y, m.T[i].z, m.T[i].w,
                              m.UV[i].x, m.UV[i].y, m.uvScale[i].x, m.uvScale[i].y, m.offset[i]};
        mismatched += std::memcmp(v.n, want, sizeof want) != 0;
    }
    EXPECT_LT(worstP, 1e-6 * extent);
    EXPECT_EQ(mismatched, 0u);
    // Without the stream: the triangles' estimate.
    TessMesh bare = m;
    bare.uvScale.clear();
    PackedVertices est = packVertices(bare, 2);
    std::vector<glm::vec2> fromTriangles = uvScalesFromTriangles(bare);
    ASSERT_EQ(est.vertices.size(), nv);
    size_t differ = 0;
    for (size_t i = 0; i < nv; ++i)
        differ += est.vertices[i].uvScale[0] != fromTriangles[i].x || est.vertices[i].uvScale[1] != fromTriangles[i].y;
    EXPECT_EQ(differ, 0u);
    EXPECT_TRUE(packVertices(TessMesh{}).vertices.empty());
}

// countBoundaryEdges (a counting sort by the lower position id) against a
// std::map of every undirected side, on tessellations with boundaries,
// holes, non-manifold edges and seams, and on a hand-made mesh with a side
// shared by three triangles and a degenerate triangle.
TEST(Tessellate, BoundaryEdgesAreTheSidesUsedOnce) {
    auto byMap = [](const TessMesh& m) {
        std::map<std::pair<int32_t, int32_t>, int> uses;
        for (size_t t = 0; t + 2 < m.indices.size(); t += 3)
            for (int k = 0; k < 3; ++k) {
                const int32_t a = m.posId[m.indices[t + k]], b = m.posId[m.indices[t + (k + 1) % 3]];
                if (a != b) ++uses[{std::min(a, b), std::max(a, b)}];
            }
        int64_t once = 0;
        for (const auto& [side, n] : uses) once += n == 1;
        return once;
    };
    int withBoundary = 0;
    for (const char* p : {"/opensubdiv/catmark_hole_test1.obj", "/opensubdiv/catmark_nonman_edges.obj",
                          "/opensubdiv/catmark_fvar_bound0.obj", "/opensubdiv/catmark_tent.obj",
                          "/spot/spot_control_mesh.obj"}) {
        ControlMesh cm = test::loadMesh(std::string(SUBDISP_MODELS) + p);
        auto sd = test::makeSubdivision(cm);
        ASSERT_TRUE(sd) << p;
        for (int rate : {1, 3, 8}) {
            const TessMesh m = tessellate(*sd, uniformRates(*sd, rate), Displacement{});
            const int64_t want = byMap(m);
            EXPECT_EQ(countBoundaryEdges(m), want) << p << " rate " << rate;
            withBoundary += want > 0;
        }
    }
    EXPECT_GE(withBoundary, 6);  // the open meshes are open at every rate
    // Positions 0-4: triangles (0,1,2), (1,0,3), (0,1,4) share the side 0-1;
    // (2,2,3) is degenerate. Sides used once: 1-2, 0-2, 0-3, 1-3, 0-4, 1-4,
    // and 2-3 twice (the degenerate triangle's two real sides).
    TessMesh h;
    h.posId = {0, 1, 2, 3, 4, 2};
    h.numPositions = 5;
    h.indices = {0, 1, 2, 1, 0, 3, 0, 1, 4, 2, 5, 3};
    EXPECT_EQ(byMap(h), 6);
    EXPECT_EQ(countBoundaryEdges(h), 6);
}

// The PLY writer fills fixed-size records in parallel: its file is, byte for
// byte, the header and the records appended field by field in order (the
// serial writer it replaced), for a patch-level mesh (parameters mapped back
// to the base faces) large enough to be split across threads.
TEST(WritePly, FileIsTheRecordsInOrder) {
    ControlMesh cm = test::loadMesh(SUBDISP_MODELS "/spot/spot_control_mesh.obj");
    auto base = test::makeSubdivision(cm);
    auto sd = Subdivision::refined(*base, 2);
    ASSERT_TRUE(sd.ok());
    const Subdivision& s = *sd.value();
    const TessMesh m = tessellate(s, uniformRates(s, 6), Displacement{});
    ASSERT_GT(m.numVertices(), 100000u);
    const std::string path = (std::filesystem::temp_directory_path() / "subdisp_test_write.ply").string();
    ASSERT_TRUE(writePly(m, path, &s).ok());
    std::ifstream in(path, std::ios::binary);
    const std::string got((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::string want = "ply\nformat binary_little_endian 1.0\ncomment subdisp tessellation\nelement vertex " +
                       std::to_string(m.numVertices()) +
                       "\nproperty double x\nproperty double y\nproperty double z\nproperty float nx\n"
                       "property float ny\nproperty float nz\nproperty float s\nproperty float t\n"
                       "property int base_face\nproperty double pu\nproperty double pv\nproperty int pos_id\nelement face " +
                       std::to_string(m.numTriangles()) + "\nproperty list uchar int vertex_indices\nend_header\n";
    auto put = [&](auto v) { want.append(reinterpret_cast<const char*>(&v), sizeof v); };
    for (size_t i = 0; i < m.numVertices(); ++i) {
        put(m.P[i].x), put(m.P[i].y), put(m.P[i].z), put(m.N[i].x), put(m.N[i].y), put(m.N[i].z);
        put(m.UV[i].x), put(m.UV[i].y);
        const glm::dvec2 uv = s.toBaseParam(m.face[i], glm::dvec2(m.param[i]));
        put(static_cast<int32_t>(s.baseFaceOf(m.face[i]))), put(uv.x), put(uv.y), put(m.posId[i]);
    }
    for (size_t t = 0; t < m.numTriangles(); ++t) {
        put(static_cast<uint8_t>(3));
        for (int k = 0; k < 3; ++k) put(static_cast<int32_t>(m.indices[3 * t + k]));
    }
    ASSERT_EQ(got.size(), want.size());
    EXPECT_TRUE(got == want);
    std::filesystem::remove(path);
}

// Rates whose mesh 32-bit indices cannot hold are an error before anything
// is allocated for it: uniform 2^10 on the car (1,575 faces) is about 1.65
// G vertices and 3.3 G triangles. (It used to wrap the triangle offsets and
// write past the index array.) The count is the sum of the faces' own
// counts, so exactly (rate + 1)^2 points and 2 rate^2 triangles per quad.
TEST(Tessellate, RatesTooLargeToIndexThrowBeforeAllocating) {
    ControlMesh m = test::loadMesh(SUBDISP_MODELS "/opensubdiv/catmark_car.obj");
    auto sd = test::makeSubdivision(m);
    ASSERT_TRUE(sd);
    int64_t quads = 0;
    for (int f = 0; f < sd->numFaces(); ++f) quads += sd->base().GetFaceVertices(f).size() == 4;
    ASSERT_EQ(quads, sd->numFaces());  // the counts below are those of quads
    const int64_t r = 1024;
    try {
        (void)tessellate(*sd, uniformRates(*sd, static_cast<int>(r)), Displacement{});
        FAIL() << "no exception";
    } catch (const TessellationTooLarge& e) {
        const std::string want = "about " + std::to_string(quads * (r + 1) * (r + 1)) + " vertices and " +
                                 std::to_string(quads * 2 * r * r) + " triangles";
        EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
    }
    // The same rates through a Tessellator that holds a tessellation: it
    // throws before changing anything, so its next run is still exact
    // (incremental from rate 2 to 3, against a fresh one).
    Tessellator t(*sd, Displacement{});
    (void)t.run(uniformRates(*sd, 2));
    EXPECT_THROW(t.run(uniformRates(*sd, static_cast<int>(r))), TessellationTooLarge);
    const TessMesh& ok = t.run(uniformRates(*sd, 3));
    const TessMesh fresh = tessellate(*sd, uniformRates(*sd, 3), Displacement{});
    EXPECT_EQ(ok.numVertices(), fresh.numVertices());
    EXPECT_EQ(ok.indices, fresh.indices);
    EXPECT_EQ(0, std::memcmp(ok.P.data(), fresh.P.data(), ok.P.size() * sizeof(ok.P[0])));
}

// Rates whose output would not fit in memory throw before anything is
// allocated (the kernel killed the process part way: `render --tolerance
// 1e-30 --max-rate 4096`), with the bytes they need, and leave a Tessellator
// as it was. TessOptions::memoryLimitBytes stands for a small machine.
TEST(Tessellate, RatesTooLargeForMemoryThrowBeforeAllocating) {
    ControlMesh m = test::loadMesh(SUBDISP_MODELS "/opensubdiv/catmark_cube.obj");
    auto sd = test::makeSubdivision(m);
    ASSERT_TRUE(sd);
    TessOptions small;
    small.memoryLimitBytes = uint64_t(1) << 20;
    const TessRates big = uniformRates(*sd, 64);  // 6 quads: about 25,000 vertices, 2.2 MiB of output
    try {
        (void)tessellate(*sd, big, Displacement{}, small);
        FAIL() << "no exception";
    } catch (const TessellationTooLarge& e) {
        EXPECT_NE(std::string(e.what()).find("more than the 0.00098 GiB of memory allowed"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(" triangles need "), std::string::npos) << e.what();
    }
    // Within the limit, and with the machine's limit, the same rates work.
    EXPECT_GT(tessellate(*sd, uniformRates(*sd, 8), Displacement{}, small).numVertices(), 0u);
    // (the closed cube's welded positions: 6 interiors, 12 edges, 8 corners)
    EXPECT_EQ(tessellate(*sd, big, Displacement{}).numPositions, 6 * 63 * 63 + 12 * 63 + 8);
    // A Tessellator that threw runs on exactly.
    Tessellator t(*sd, Displacement{});
    (void)t.run(uniformRates(*sd, 2), small);
    EXPECT_THROW(t.run(big, small), TessellationTooLarge);
    const TessMesh& ok = t.run(uniformRates(*sd, 3), small);
    const TessMesh fresh = tessellate(*sd, uniformRates(*sd, 3), Displacement{});
    EXPECT_EQ(ok.indices, fresh.indices);
    EXPECT_EQ(0, std::memcmp(ok.P.data(), fresh.P.data(), ok.P.size() * sizeof(ok.P[0])));
}

// Shared tessellation patterns (one per parameterization and set of rates,
// kept across runs) give the bits of one pattern per face: for any sequence
// of rates, with every new pattern kept, with a budget that only some fit
// (the other faces make their own), and without patterns. Faces with equal
// rates share: a uniform level of an all-quad mesh is one pattern.
TEST(Tessellator, SharedPatternsGiveThePerFaceMesh) {
    for (const char* p : {"/opensubdiv/catmark_cube.obj", "/opensubdiv/catmark_nonquads.obj", "/spot/spot_control_mesh.obj"}) {
        ControlMesh m = test::loadMesh(std::string(SUBDISP_MODELS) + p);
        auto sd = test::makeSubdivision(m);
        Tessellator shared(*sd, Displacement{}), budget(*sd, Displacement{}), own(*sd, Displacement{});
        TessOptions sharedOpts, budgetOpts, ownOpts;
        budgetOpts.patternBudgetBytes = 6000;  // a few small patterns
        ownOpts.patterns = false;
        TessRates r = uniformRates(*sd, 3);
        std::vector<TessRates> sequence = {r};
        for (int step = 1; step < 5; ++step) {
            for (int e = step; e < sd->numEdges(); e += 3) r.edge[e] = 1 + (e * step) % 7;
            for (int f = step; f < sd->numFaces(); f += 2) r.inner[2 * f] = 1 + (f + step) % 6;
            sequence.push_back(r);
        }
        sequence.push_back(sequence[1]);  // rates met before: their patterns are kept
        size_t budgetKept = 0;
        bool budgetShort = false;
        for (size_t step = 0; step < sequence.size(); ++step) {
            const TessMesh& a = shared.run(sequence[step], sharedOpts);
            const TessMesh& b = budget.run(sequence[step], budgetOpts);
            const TessMesh& c = own.run(sequence[step], ownOpts);
            for (const TessMesh* x : {&b, &c}) {
                ASSERT_EQ(a.numVertices(), x->numVertices()) << p << " step " << step;
                EXPECT_EQ(0, std::memcmp(a.P.data(), x->P.data(), a.P.size() * sizeof(a.P[0]))) << p << " step " << step;
                EXPECT_EQ(0, std::memcmp(a.N.data(), x->N.data(), a.N.size() * sizeof(a.N[0])));
                EXPECT_EQ(0, std::memcmp(a.UV.data(), x->UV.data(), a.UV.size() * sizeof(a.UV[0])));
                EXPECT_EQ(0, std::memcmp(a.param.data(), x->param.data(), a.param.size() * sizeof(a.param[0])));
                EXPECT_EQ(a.indices, x->indices) << p << " step " << step;
                EXPECT_EQ(a.posId, x->posId);
            }
            if (step == 0) {
                // Uniform rates: one pattern per kind of face (quads; each n-gon size).
                std::set<int> kinds;
                for (int f = 0; f < sd->numFaces(); ++f) kinds.insert(sd->base().GetFaceVertices(f).size());
                EXPECT_EQ(shared.cachedPatterns(), kinds.size()) << p;
            }
            EXPECT_GT(shared.cachedPatterns(), 0u);
            EXPECT_LE(shared.cachedPatterns(), static_cast<size_t>(sd->numFaces()) * (step + 1));
            EXPECT_LE(budget.cachedPatternBytes(), budgetOpts.patternBudgetBytes);
            EXPECT_EQ(own.cachedPatterns(), 0u);
            budgetKept = std::max(budgetKept, budget.cachedPatterns());
            budgetShort = budgetShort || budget.cachedPatterns() < shared.cachedPatterns();
        }
        EXPECT_GT(budgetKept, 0u) << p;  // the budget held some patterns
        EXPECT_TRUE(budgetShort) << p;   // and not all
        // The revisited rates made no new pattern.
        const size_t before = shared.cachedPatterns();
        shared.run(sequence[2], sharedOpts);
        EXPECT_EQ(shared.cachedPatterns(), before) << p;
        // A one-shot tessellate() shares none (tested above: its mesh is the
        // per-face one), and a budget of 0 keeps none.
        Tessellator none(*sd, Displacement{});
        TessOptions zero;
        zero.patternBudgetBytes = 0;
        none.run(sequence[3], zero);
        EXPECT_EQ(none.cachedPatterns(), 0u);
        // A full budget is not kept for ever: after a run that found no room
        // for some faces' patterns, the next run starts afresh, so the new
        // view's patterns are kept, not the old view's.
        const TessRates small = uniformRates(*sd, 2);
        Tessellator probe(*sd, Displacement{});
        probe.run(small);
        TessOptions fits;  // room for exactly the small view's patterns
        fits.patternBudgetBytes = probe.cachedPatternBytes();
        Tessellator cycle(*sd, Displacement{});
        TessStats st;
        cycle.run(sequence[4], fits, &st);
        ASSERT_GT(st.facesWithOwnPattern, 0) << p;  // the budget overflowed
        cycle.run(small, fits, &st);
        EXPECT_GT(st.patternsMade, 0) << p;
        cycle.run(small, fits, &st);
        EXPECT_EQ(st.patternsMade, 0) << p;
        EXPECT_EQ(st.facesWithOwnPattern, 0) << p;  // every face shares a kept pattern
        // (and a one-shot run makes its own for every face it tessellates)
        TessStats one;
        tessellate(*sd, small, Displacement{}, {}, &one);
        EXPECT_EQ(one.patternsMade, 0);
        EXPECT_GT(one.facesWithOwnPattern, 0);
    }
}

// countBoundaryEdges also counts the edges of more than two triangles (a
// triangle emitted twice, a non-manifold fin), which it used to pass over.
TEST(Tessellate, EdgesOfMoreThanTwoTrianglesAreCounted) {
    TessMesh m;
    m.numPositions = 5;
    for (int32_t p : {0, 1, 2, 3, 4}) m.posId.push_back(p);
    m.P.resize(5);
    // A closed tetrahedron (0 1 2 3), then one fin (0 1 4) on its edge 0-1.
    for (uint32_t i : {0u, 2u, 1u, 0u, 1u, 3u, 1u, 2u, 3u, 0u, 3u, 2u}) m.indices.push_back(i);
    int64_t over = -1;
    EXPECT_EQ(countBoundaryEdges(m, &over), 0);
    EXPECT_EQ(over, 0);
    for (uint32_t i : {0u, 1u, 4u}) m.indices.push_back(i);
    EXPECT_EQ(countBoundaryEdges(m, &over), 2);  // 1-4 and 4-0
    EXPECT_EQ(over, 1);                          // 0-1: three triangles
    for (uint32_t i : {0u, 4u, 1u}) m.indices.push_back(i);  // the fin again, reversed
    EXPECT_EQ(countBoundaryEdges(m, &over), 0);
    EXPECT_EQ(over, 1);
}
