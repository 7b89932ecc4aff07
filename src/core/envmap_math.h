// Environment-map lookups as plain functions (no GL): the formulas the
// shaders in shaders/envmap.glsl implement, so tests can compare a rendered
// pixel with an independent CPU computation. Directions need not be unit
// length; a zero direction gives a defined, finite answer. Never NaN.
//
// Texture coordinates follow core/image.h: u to the right, v UP, (0,0) the
// bottom-left corner of the picture (Image row 0).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace subdisp {

// Cube faces in GL order: +X -X +Y -Y +Z -Z (also the order of scene files'
// "environment.files").
enum CubeFace : int { CubePosX = 0, CubeNegX, CubePosY, CubeNegY, CubePosZ, CubeNegZ };

struct CubeLookup {
    int face = CubePosZ;
    double u = 0.5, v = 0.5;  // in [0, 1] on that face's image
};

// r divided by its largest |component| (a power of two near it, so the
// direction is unchanged bit for bit in its ratios): |r| of 1e300 or 1e-310
// would overflow or underflow in glm::length. Zero stays zero; infinite
// components become +-1 and the finite ones 0 (the direction they tend to);
// NaN stays NaN (each lookup gives it a defined value of its own).
inline glm::dvec3 rescaled(glm::dvec3 r) {
    double m = std::max({std::abs(r.x), std::abs(r.y), std::abs(r.z)});
    const bool anyNaN = std::isnan(r.x) || std::isnan(r.y) || std::isnan(r.z);
    if (!anyNaN && std::isinf(m)) {
        auto unit = [](double c) { return std::isinf(c) ? std::copysign(1.0, c) : 0.0; };
        return {unit(r.x), unit(r.y), unit(r.z)};
    }
    if (!(m > 0) || !std::isfinite(m)) return r;
    int e;
    std::frexp(m, &e);
    return {std::ldexp(r.x, -e), std::ldexp(r.y, -e), std::ldexp(r.z, -e)};
}

// The lecture's rule: the face is the axis of the largest |component|; u, v
// are the other two components divided by it, remapped from [-1,1] to
// [0,1]. E.g. r = (0.6, 0.3, 0.8): +Z, u = (0.6/0.8 + 1)/2 = 0.875,
// v = (0.3/0.8 + 1)/2 = 0.6875.
//
// Signs per face are OpenGL's cube-map table (GL 4.5 §8.13) with v = 1 - t:
//   +X: u = (-z/|x|+1)/2, v = (y/|x|+1)/2     -X: u = ( z/|x|+1)/2, v = (y/|x|+1)/2
//   +Y: u = ( x/|y|+1)/2, v = (-z/|y|+1)/2    -Y: u = ( x/|y|+1)/2, v = (z/|y|+1)/2
//   +Z: u = ( x/|z|+1)/2, v = (y/|z|+1)/2     -Z: u = (-x/|z|+1)/2, v = (y/|z|+1)/2
// so a face image uploaded top row first (as cube-map files are drawn) is
// sampled by GL exactly at this (u, v). (For +Z this is the lecture's
// u = x/z, v = y/z.)
//
// Ties (|x| = |y| etc., directions on a cube edge or corner): X wins over Y,
// Y over Z. Both faces meet there, so the (u, v) on either face names the
// same point of the cube (cubeFaceDirection inverts); a GPU may pick either.
inline CubeLookup cubeFaceLookup(glm::dvec3 r) {
    r = rescaled(r);  // (infinite components: inf / inf would be NaN)
    if (std::isnan(r.x) || std::isnan(r.y) || std::isnan(r.z)) return {};  // the centre of +Z, as zero
    double ax = std::abs(r.x), ay = std::abs(r.y), az = std::abs(r.z);
    CubeLookup c;
    double sc = 0, tc = 0, ma = 0;
    if (ax >= ay && ax >= az && ax > 0) {
        ma = ax;
        c.face = r.x > 0 ? CubePosX : CubeNegX;
        sc = r.x > 0 ? -r.z : r.z;
        tc = r.y;
    } else if (ay >= az && ay > 0) {
        ma = ay;
        c.face = r.y > 0 ? CubePosY : CubeNegY;
        sc = r.x;
        tc = r.y > 0 ? -r.z : r.z;
    } else if (az > 0) {
        ma = az;
        c.face = r.z > 0 ? CubePosZ : CubeNegZ;
        sc = r.z > 0 ? r.x : -r.x;
        tc = r.y;
    } else {
        return c;  // zero direction: centre of +Z
    }
    c.u = std::clamp((sc / ma + 1.0) * 0.5, 0.0, 1.0);
    c.v = std::clamp((tc / ma + 1.0) * 0.5, 0.0, 1.0);
    return c;
}

