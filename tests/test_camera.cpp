#include <gtest/gtest.h>

#include "core/camera.h"

using namespace subdisp;

TEST(Camera, FrameFitsTheBoxWithTenPercentMargin) {
    Bounds3 b;
    b.extend({-1, -0.5, -2});
    b.extend({3, 1.5, 0.5});
    for (auto [w, h] : {std::pair{1280, 720}, std::pair{400, 800}}) {
        Camera c = Camera::frame(b, 40, w, h);
        double minX = 1e9, maxX = -1e9, minY = 1e9, maxY = -1e9;
        for (int k = 0; k < 8; ++k) {
            glm::dvec3 q((k & 1) ? b.hi.x : b.lo.x, (k & 2) ? b.hi.y : b.lo.y, (k & 4) ? b.hi.z : b.lo.z);
            glm::dvec2 px;
            ASSERT_TRUE(c.project(q, px));
            minX = std::min(minX, px.x); maxX = std::max(maxX, px.x);
            minY = std::min(minY, px.y); maxY = std::max(maxY, px.y);
        }
        // Inside the central 1/1.1 of the image, and touching it on one axis.
        double mx = 0.5 * w * (1 - 1 / 1.1), my = 0.5 * h * (1 - 1 / 1.1);
        EXPECT_GE(minX, mx - 1e-6); EXPECT_LE(maxX, w - mx + 1e-6);
        EXPECT_GE(minY, my - 1e-6); EXPECT_LE(maxY, h - my + 1e-6);
        bool touches = std::abs(minX - mx) < 1e-6 || std::abs(maxX - (w - mx)) < 1e-6 ||
                       std::abs(minY - my) < 1e-6 || std::abs(maxY - (h - my)) < 1e-6;
        EXPECT_TRUE(touches);
        EXPECT_GT(c.eye.z, b.hi.z);  // from the front (+Z)
    }
}

TEST(Camera, ProjectionMatchesTheMatrices) {
    auto c = Camera::make({1, 2, 3}, {0, 0.5, 0}, {0, 1, 0}, 50, 640, 480);
    ASSERT_TRUE(c.ok());
    c->znear = 0.1;
    c->zfar = 100;
    glm::dvec3 p(0.3, -0.2, 0.4);
    glm::dvec2 px;
    ASSERT_TRUE(c->project(p, px));
    glm::dvec4 clip = c->projection() * c->view() * glm::dvec4(p, 1.0);
    glm::dvec2 ndc = glm::dvec2(clip) / clip.w;
    EXPECT_NEAR(px.x, (ndc.x * 0.5 + 0.5) * 640, 1e-9);
    EXPECT_NEAR(px.y, (1 - (ndc.y * 0.5 + 0.5)) * 480, 1e-9);
    EXPECT_FALSE(c->project({2, 3.5, 6}, px));  // behind the eye
}

TEST(Camera, DegenerateCamerasAreRejectedWithAReason) {
    auto same = Camera::make({1, 1, 1}, {1, 1, 1}, {0, 1, 0}, 40, 100, 100);
    ASSERT_FALSE(same.ok());
    EXPECT_NE(same.error().message.find("coincide"), std::string::npos);
    auto par = Camera::make({0, 0, 5}, {0, 0, 0}, {0, 0, 1}, 40, 100, 100);
    ASSERT_FALSE(par.ok());
    EXPECT_NE(par.error().message.find("parallel"), std::string::npos);
    for (double fov : {0.0, 180.0, -5.0, 200.0}) {
        auto f = Camera::make({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, fov, 100, 100);
        ASSERT_FALSE(f.ok()) << fov;
        EXPECT_NE(f.error().message.find("field of view"), std::string::npos);
    }
    auto z = Camera::make({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 40, 0, 100);
    ASSERT_FALSE(z.ok());
    auto nan = Camera::make({0, NAN, 5}, {0, 0, 0}, {0, 1, 0}, 40, 100, 100);
    ASSERT_FALSE(nan.ok());
}

// The up vector's size does not matter, however large or small (1e200
// overflowed when normalised and was called parallel to the view; 1e-200
// was called zero; found by the thirteenth session's audit).
TEST(Camera, UpVectorOfAnySizeGivesTheSameView) {
    auto ref = Camera::make({0, 0, 5}, {0, 0, 0}, {1, 1, 0}, 40, 100, 100);
    ASSERT_TRUE(ref.ok());
    for (glm::dvec3 up : {glm::dvec3(1e200, 1e200, 0), glm::dvec3(1e-200, 1e-200, 0), glm::dvec3(3e-308, 3e-308, 0)}) {
        auto c = Camera::make({0, 0, 5}, {0, 0, 0}, up, 40, 100, 100);
        ASSERT_TRUE(c.ok()) << up.x << ": " << c.error().message;
        const glm::dmat4 a = ref->view(), b = c->view();
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) EXPECT_NEAR(a[i][j], b[i][j], 1e-12) << up.x;
    }
    auto zero = Camera::make({0, 0, 5}, {0, 0, 0}, {0, 0, 0}, 40, 100, 100);
    ASSERT_FALSE(zero.ok());
    EXPECT_NE(zero.error().message.find("up vector is zero"), std::string::npos);
}

// The clip planes enclose the box from the eye; inside a box that one tall
// texel grew far past the surface (the cage's box +- 1e4), the near plane
// stays nearer than the cage's box, and never farther than without it.
TEST(Camera, NearPlaneStaysBeforeTheCageInsideAGrownBox) {
    Bounds3 cage;
    cage.extend({-1, -1, -0.3});
    cage.extend({1, 1, 0.3});
    auto grown = [&](double off) {
        Bounds3 b = cage;
        b.lo -= glm::dvec3(off);
        b.hi += glm::dvec3(off);
        return b;
    };
    auto cam = Camera::make({0, 0, 3.3}, {0, 0, 0}, {0, 1, 0}, 40, 160, 90);
    ASSERT_TRUE(cam.ok());
    for (double off : {0.05, 1.0, 10.0, 1e4}) {
        const Bounds3 box = grown(off);
        Camera with = cam.value(), without = cam.value();
        with.fitClipPlanes(box, &cage);
        without.fitClipPlanes(box);
        // The cage's nearest point is 3 units away along the view.
        EXPECT_LT(with.znear, 3.0) << "offset " << off;
        EXPECT_GT(with.znear, 0.0);
        EXPECT_LE(with.znear, without.znear) << "offset " << off;
        EXPECT_EQ(with.zfar, without.zfar);
        EXPECT_GT(with.zfar, 3.3 + 0.3 + off) << "offset " << off;  // the far side of the box
        if (off < 3.0) {
            EXPECT_EQ(with.znear, without.znear) << "eye outside the grown box: as before";
        }
    }
    // Without the cage, the spike's box put the near plane beyond it.
    Camera without = cam.value();
    without.fitClipPlanes(grown(1e4));
    EXPECT_GT(without.znear, 3.0);
}
