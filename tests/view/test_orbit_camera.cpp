// The viewer's orbit camera (src/apps/subdisp-view/orbit_camera.h): it
// reproduces the camera it starts from, orbits about the target at a fixed
// distance, pans so the point under the cursor follows it, clamps pitch and
// zoom, and fits a box inside the view.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "orbit_camera.h"

namespace subdisp::view {
namespace {

Camera make(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up, double fov = 40, int w = 640, int h = 360) {
    auto c = Camera::make(eye, target, up, fov, w, h);
    EXPECT_TRUE(c.ok());
    return c.value();
}

void expectNear(glm::dvec3 a, glm::dvec3 b, double tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

TEST(OrbitCamera, ReproducesTheStartingCamera) {
    for (glm::dvec3 up : {glm::dvec3(0, 1, 0), glm::dvec3(0.2, 1, 0.1), glm::dvec3(0, 0, 1)}) {
        Camera c = make({0.45, 0.5, 2.9}, {0, 0.02, 0}, up);
        OrbitCamera o = OrbitCamera::fromCamera(c);
        Camera d = o.camera(c.width, c.height);
        expectNear(d.eye, c.eye, 1e-12);
        expectNear(d.target, c.target, 0);
        EXPECT_EQ(d.fovyDeg, c.fovyDeg);
        // Same picture: any point projects to the same pixel.
        for (glm::dvec3 p : {glm::dvec3(0.3, -0.2, 0.4), glm::dvec3(-1, 0.5, -0.3)}) {
            glm::dvec2 a, b;
            ASSERT_TRUE(c.project(p, a));
            ASSERT_TRUE(d.project(p, b));
            EXPECT_NEAR(a.x, b.x, 1e-9);
            EXPECT_NEAR(a.y, b.y, 1e-9);
        }
    }
}

TEST(OrbitCamera, OrbitKeepsTheDistanceAndTurnsByTheAngle) {
    OrbitCamera o = OrbitCamera::fromCamera(make({0, 0, 3}, {0, 0, 0}, {0, 1, 0}));
    glm::dvec3 e0 = o.eye();
    o.orbit(37, 0);
    glm::dvec3 e1 = o.eye();
    EXPECT_NEAR(glm::length(e1 - o.target()), 3.0, 1e-12);
    EXPECT_NEAR(glm::degrees(std::acos(glm::dot(glm::normalize(e0), glm::normalize(e1)))), 37.0, 1e-9);
    EXPECT_NEAR(e1.y, 0.0, 1e-12);  // yaw turns about up
    o.orbit(360 - 37, 0);
    expectNear(o.eye(), e0, 1e-12);
    o.orbit(0, 30);
    EXPECT_NEAR(o.eye().y, 3 * std::sin(glm::radians(30.0)), 1e-12);
}

TEST(OrbitCamera, PitchIsClampedSoTheCameraStaysValid) {
    OrbitCamera o;
    o.orbit(0, 500);
    EXPECT_EQ(o.pitchDeg(), OrbitCamera::kMaxPitch);
    Camera c = o.camera(100, 100);
    EXPECT_TRUE(Camera::make(c.eye, c.target, c.up, c.fovyDeg, 100, 100).ok());
    o.orbit(0, -1000);
    EXPECT_EQ(o.pitchDeg(), -OrbitCamera::kMaxPitch);
    o.orbit(NAN, 1);  // ignored
    EXPECT_EQ(o.pitchDeg(), -OrbitCamera::kMaxPitch);
}

TEST(OrbitCamera, PanMovesThePointUnderTheCursorWithIt) {
    Camera c = make({0.5, 0.8, 2.5}, {0.1, 0, 0}, {0, 1, 0}, 50, 800, 450);
    OrbitCamera o = OrbitCamera::fromCamera(c);
    glm::dvec3 target = o.target();
    o.pan(120, -45, 450);
    Camera d = o.camera(800, 450);
    glm::dvec2 px;
    ASSERT_TRUE(d.project(target, px));
    EXPECT_NEAR(px.x, 400 + 120, 1e-9);
    EXPECT_NEAR(px.y, 225 - 45, 1e-9);
    EXPECT_NEAR(o.distance(), glm::length(c.eye - c.target), 1e-12);
}

TEST(OrbitCamera, ZoomScalesAndClampsTheDistance) {
    OrbitCamera o = OrbitCamera::fromCamera(make({0, 0, 4}, {0, 0, 0}, {0, 1, 0}));
    o.setDistanceLimits(0.5, 10);
    o.zoom(0.5);
    EXPECT_DOUBLE_EQ(o.distance(), 2.0);
    o.zoom(1e-9);
    EXPECT_DOUBLE_EQ(o.distance(), 0.5);
    o.zoom(1e9);
    EXPECT_DOUBLE_EQ(o.distance(), 10.0);
    o.zoom(0);
    o.zoom(-2);
    o.zoom(NAN);
    EXPECT_DOUBLE_EQ(o.distance(), 10.0);
}

TEST(OrbitCamera, FitPutsTheWholeBoxInView) {
    Bounds3 box;
    box.extend({-2, 1, -0.5});
    box.extend({3, 1.5, 4});
    for (double aspect : {16.0 / 9.0, 0.5}) {
        OrbitCamera o;
        o.setFovy(35);
        for (int k = 0; k < 12; ++k) {
            o.setAngles(k * 31.0, -60 + k * 11.0);
            o.fit(box, aspect);
            expectNear(o.target(), box.center(), 1e-12);
            int h = 300, w = static_cast<int>(h * aspect);
            Camera c = o.camera(w, h, box);
            for (int i = 0; i < 8; ++i) {
                glm::dvec3 p((i & 1) ? box.hi.x : box.lo.x, (i & 2) ? box.hi.y : box.lo.y,
                             (i & 4) ? box.hi.z : box.lo.z);
                glm::dvec2 px;
                ASSERT_TRUE(c.project(p, px));
                EXPECT_TRUE(c.inImage(px)) << "corner " << i << " at " << px.x << "," << px.y << " view " << k;
            }
            EXPECT_LT(c.znear, c.zfar);
        }
    }
}

TEST(OrbitCamera, DegenerateCameraGivesFiniteParameters) {
    Camera c;
    c.eye = c.target = {1, 2, 3};
    OrbitCamera o = OrbitCamera::fromCamera(c);
    glm::dvec3 e = o.eye();
    EXPECT_TRUE(std::isfinite(e.x) && std::isfinite(e.y) && std::isfinite(e.z));
    EXPECT_GT(o.distance(), 0);
}

}  // namespace
}  // namespace subdisp::view
