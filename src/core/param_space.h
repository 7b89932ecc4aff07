// A continuous 2D parameter space for every face, so that points inside a
// tessellation triangle have a well-defined corresponding surface point.
//
// Quads (QUAD) and triangles (TRI) use Bfr's (u, v) directly. Catmark n-gons
// (QUAD_SUBFACES) are parameterized by Bfr as separate sub-face tiles; a
// Bfr::Tessellation triangle can span several tiles, where interpolating
// (u, v) linearly is meaningless. For those faces each tile is mapped
// bilinearly onto one kite of a regular n-gon in the plane,
//   sub-face i, normalized (a, b) in [0,1]^2 ->
//   (1-a)(1-b) V_i + a(1-b) M_i + a b C + (1-a) b M_{i-1},
// with V_k the polygon corners, M_k the midpoint of edge k (V_k -> V_k+1), C
// the centre. Bfr's sub-face i has its a-axis toward M_i and its b-axis
// toward M_{i-1} (checked in tests/test_accuracy.cpp). The map is a
// homeomorphism of the n-gon, so linear interpolation there is sound.
#pragma once

#include <glm/vec2.hpp>
#include <opensubdiv/bfr/parameterization.h>

namespace subdisp {

class ParamSpace {
public:
    explicit ParamSpace(OpenSubdiv::Bfr::Parameterization p);
    // Bfr (u, v) -> plane point, and back. fromPlane clamps to the polygon.
    // (Inline for the identity: the error measurement calls fromPlane for
    // every sample.)
    glm::dvec2 toPlane(glm::dvec2 uv) const { return n_ ? polygonFromTile(uv) : uv; }
    glm::dvec2 fromPlane(glm::dvec2 x) const { return n_ ? tileFromPolygon(x) : x; }
    bool identity() const { return n_ == 0; }

private:
    glm::dvec2 polygonFromTile(glm::dvec2 uv) const;
    glm::dvec2 tileFromPolygon(glm::dvec2 x) const;

    OpenSubdiv::Bfr::Parameterization p_;
    int n_ = 0;  // polygon size for QUAD_SUBFACES, 0 otherwise
};

}  // namespace subdisp
