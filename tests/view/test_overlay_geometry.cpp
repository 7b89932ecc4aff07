// Overlay geometry of the viewer (src/apps/subdisp-view/overlay_geometry.h),
// against independent computations: the frustum's corners project to the
// image corners, glyphs have the requested length along the frame vectors,
// and the edge-rate curves start and end on the tessellation's corner
// points (displaced or not) with the colour of their rate.
#include <gtest/gtest.h>

#include <cmath>
#include <span>

#include <glm/geometric.hpp>

#include "core/io_mesh.h"
#include "core/subdivision.h"
#include "core/tessellate.h"
#include "overlay_geometry.h"

namespace subdisp::view {
namespace {

std::unique_ptr<Subdivision> cube() {
    auto m = readMesh(SUBDISP_MODELS "/opensubdiv/catmark_cube.obj");
    EXPECT_TRUE(m.ok()) << (m.ok() ? "" : m.error().message);
    auto sd = Subdivision::create(m->mesh);
    EXPECT_TRUE(sd.ok());
    return std::move(sd.value());
}

// The point of `pts` nearest to p (pts not empty).
glm::dvec3 nearestPoint(const glm::dvec3& p, std::span<const glm::dvec3> pts) {
    size_t best = 0;
    for (size_t i = 1; i < pts.size(); ++i)
        if (glm::length(pts[i] - p) < glm::length(pts[best] - p)) best = i;
    return pts[best];
}

TEST(OverlayGeometry, HeatRampEndsAndClamps) {
    EXPECT_EQ(heatRamp(0), glm::vec3(0.05f, 0.1f, 0.6f));
    EXPECT_EQ(heatRamp(1), glm::vec3(0.85f, 0.1f, 0.05f));
    EXPECT_EQ(heatRamp(-3), heatRamp(0));
    EXPECT_EQ(heatRamp(7), heatRamp(1));
    EXPECT_EQ(heatRamp(NAN), heatRamp(0));
    EXPECT_EQ(heatRamp(0.5), glm::vec3(0.1f, 0.8f, 0.2f));  // the middle stop
}

TEST(OverlayGeometry, FrustumCornersProjectToTheImageCorners) {
    auto c = Camera::make({1, 2, 3}, {0.2, -0.1, 0.3}, {0, 1, 0}, 50, 320, 200);
    ASSERT_TRUE(c.ok());
    auto corners = frustumCorners(c.value(), 0.5, 7.0);
    const double expected[4][2] = {{0, 200}, {320, 200}, {320, 0}, {0, 0}};
    for (int k = 0; k < 8; ++k) {
        glm::dvec2 px;
        double depth = 0;
        ASSERT_TRUE(c->project(corners[k], px, &depth));
        EXPECT_NEAR(px.x, expected[k % 4][0], 1e-9) << k;
        EXPECT_NEAR(px.y, expected[k % 4][1], 1e-9) << k;
        EXPECT_NEAR(depth, k < 4 ? 0.5 : 7.0, 1e-12) << k;
    }
    LineSet s = frustumLines(c.value(), 0.5, 7.0, glm::vec4(1));
    ASSERT_EQ(s.numSegments(), 16u);
    ASSERT_EQ(s.colors.size(), s.points.size());
    // Every segment joins two corners or the eye and a near corner.
    for (size_t i = 0; i < s.points.size(); ++i) {
        double d = glm::length(s.points[i] - c->eye);
        for (const auto& q : corners) d = std::min(d, glm::length(s.points[i] - q));
        EXPECT_LT(d, 1e-12);
    }
}

TEST(OverlayGeometry, GlyphsFollowTheFrame) {
    auto sd = cube();
    TessMesh m = tessellate(*sd, uniformRates(*sd, 6), Displacement{});
    ASSERT_GT(m.numVertices(), 100u);
    const double len = 0.125;
    const size_t maxGlyphs = 50;
    LineSet n = frameGlyphs(m, len, maxGlyphs, false);
    size_t step = (m.numVertices() + maxGlyphs - 1) / maxGlyphs;
    EXPECT_EQ(n.numSegments(), (m.numVertices() + step - 1) / step);
    EXPECT_LE(n.numSegments(), maxGlyphs);
    LineSet f = frameGlyphs(m, len, maxGlyphs, true);
    ASSERT_EQ(f.numSegments(), 3 * n.numSegments());
    for (size_t g = 0; g < n.numSegments(); ++g) {
        size_t v = g * step;
        glm::dvec3 N(m.N[v]), T(m.T[v]);
        glm::dvec3 B = (m.T[v].w < 0 ? -1.0 : 1.0) * glm::cross(N, T);
        const glm::dvec3* seg = &f.points[6 * g];
        EXPECT_EQ(seg[0], m.P[v]);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(glm::length(seg[2 * k + 1] - seg[2 * k]), len, 1e-6);
        EXPECT_NEAR(glm::dot(glm::normalize(seg[1] - seg[0]), N), 1.0, 1e-6);
        EXPECT_NEAR(glm::dot(glm::normalize(seg[3] - seg[2]), T), 1.0, 1e-6);
        EXPECT_NEAR(glm::dot(glm::normalize(seg[5] - seg[4]), B), 1.0, 1e-6);
    }
    EXPECT_EQ(frameGlyphs(m, 0.0, 10, true).numSegments(), 0u);
    EXPECT_EQ(frameGlyphs(TessMesh{}, 1.0, 10, true).numSegments(), 0u);
}

TEST(OverlayGeometry, EdgeCurvesEndOnTheTessellationCorners) {
    auto sd = cube();
    TessRates rates = uniformRates(*sd, 2);
    rates.edge[3] = 8;
    const int segments = 5;
    // A constant height map: the displaced corners are the limit corners
    // moved by scale * (1 - 0.25) along the normal.
    HeightMap hm = HeightMap::fromValues(4, 4, std::vector<float>(16, 1.0f));
    std::vector<glm::dvec3> limitEnds;  // edge e's two ends on the limit surface
    for (bool displaced : {false, true}) {
        Displacement d;
        if (displaced) {
            d.map = &hm;
            d.scale = 0.2;
            d.midlevel = 0.25;
        }
        LineSet s = edgeRateLines(*sd, rates, d, segments, 8);
        ASSERT_EQ(s.numSegments(), static_cast<size_t>(sd->numEdges()) * segments);
        TessMesh corners = tessellate(*sd, uniformRates(*sd, 1), d);
        // The corner of the tessellation nearest to a control vertex is that
        // vertex's limit point (the cube's symmetry).
        auto cornerOf = [&](int v) { return nearestPoint(sd->mesh().positions[v], corners.P); };
        for (int e = 0; e < sd->numEdges(); ++e) {
            const glm::dvec3* p = &s.points[static_cast<size_t>(e) * segments * 2];
            const auto ev = sd->base().GetEdgeVertices(e);
            const glm::dvec3 a = p[0], b = p[2 * segments - 1];
            // From the edge's first vertex to its second (or the reverse), not
            // between two other corners.
            const bool forward = glm::length(a - cornerOf(ev[0])) < 1e-9 && glm::length(b - cornerOf(ev[1])) < 1e-9;
            const bool backward = glm::length(a - cornerOf(ev[1])) < 1e-9 && glm::length(b - cornerOf(ev[0])) < 1e-9;
            EXPECT_TRUE(forward || backward) << "edge " << e;
            for (int k = 1; k < segments; ++k) EXPECT_EQ(p[2 * k - 1], p[2 * k]);  // a connected polyline
            if (!displaced) {
                limitEnds.push_back(a);
                limitEnds.push_back(b);
            } else {
                // Moved along the limit normal (radial at a cube corner, by
                // symmetry) by scale * (1 - midlevel) = 0.15.
                for (int k = 0; k < 2; ++k) {
                    const glm::dvec3 L = limitEnds[2 * e + k];
                    EXPECT_LT(glm::length((k ? b : a) - (L + 0.15 * glm::normalize(L))), 1e-6) << "edge " << e;  // float normals
                }
            }
        }
        // Colours: the rate-8 edge is the top of the ramp, the others log2(2)/log2(8).
        ASSERT_EQ(s.colors.size(), s.points.size());
        for (size_t i = 0; i < s.colors.size(); ++i) {
            const bool edge3 = i / (2 * segments) == 3;
            EXPECT_EQ(glm::vec3(s.colors[i]), heatRamp(edge3 ? 1.0 : 1.0 / 3.0)) << "point " << i;
        }
    }
}

}  // namespace
}  // namespace subdisp::view
