#include "core/mesh.h"

#include <glm/geometric.hpp>

namespace subdisp {

const char* schemeName(Scheme s) {
    switch (s) {
        case Scheme::Catmark: return "catmark";
        case Scheme::Loop: return "loop";
        case Scheme::Bilinear: return "bilinear";
    }
    return "?";
}

void Bounds3::extend(const glm::dvec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
}

double Bounds3::diagonal() const { return empty() ? 0.0 : glm::length(hi - lo); }

Bounds3 bounds(const ControlMesh& mesh) {
    Bounds3 b;
    for (const glm::dvec3& p : mesh.positions) b.extend(p);
    return b;
}

}  // namespace subdisp
