#include "overlay_geometry.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace subdisp::view {

void LineSet::add(const glm::dvec3& a, const glm::dvec3& b, const glm::vec4& ca, const glm::vec4& cb) {
    points.push_back(a);
    points.push_back(b);
    colors.push_back(ca);
    colors.push_back(cb);
}

glm::vec3 heatRamp(double x) {
    if (!(x > 0)) x = 0;  // NaN too
    x = std::min(x, 1.0);
    static const glm::vec3 c[5] = {{0.05f, 0.1f, 0.6f}, {0.0f, 0.7f, 0.9f}, {0.1f, 0.8f, 0.2f},
                                   {0.95f, 0.85f, 0.1f}, {0.85f, 0.1f, 0.05f}};
    double t = x * 4.0;
    int i = std::min(3, static_cast<int>(t));
    return glm::mix(c[i], c[i + 1], static_cast<float>(t - i));
}

std::array<glm::dvec3, 8> frustumCorners(const Camera& cam, double nearDepth, double farDepth) {
    Projector P(cam);
    std::array<glm::dvec3, 8> out;
    const double px[4][2] = {{0, static_cast<double>(cam.height)},
                             {static_cast<double>(cam.width), static_cast<double>(cam.height)},
                             {static_cast<double>(cam.width), 0},
                             {0, 0}};
    for (int k = 0; k < 8; ++k) {
        double z = k < 4 ? nearDepth : farDepth;
        const double* p = px[k % 4];
        // Inverse of Projector::project at view depth z.
        double x = (p[0] - P.cx) * z / P.focal, y = (P.cy - p[1]) * z / P.focal;
        out[k] = P.eye + z * P.fwd + x * P.right + y * P.upv;
    }
    return out;
}

LineSet frustumLines(const Camera& cam, double nearDepth, double farDepth, const glm::vec4& color) {
    auto c = frustumCorners(cam, nearDepth, farDepth);
    LineSet s;
    for (int i = 0; i < 4; ++i) {
        s.add(c[i], c[(i + 1) % 4], color);
        s.add(c[4 + i], c[4 + (i + 1) % 4], color);
        s.add(c[i], c[4 + i], color);
    }
    glm::vec4 dim(color.r, color.g, color.b, color.a * 0.5f);
    for (int i = 0; i < 4; ++i) s.add(cam.eye, c[i], dim);
    return s;
}

LineSet frameGlyphs(const TessMesh& mesh, double length, size_t maxGlyphs, bool tangents) {
    LineSet s;
    size_t n = mesh.numVertices();
    if (n == 0 || maxGlyphs == 0 || !(length > 0)) return s;
    size_t step = (n + maxGlyphs - 1) / maxGlyphs;
    const glm::vec4 red(0.9f, 0.15f, 0.1f, 1), green(0.15f, 0.85f, 0.2f, 1), blue(0.2f, 0.4f, 1.0f, 1);
    size_t count = (n + step - 1) / step;
    s.points.reserve(count * (tangents ? 6 : 2));
    s.colors.reserve(s.points.capacity());
    for (size_t i = 0; i < n; i += step) {
        glm::dvec3 p = mesh.P[i], N(mesh.N[i]);
        s.add(p, p + length * N, blue);
        if (!tangents) continue;
        glm::dvec3 T(mesh.T[i]);
        double w = mesh.T[i].w < 0 ? -1.0 : 1.0;
        s.add(p, p + length * T, red);
        s.add(p, p + length * (w * glm::cross(N, T)), green);
    }
    return s;
}

LineSet edgeRateLines(const Subdivision& sd, const TessRates& rates, const Displacement& disp, int segments,
                      int maxRate) {
    assert(rates.edge.size() == static_cast<size_t>(sd.numEdges()));
    segments = std::max(1, segments);
    const Far::TopologyLevel& L = sd.base();
    const int nE = sd.numEdges();
    const double denom = std::log2(std::max(2, maxRate));
    // The face (and its local edge index) that evaluates each edge.
    std::vector<int> edgeFace(nE, -1), edgeLocal(nE, -1);
    for (int e = 0; e < nE; ++e) {
        for (int f : L.GetEdgeFaces(e)) {
            if (!sd.faceHasLimit(f)) continue;
            auto fe = L.GetFaceEdges(f);
            for (int i = 0; i < fe.size() && edgeFace[e] < 0; ++i)
                if (fe[i] == e) edgeFace[e] = f, edgeLocal[e] = i;
            if (edgeFace[e] >= 0) break;
        }
    }
    // Evaluated face by face (each face bound once), stored by edge.
    const size_t per = static_cast<size_t>(segments) + 1;
    std::vector<glm::dvec3> curves(static_cast<size_t>(nE) * per);
    FaceEvaluator ev(sd);
    for (int f = 0; f < sd.numFaces(); ++f) {
        bool bound = false;
        auto fe = L.GetFaceEdges(f);
        for (int i = 0; i < fe.size(); ++i) {
            int e = fe[i];
            if (edgeFace[e] != f || edgeLocal[e] != i) continue;
            if (!bound && !ev.bind(f)) {
                edgeFace[e] = -1;
                continue;
            }
            bound = true;
            Bfr::Parameterization param = ev.parameterization();
            for (int k = 0; k <= segments; ++k) {
                double uv[2];
                param.GetEdgeCoord(i, static_cast<double>(k) / segments, uv);
                curves[e * per + k] = evalSurfacePosition(ev, uv[0], uv[1], disp);
            }
        }
    }
    LineSet s;
    s.points.reserve(static_cast<size_t>(nE) * segments * 2);
    s.colors.reserve(s.points.capacity());
    for (int e = 0; e < nE; ++e) {
        if (edgeFace[e] < 0) continue;
        int r = std::max(1, rates.edge[e]);
        glm::vec4 c(heatRamp(std::log2(static_cast<double>(r)) / denom), 1.0f);
        for (int k = 0; k < segments; ++k) s.add(curves[e * per + k], curves[e * per + k + 1], c);
    }
    return s;
}

}  // namespace subdisp::view
