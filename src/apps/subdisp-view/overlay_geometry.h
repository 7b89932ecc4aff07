// Line geometry for the viewer's overlays, computed on the CPU (no GL):
// the dicing camera's frustum, the base edges of the patches as curves on
// the (displaced) limit surface coloured by their tessellation rate, and
// normal / tangent-frame glyphs at tessellation vertices. render/overlays.h
// draws the result (GpuLines::upload(points, colors)).
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "core/camera.h"
#include "core/displace.h"
#include "core/subdivision.h"
#include "core/tessellate.h"

namespace subdisp::view {

// Segment k is points[2k] -> points[2k+1]; colors[i] belongs to points[i]
// (linear RGB + alpha).
struct LineSet {
    std::vector<glm::dvec3> points;
    std::vector<glm::vec4> colors;
    size_t numSegments() const { return points.size() / 2; }
    void add(const glm::dvec3& a, const glm::dvec3& b, const glm::vec4& ca, const glm::vec4& cb);
    void add(const glm::dvec3& a, const glm::dvec3& b, const glm::vec4& c) { add(a, b, c, c); }
};

// The colour ramp of the renderer's rate heatmap (shaders/debug_views.glsl
// heatRamp): blue - cyan - green - yellow - red for x in [0, 1] (clamped).
glm::vec3 heatRamp(double x);

// The 8 corners of cam's view volume between view depths nearDepth and
// farDepth (along the view axis, object units): [0..3] at nearDepth, [4..7]
// at farDepth, each in the order of the image corners (0,H) (W,H) (W,0)
// (0,0) in pixels, i.e. bottom-left, bottom-right, top-right, top-left.
std::array<glm::dvec3, 8> frustumCorners(const Camera& cam, double nearDepth, double farDepth);

// The frustum as 16 segments: the near and the far rectangle (4 each), the
// 4 side edges, and 4 lines from the eye to the near corners.
LineSet frustumLines(const Camera& cam, double nearDepth, double farDepth, const glm::vec4& color);

// Glyphs at up to maxGlyphs tessellation vertices (every k-th vertex,
// k = ceil(numVertices / maxGlyphs)): the shading normal (blue), and with
// `tangents` also the tangent (red) and the bitangent B = w N x T (green),
// each `length` object units long, starting at the vertex.
LineSet frameGlyphs(const TessMesh& mesh, double length, size_t maxGlyphs, bool tangents);

// Every base edge of sd (with a face that has a limit surface), in edge
// order, as a polyline of `segments` consecutive segments on the surface
// displaced by disp, evaluated in the edge's first such face, coloured
// heatRamp(log2(rate) / log2(maxRate)) by rates.edge. Contract:
// rates.edge.size() == sd.numEdges().
LineSet edgeRateLines(const Subdivision& sd, const TessRates& rates, const Displacement& disp, int segments,
                      int maxRate);

}  // namespace subdisp::view
