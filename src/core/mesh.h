// ControlMesh: the subdivision control cage as read from a file, before any
// OpenSubdiv object exists. Plain data; every index is 0-based.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace subdisp {

enum class Scheme { Catmark, Loop, Bilinear };

const char* schemeName(Scheme s);

// Boundary interpolation of vertex data (Sdc::Options::VtxBoundaryInterpolation).
enum class BoundaryInterp { None, EdgeOnly, EdgeAndCorner };

// Face-varying (UV) interpolation (Sdc::Options::FVarLinearInterpolation).
enum class FVarInterp { None, CornersOnly, CornersPlus1, CornersPlus2, Boundaries, All };

struct Crease {
    int32_t v0, v1;
    float sharpness;  // 0 = smooth, >= 10 = infinitely sharp (Sdc convention)
};

struct Corner {
    int32_t v;
    float sharpness;
};

struct ControlMesh {
    Scheme scheme = Scheme::Catmark;
    BoundaryInterp boundary = BoundaryInterp::EdgeOnly;
    FVarInterp fvarInterp = FVarInterp::CornersPlus1;
    bool smoothTriangles = false;  // Catmark: smooth (Loop-like) weights on triangles

    // Positions in double: meshes far from the origin keep their precision.
    std::vector<glm::dvec3> positions;

    // Face topology: faceSizes[f] vertices of face f, listed consecutively in
    // faceVerts in counter-clockwise order seen from outside.
    std::vector<int32_t> faceSizes;
    std::vector<int32_t> faceVerts;

    // Face-varying texture coordinates: either empty (no UVs) or faceUVs has
    // exactly faceVerts.size() entries indexing uvs. Seams are faces that
    // index different uvs at a shared vertex.
    std::vector<glm::dvec2> uvs;
    std::vector<int32_t> faceUVs;

    std::vector<Crease> creases;
    std::vector<Corner> corners;
    std::vector<int32_t> holes;  // face indices tagged as holes

    // Where each face came from (1-based line in the source file; 0 if none),
    // so later stages can name the line of a face they reject.
    std::vector<int32_t> faceLines;
    std::string sourcePath;

    int numFaces() const { return static_cast<int>(faceSizes.size()); }
    int numVertices() const { return static_cast<int>(positions.size()); }
    bool hasUVs() const { return !faceUVs.empty(); }
};

// Axis-aligned bounds of the control points (the limit surface lies inside
// them for Catmark/Loop, whose rules are convex combinations).
struct Bounds3 {
    glm::dvec3 lo{1e300}, hi{-1e300};
    void extend(const glm::dvec3& p);
    glm::dvec3 center() const { return 0.5 * (lo + hi); }
    double diagonal() const;
    bool empty() const { return lo.x > hi.x; }
};
Bounds3 bounds(const ControlMesh& mesh);

}  // namespace subdisp
