// Perspective pinhole camera and the pixel grid it looks through.
//
// Pixel coordinates: x to the right in [0, width], y DOWN in [0, height]
// (row 0 at the top, as in image files). Everything in double: screen-space
// error is measured in these units.
#pragma once

#include <cmath>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/mesh.h"
#include "core/result.h"

namespace subdisp {

struct Camera {
    glm::dvec3 eye{0, 0, 5}, target{0, 0, 0}, up{0, 1, 0};
    double fovyDeg = 40.0;  // vertical field of view, degrees, in (0, 180)
    int width = 1280, height = 720;
    double znear = 0.01, zfar = 100.0;  // for rendering; projection ignores them

    // The fields of view make() accepts (0 < fov < 180 is the definition;
    // nearer the ends the projection degenerates), and the hint its
    // message gives, for whoever checks a field of view before it.
    static constexpr double kMinFovDeg = 1e-3, kMaxFovDeg = 179.0;
    static constexpr const char* kFovRangeHint = "use 0.001..179 degrees";
    static bool usableFov(double deg) { return deg >= kMinFovDeg && deg <= kMaxFovDeg; }

    // Validates: eye != target, up not parallel to the view direction,
    // 0 < fov < 180, width, height > 0. Messages name the offending value.
    static Result<Camera> make(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up, double fovyDeg, int width,
                               int height);
    // Looks at the box from the front (+Z toward the viewer, +Y up) from the
    // nearest distance at which every corner of the box lies inside the
    // image with a 10% margin (the box fills at most 1/1.1 of each axis).
    static Camera frame(const Bounds3& box, double fovyDeg, int width, int height);

    glm::dmat4 view() const;
    glm::dmat4 projection() const;  // OpenGL clip space, using znear/zfar
    glm::dvec3 forward() const;     // unit view direction

    // Sets znear/zfar to enclose `box` (with slack) from the current eye.
    // `core`, where given, is the undisplaced part inside it (the control
    // cage's box, which `box` grows by the largest offset): with the eye
    // inside `box` but outside `core`, the near plane stays nearer than
    // `core`, however far one tall texel grows `box` (a 1e4-unit spike put
    // the near plane of a small fraction of `box` beyond the whole surface).
    void fitClipPlanes(const Bounds3& box, const Bounds3* core = nullptr);

    // Projects p to pixel coordinates. False when p is not in front of the
    // eye (view-space depth <= tiny), in which case px is unspecified.
    bool project(const glm::dvec3& p, glm::dvec2& px, double* depth = nullptr) const;
    bool inImage(const glm::dvec2& px, double margin = 0.0) const {
        return px.x >= -margin && px.y >= -margin && px.x <= width + margin && px.y <= height + margin;
    }
    // Pixels per object unit for a length perpendicular to the view ray at
    // view depth `depth` (the pinhole scale).
    double pixelsPerUnit(double depth) const;
    double focalPixels() const;  // height / (2 tan(fovy/2))
};

// Camera::project with the view basis precomputed, for hot loops.
struct Projector {
    explicit Projector(const Camera& c);
    glm::dvec3 eye, right, upv, fwd;
    double focal, cx, cy;
    int width, height;
    // False when p is not in front of the eye.
    bool project(const glm::dvec3& p, glm::dvec2& px, double* depth = nullptr) const {
        glm::dvec3 q = p - eye;
        double z = q.x * fwd.x + q.y * fwd.y + q.z * fwd.z;
        if (depth) *depth = z;
        if (!(z > 1e-12 * (std::abs(q.x) + std::abs(q.y) + std::abs(q.z) + 1e-300))) return false;
        double iz = focal / z;
        px.x = cx + (q.x * right.x + q.y * right.y + q.z * right.z) * iz;
        px.y = cy - (q.x * upv.x + q.y * upv.y + q.z * upv.z) * iz;
        return true;
    }
    bool inImage(const glm::dvec2& px, double margin = 0.0) const {
        return px.x >= -margin && px.y >= -margin && px.x <= width + margin && px.y <= height + margin;
    }
};

}  // namespace subdisp