// The point on the cube [-1,1]^3 that (face, u, v) names (inverse of
// cubeFaceLookup up to length).
inline glm::dvec3 cubeFaceDirection(int face, double u, double v) {
    double a = 2 * u - 1, b = 2 * v - 1;
    switch (face) {
        case CubePosX: return {1, b, -a};
        case CubeNegX: return {-1, b, a};
        case CubePosY: return {a, 1, -b};
        case CubeNegY: return {a, -1, b};
        case CubePosZ: return {a, b, 1};
        default: return {-a, b, -1};
    }
}

// Sphere map in polar coordinates (the mirror-ball picture): a direction at
// angle theta from the map's axis +Z (toward the photographer) and azimuth
// phi = atan2(y, x) lands at radius rho = sin(theta/2) in the unit disc:
//   u = 0.5 + 0.5 rho cos(phi),  v = 0.5 + 0.5 rho sin(phi).
// (Equal to OpenGL's GL_SPHERE_MAP formula u = x/m + 1/2, m = 2 sqrt(x^2 +
// y^2 + (z+1)^2), for unit r, but without its 0/0 at r = -Z.) The poles:
// r = +Z maps to the centre (0.5, 0.5); r = -Z is the whole rim, and phi is
// taken as 0 there (u = 1, v = 0.5), as anywhere x = y = 0.
inline glm::dvec2 sphereMapUV(glm::dvec3 r) {
    r = rescaled(r);
    double len = glm::length(r);
    if (!(len > 0)) return {0.5, 0.5};
    double cz = std::clamp(r.z / len, -1.0, 1.0);
    double rho = std::sqrt(std::max(0.0, (1.0 - cz) * 0.5));  // sin(theta/2)
    double rxy = std::hypot(r.x, r.y);
    double c = 1.0, s = 0.0;  // cos(phi), sin(phi)
    if (rxy > 1e-300) {
        c = r.x / rxy;
        s = r.y / rxy;
    }
    return {0.5 + 0.5 * rho * c, 0.5 + 0.5 * rho * s};
}

// Equirectangular (latitude-longitude) map: u = 0.5 + atan2(x, -z) / 2pi,
// v = 0.5 + asin(y) / pi. The picture's centre looks along -Z, +X is at
// u = 0.75, the seam u = 0|1 is +Z; v = 1 is straight up (+Y). At the poles
// (x = z = 0) u is 0.5.
inline glm::dvec2 equirectUV(glm::dvec3 r) {
    r = rescaled(r);
    double len = glm::length(r);
    if (!(len > 0)) return {0.5, 0.5};
    double y = std::clamp(r.y / len, -1.0, 1.0);
    double u = (r.x == 0 && r.z == 0) ? 0.5 : 0.5 + std::atan2(r.x, -r.z) / (2 * std::numbers::pi);
    return {u, 0.5 + std::asin(y) / std::numbers::pi};
}

// Mirror reflection of the direction toward the viewer v about the normal
// n (both unit): r = 2 (n . v) n - v.
inline glm::dvec3 reflectView(glm::dvec3 n, glm::dvec3 v) { return 2.0 * glm::dot(n, v) * n - v; }

}  // namespace subdisp
