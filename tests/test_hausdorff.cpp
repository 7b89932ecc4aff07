// Object-space distances (Embree point queries) against closed forms. Embree
// holds the mesh in float, relative to the centre given: distances agree to
// float rounding of unit-sized coordinates (kTol).
#include <gtest/gtest.h>

#include <cmath>

#include "core/hausdorff.h"

using namespace subdisp;

namespace {
constexpr double kTol = 1e-6;

// An n x n grid of quads (two triangles each) over [0,1]^2 at height z,
// wound counter-clockwise seen from +z (or clockwise when flipped).
void grid(int n, double z, bool flip, std::vector<glm::dvec3>& P, std::vector<uint32_t>& idx) {
    P.clear();
    idx.clear();
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) P.push_back({double(i) / n, double(j) / n, z});
    auto at = [&](int i, int j) { return static_cast<uint32_t>(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            if (flip) idx.insert(idx.end(), {a, c, b, a, d, c});
            else idx.insert(idx.end(), {a, b, c, a, c, d});
        }
}
}  // namespace

TEST(Hausdorff, ParallelPlanesAreTheirSeparationApart) {
    std::vector<glm::dvec3> aP, bP;
    std::vector<uint32_t> aI, bI;
    grid(3, 0.25, false, aP, aI);
    grid(7, 0.0, false, bP, bI);
    ClosestPointQuery q(bP, bI, glm::dvec3(0.5, 0.5, 0));
    DistanceStats s = sampleDistance(aP, aI, q, 1000, 7);
    EXPECT_EQ(s.samples, 16 + 1000);  // every vertex (16 <= 1000), then the random points
    EXPECT_NEAR(s.max, 0.25, kTol);
    EXPECT_NEAR(s.mean, 0.25, kTol);
    EXPECT_NEAR(s.rms, 0.25, kTol);
}

TEST(Hausdorff, ClosestPointOffTheCornerIsTheCorner) {
    std::vector<glm::dvec3> P;
    std::vector<uint32_t> I;
    grid(2, 0.0, false, P, I);
    ClosestPointQuery q(P, I, glm::dvec3(0));
    EXPECT_NEAR(q.distance({-0.3, -0.4, 0.0}), 0.5, kTol);
    EXPECT_NEAR(q.distance({1.2, 0.5, 0.3}), std::hypot(0.2, 0.3), kTol);
    EXPECT_NEAR(q.distance({0.3, 0.7, -2.0}), 2.0, kTol);
}

TEST(Hausdorff, FilterSeesPositionAndNormal) {
    std::vector<glm::dvec3> aP, bP;
    std::vector<uint32_t> aI, bI;
    grid(4, 0.1, false, aP, aI);
    grid(4, 0.0, false, bP, bI);
    ClosestPointQuery q(bP, bI, glm::dvec3(0));
    auto up = [](const glm::dvec3&, const glm::dvec3& n) { return n.z > 0.99; };
    EXPECT_EQ(sampleDistance(aP, aI, q, 500, 3, up).samples, 25 + 500);
    std::vector<glm::dvec3> fP;
    std::vector<uint32_t> fI;
    grid(4, 0.1, true, fP, fI);  // the same plane facing -z: nothing passes
    EXPECT_EQ(sampleDistance(fP, fI, q, 500, 3, up).samples, 0);
    // Position: only the half x < 0.5 (vertices at x = 0, 0.25; about half the random points).
    auto left = [](const glm::dvec3& p, const glm::dvec3&) { return p.x < 0.5; };
    DistanceStats h = sampleDistance(aP, aI, q, 2000, 5, left);
    EXPECT_GT(h.samples, 10 + 800);
    EXPECT_LT(h.samples, 10 + 1200);
    EXPECT_NEAR(h.max, 0.1, kTol);
}

TEST(Hausdorff, DenseMeshesSampleEveryKthVertex) {
    std::vector<glm::dvec3> aP, bP;
    std::vector<uint32_t> aI, bI;
    grid(99, 0.0, false, aP, aI);  // 10,000 vertices
    grid(1, 0.0, false, bP, bI);
    ClosestPointQuery q(bP, bI, glm::dvec3(0));
    DistanceStats s = sampleDistance(aP, aI, q, 1000, 1);
    EXPECT_EQ(s.samples, 1000 + 1000);  // stride 10 over 10,000 vertices, then 1000 random points
    EXPECT_LT(s.max, kTol);
}
