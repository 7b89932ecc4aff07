// Hard cases of the shading formulas that live in the core
// (envmap_math.h, shading_math.h): cube-map face ties, sphere and
// equirectangular maps at their poles and seams, directions of absurd
// length, zero normal-map vectors, the half vector of opposite light and
// view. Every answer must be finite and defined, and, where the direction is
// meaningful, name the same direction (checked by inverting it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include <glm/geometric.hpp>

#include "core/envmap_math.h"
#include "core/shading_math.h"

using namespace subdisp;

namespace {
bool finite(glm::dvec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }
bool finite(glm::dvec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
// Direction of a sphere-map (u, v), inverting sphereMapUV.
glm::dvec3 sphereDir(glm::dvec2 uv) {
    glm::dvec2 d = 2.0 * uv - 1.0;
    double rho = std::min(1.0, glm::length(d));         // sin(theta/2)
    double cz = 1 - 2 * rho * rho, sz = std::sqrt(std::max(0.0, 1 - cz * cz));
    double phi = std::atan2(d.y, d.x);
    return {sz * std::cos(phi), sz * std::sin(phi), cz};
}
glm::dvec3 equirectDir(glm::dvec2 uv) {
    double lon = (uv.x - 0.5) * 2 * std::numbers::pi, lat = (uv.y - 0.5) * std::numbers::pi;
    return {std::cos(lat) * std::sin(lon), std::sin(lat), -std::cos(lat) * std::cos(lon)};
}
}  // namespace

// All 26 directions of {-1,0,1}^3 (ties on cube edges and corners), at unit,
// tiny (1e-310, subnormal) and huge (1e300) scale.
TEST(ShadingHard, CubeFaceTiesAndExtremeLengths) {
    for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
            for (int z = -1; z <= 1; ++z) {
                if (!x && !y && !z) continue;
                for (double s : {1.0, 1e-310, 1e300}) {
                    glm::dvec3 r = glm::dvec3(x, y, z) * s;
                    CubeLookup c = cubeFaceLookup(r);
                    ASSERT_TRUE(c.face >= 0 && c.face < 6);
                    ASSERT_TRUE(c.u >= 0 && c.u <= 1 && c.v >= 0 && c.v <= 1) << x << y << z << " " << s;
                    glm::dvec3 back = cubeFaceDirection(c.face, c.u, c.v);
                    EXPECT_LT(glm::length(glm::cross(glm::normalize(back), glm::dvec3(x, y, z) / glm::length(glm::dvec3(x, y, z)))), 1e-12)
                        << x << y << z << " scale " << s;
                    // Documented tie order: X over Y over Z.
                    int ax = std::abs(x), ay = std::abs(y);
                    int want = ax ? (x > 0 ? CubePosX : CubeNegX) : ay ? (y > 0 ? CubePosY : CubeNegY) : (z > 0 ? CubePosZ : CubeNegZ);
                    EXPECT_EQ(c.face, want) << x << y << z;
                }
            }
    CubeLookup zero = cubeFaceLookup({0, 0, 0});
    EXPECT_EQ(zero.face, CubePosZ);
    EXPECT_EQ(zero.u, 0.5);
    // |x| = |y| up to one ulp either way: either face, same point of the cube.
    for (double e : {-1e-16, 0.0, 1e-16}) {
        glm::dvec3 r(0.7 + e, 0.7, 0.1);
        CubeLookup c = cubeFaceLookup(r);
        EXPECT_LT(glm::length(glm::normalize(cubeFaceDirection(c.face, c.u, c.v)) - glm::normalize(r)), 1e-12);
    }
}

TEST(ShadingHard, SphereAndEquirectPolesAndExtremes) {
    EXPECT_EQ(sphereMapUV({0, 0, 1}), glm::dvec2(0.5, 0.5));
    EXPECT_EQ(sphereMapUV({0, 0, -1}), glm::dvec2(1.0, 0.5));  // the rim; phi = 0 by convention
    EXPECT_EQ(sphereMapUV({0, 0, 0}), glm::dvec2(0.5, 0.5));
    EXPECT_EQ(equirectUV({0, 1, 0}), glm::dvec2(0.5, 1.0));
    EXPECT_EQ(equirectUV({0, -1, 0}), glm::dvec2(0.5, 0.0));
    EXPECT_EQ(equirectUV({0, 0, 0}), glm::dvec2(0.5, 0.5));
    // Next to the poles and at absurd lengths: finite, and the same direction.
    for (glm::dvec3 d : {glm::dvec3(1e-300, 0, -1), glm::dvec3(0, 1e-300, 1), glm::dvec3(1e-9, -1e-9, -1),
                         glm::dvec3(0.3, -0.5, 0.8), glm::dvec3(-1, 0, 0), glm::dvec3(0, 0.2, -0.9)})
        for (double s : {1.0, 1e-310, 1e-200, 1e200, 1e300}) {
            glm::dvec3 r = d * s;
            glm::dvec2 a = sphereMapUV(r), b = equirectUV(r);
            ASSERT_TRUE(finite(a) && finite(b)) << s;
            ASSERT_TRUE(a.x >= 0 && a.x <= 1 && a.y >= 0 && a.y <= 1);
            ASSERT_TRUE(b.x >= 0 && b.x <= 1 && b.y >= 0 && b.y <= 1);
            glm::dvec3 u = glm::normalize(d);
            EXPECT_LT(glm::length(sphereDir(a) - u), 1e-6) << d.x << "," << d.y << "," << d.z << " x " << s;
            EXPECT_LT(glm::length(equirectDir(b) - u), 1e-6) << d.x << "," << d.y << "," << d.z << " x " << s;
            // Scaling by a power of two changes nothing at all.
            if (s == 1.0) {
                EXPECT_EQ(sphereMapUV(d * 1024.0), a);
                EXPECT_EQ(equirectUV(d * 0.125), b);
            }
        }
    // The equirect seam (+Z, u = 0|1) from either side.
    EXPECT_NEAR(equirectUV({1e-12, 0, 1}).x, 1.0, 1e-9);
    EXPECT_NEAR(equirectUV({-1e-12, 0, 1}).x, 0.0, 1e-9);
}

// Infinite components (a reflection of an overflowed normal): the direction
// they tend to, finite answers; NaN gives a defined answer too.
TEST(ShadingHard, InfiniteAndNaNDirectionsGiveFiniteLookups) {
    const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
    struct Case {
        glm::dvec3 r, limit;  // limit: the finite direction r tends to
    };
    for (const Case& c : {Case{{inf, 0, 0}, {1, 0, 0}}, Case{{inf, 3, -2}, {1, 0, 0}}, Case{{inf, inf, 0}, {1, 1, 0}},
                          Case{{0, -inf, 5}, {0, -1, 0}}, Case{{-inf, inf, -inf}, {-1, 1, -1}}, Case{{1, 2, -inf}, {0, 0, -1}}}) {
        const glm::dvec2 a = sphereMapUV(c.r), b = equirectUV(c.r), a0 = sphereMapUV(c.limit), b0 = equirectUV(c.limit);
        const CubeLookup q = cubeFaceLookup(c.r), q0 = cubeFaceLookup(c.limit);
        ASSERT_TRUE(finite(a) && finite(b) && std::isfinite(q.u) && std::isfinite(q.v))
            << c.r.x << "," << c.r.y << "," << c.r.z;
        EXPECT_EQ(a, a0);
        EXPECT_EQ(b, b0);
        EXPECT_EQ(q.face, q0.face);
        EXPECT_EQ(q.u, q0.u);
        EXPECT_EQ(q.v, q0.v);
    }
    for (glm::dvec3 r : {glm::dvec3(nan, 0, 1), glm::dvec3(inf, nan, 0), glm::dvec3(nan, nan, nan)}) {
        const CubeLookup q = cubeFaceLookup(r);
        EXPECT_TRUE(finite(sphereMapUV(r)) && finite(equirectUV(r)) && std::isfinite(q.u) && std::isfinite(q.v));
    }
}

// Every face's u and v signs against the OpenGL 4.5 specification's cube
// map table (8.19: the face by the largest |component|, then sc, tc, ma),
// transcribed here on its own, with v = 1 - t (the faces are stored bottom
// row first, so that v is up on the side faces).
TEST(ShadingHard, CubeFacesFollowTheGlTable) {
    uint64_t state = 12345;
    auto rnd = [&] {  // uniform in [-1, 1)
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return static_cast<double>(state >> 11) / 4503599627370496.0 - 1.0;
    };
    int seen[6] = {};
    for (int i = 0; i < 20000; ++i) {
        const glm::dvec3 r(rnd(), rnd(), rnd());
        const double ax = std::abs(r.x), ay = std::abs(r.y), az = std::abs(r.z);
        if (std::abs(ax - ay) < 1e-9 || std::abs(ay - az) < 1e-9 || std::abs(ax - az) < 1e-9) continue;  // edges: either face
        int face;
        double sc, tc, ma;
        if (ax > ay && ax > az) {
            face = r.x > 0 ? CubePosX : CubeNegX, ma = ax;
            sc = r.x > 0 ? -r.z : r.z, tc = -r.y;
        } else if (ay > az) {
            face = r.y > 0 ? CubePosY : CubeNegY, ma = ay;
            sc = r.x, tc = r.y > 0 ? r.z : -r.z;
        } else {
            face = r.z > 0 ? CubePosZ : CubeNegZ, ma = az;
            sc = r.z > 0 ? r.x : -r.x, tc = -r.y;
        }
        const double s = (sc / ma + 1) / 2, t = (tc / ma + 1) / 2;
        const CubeLookup c = cubeFaceLookup(r);
        ASSERT_EQ(c.face, face) << r.x << "," << r.y << "," << r.z;
        EXPECT_NEAR(c.u, s, 1e-12) << "face " << face;
        EXPECT_NEAR(c.v, 1 - t, 1e-12) << "face " << face;
        ++seen[face];
    }
    for (int f = 0; f < 6; ++f) EXPECT_GT(seen[f], 2000) << "face " << f;
}

TEST(ShadingHard, NormalMapZeroAndExtremeStrength) {
    // Grey 0.5 is the zero vector: +Z, not NaN; so is anything shorter than 1e-12.
    EXPECT_EQ(decodeNormal({0.5, 0.5, 0.5}), glm::dvec3(0, 0, 1));
    EXPECT_EQ(decodeNormal({0.5, 0.5, 0.5 + 1e-14}), glm::dvec3(0, 0, 1));
    // Strength 0 flattens to +-Z; huge strengths leave the pure tilt, unit.
    glm::dvec3 f = decodeNormal({0.8, 0.3, 0.9}, true, 0.0);
    EXPECT_NEAR(f.z, 1.0, 1e-15);
    for (double k : {1e3, 1e100, 1e200, 1e308, -1e308}) {
        glm::dvec3 n = decodeNormal({0.8, 0.3, 0.9}, true, k);
        ASSERT_TRUE(finite(n)) << k;
        EXPECT_NEAR(glm::length(n), 1.0, 1e-12) << k;
        glm::dvec2 t = glm::normalize(glm::dvec2(0.6, -0.4)) * (k < 0 ? -1.0 : 1.0);
        EXPECT_NEAR(n.x, t.x, 1e-6) << k;
        EXPECT_NEAR(n.y, t.y, 1e-6) << k;
    }
    // Every byte triple decodes to a unit, finite vector (-Y too).
    for (int r = 0; r < 256; r += 17)
        for (int g = 0; g < 256; g += 17)
            for (int b = 0; b < 256; b += 17)
                for (bool yUp : {true, false}) {
                    glm::dvec3 n = decodeNormal(glm::dvec3(r, g, b) / 255.0, yUp, 2.5);
                    ASSERT_TRUE(finite(n));
                    ASSERT_NEAR(glm::length(n), 1.0, 1e-12) << r << " " << g << " " << b;
                }
}

TEST(ShadingHard, BlinnPhongOppositeLightAndGrazing) {
    BlinnPhongTerms t;
    t.ks = 1;
    t.ambient = glm::dvec3(0.1);
    // Light exactly opposite the viewer, normal toward the light: the half
    // vector is undefined; the specular term must be 0, not NaN.
    t.n = {0, 0, -1};
    t.v = {0, 0, 1};
    t.l = {0, 0, -1};
    glm::dvec3 I = blinnPhong(t);
    ASSERT_TRUE(finite(I));
    EXPECT_DOUBLE_EQ(I.x, 0.1 + 1.0);  // ambient + diffuse (n.l = 1), no specular
    // Grazing light and view: finite, specular cut where n.l <= 0.
    for (double a : {0.0, 1e-300, 1e-12, 1e-6}) {
        t.n = {0, 0, 1};
        t.l = glm::normalize(glm::dvec3(1, 0, a));
        t.v = glm::normalize(glm::dvec3(-1, 0, a));
        glm::dvec3 J = blinnPhong(t);
        ASSERT_TRUE(finite(J)) << a;
        if (a == 0) {
            EXPECT_DOUBLE_EQ(J.x, 0.1);
        }
    }
    // Exponent 0 and a huge one at n.h = 0 and 1.
    t.n = {0, 0, 1};
    t.l = {0, 0, 1};
    t.v = {0, 0, 1};
    for (double e : {0.0, 1.0, 1e6}) {
        t.exponent = e;
        ASSERT_TRUE(finite(blinnPhong(t))) << e;
    }
}
