#include "core/param_space.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace subdisp {
namespace {

glm::dvec2 corner(int k, int n) {
    double a = 2.0 * M_PI * k / n;
    return {std::cos(a), std::sin(a)};
}

double cross2(glm::dvec2 a, glm::dvec2 b) { return a.x * b.y - a.y * b.x; }

// Inverse of the bilinear map of the quad (p0, p1, p2, p3) at (a,b) =
// (0,0), (1,0), (1,1), (0,1). The quads used here are convex kites.
glm::dvec2 inverseBilinear(glm::dvec2 x, glm::dvec2 p0, glm::dvec2 p1, glm::dvec2 p2, glm::dvec2 p3) {
    glm::dvec2 e = p1 - p0, f = p3 - p0, g = p0 - p1 + p2 - p3, h = x - p0;
    double k2 = cross2(g, f), k1 = cross2(e, f) + cross2(h, g), k0 = cross2(h, e);
    double b;
    if (std::abs(k2) < 1e-12) {
        b = std::abs(k1) > 1e-300 ? -k0 / k1 : 0.0;
    } else {
        double disc = std::max(0.0, k1 * k1 - 4.0 * k0 * k2);
        double s = std::sqrt(disc);
        double b1 = (-k1 - s) / (2.0 * k2), b2 = (-k1 + s) / (2.0 * k2);
        b = (b1 >= -1e-9 && b1 <= 1.0 + 1e-9) ? b1 : b2;
    }
    b = std::clamp(b, 0.0, 1.0);
    glm::dvec2 den = e + g * b;
    double a;
    if (std::abs(den.x) > std::abs(den.y)) a = (h.x - f.x * b) / den.x;
    else a = std::abs(den.y) > 1e-300 ? (h.y - f.y * b) / den.y : 0.0;
    return {std::clamp(a, 0.0, 1.0), b};
}

}  // namespace

ParamSpace::ParamSpace(OpenSubdiv::Bfr::Parameterization p) : p_(p) {
    if (p.GetType() == OpenSubdiv::Bfr::Parameterization::QUAD_SUBFACES) n_ = p.GetFaceSize();
}

glm::dvec2 ParamSpace::polygonFromTile(glm::dvec2 uv) const {
    double c[2] = {uv.x, uv.y};
    int i = p_.GetSubFace(c);
    double origin[2];
    p_.GetVertexCoord(i, origin);
    double a = std::clamp((uv.x - origin[0]) * 2.0, 0.0, 1.0), b = std::clamp((uv.y - origin[1]) * 2.0, 0.0, 1.0);
    glm::dvec2 V = corner(i, n_), M = 0.5 * (V + corner(i + 1, n_)), Mp = 0.5 * (V + corner(i - 1 + n_, n_));
    return (1 - a) * (1 - b) * V + a * (1 - b) * M + (1 - a) * b * Mp;  // + a*b*C with C = 0
}

glm::dvec2 ParamSpace::tileFromPolygon(glm::dvec2 x) const {
    double ang = std::atan2(x.y, x.x);
    if (ang < 0) ang += 2.0 * M_PI;
    int i = static_cast<int>(std::floor(ang * n_ / (2.0 * M_PI) + 0.5)) % n_;
    glm::dvec2 V = corner(i, n_), M = 0.5 * (V + corner(i + 1, n_)), Mp = 0.5 * (V + corner(i - 1 + n_, n_));
    glm::dvec2 ab = inverseBilinear(x, V, M, glm::dvec2(0.0), Mp);
    double origin[2];
    p_.GetVertexCoord(i, origin);
    // Stay strictly inside the tile (Bfr evaluates sub-face i on [0, 0.5)).
    const double kMax = 0.5 - 1e-12;
    return {origin[0] + std::min(0.5 * ab.x, kMax), origin[1] + std::min(0.5 * ab.y, kMax)};
}

}  // namespace subdisp
