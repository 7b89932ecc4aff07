#include "core/camera.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace subdisp {
namespace {
std::string vec(const glm::dvec3& v) {
    char b[96];
    std::snprintf(b, sizeof b, "%g,%g,%g", v.x, v.y, v.z);
    return b;
}
bool finite3(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
}  // namespace

Result<Camera> Camera::make(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up, double fovyDeg, int width, int height) {
    if (!finite3(eye) || !finite3(target) || !finite3(up)) return makeError("camera", "eye, target and up must be finite");
    glm::dvec3 d = target - eye;
    double dl = glm::length(d);
    if (!(dl > 1e-12 * std::max(1.0, glm::length(eye))))
        return makeError("camera", "eye (" + vec(eye) + ") and target (" + vec(target) + ") coincide");
    // The up vector has a sense, not a size: scaled by its largest component
    // before it is normalised (1e200 overflowed to "parallel", 1e-200
    // underflowed to "zero").
    const double upMax = std::max({std::abs(up.x), std::abs(up.y), std::abs(up.z)});
    if (!(upMax > 0)) return makeError("camera", "up vector is zero");
    const glm::dvec3 unitUp = glm::normalize(up / upMax);
    if (glm::length(glm::cross(d / dl, unitUp)) < 1e-6)
        return makeError("camera", "up (" + vec(up) + ") is parallel to the view direction");
    if (!(fovyDeg > 0.0 && fovyDeg < 180.0))
        return makeError("camera", "field of view " + formatNumber(fovyDeg) + " is outside (0, 180) degrees");
    if (!usableFov(fovyDeg))
        return makeError("camera", "field of view " + formatNumber(fovyDeg) + " is degenerate (" + kFovRangeHint + ")");
    if (width <= 0 || height <= 0)
        return makeError("camera", "image size " + std::to_string(width) + "x" + std::to_string(height) + " is empty");
    if (width > 16384 || height > 16384)
        return makeError("camera", "image size " + std::to_string(width) + "x" + std::to_string(height) + " exceeds 16384");
    Camera c;
    c.eye = eye;
    c.target = target;
    c.up = unitUp;
    c.fovyDeg = fovyDeg;
    c.width = width;
    c.height = height;
    return c;
}

Camera Camera::frame(const Bounds3& box, double fovyDeg, int width, int height) {
    Camera c;
    c.fovyDeg = fovyDeg;
    c.width = width;
    c.height = height;
    glm::dvec3 ctr = box.center(), half = 0.5 * (box.hi - box.lo);
    double tanY = std::tan(glm::radians(fovyDeg) * 0.5);
    double tanX = tanY * width / height;
    const double margin = 1.1;
    double d = 0;
    for (int k = 0; k < 8; ++k) {
        glm::dvec3 q((k & 1) ? half.x : -half.x, (k & 2) ? half.y : -half.y, (k & 4) ? half.z : -half.z);
        d = std::max(d, q.z + std::abs(q.x) * margin / tanX);
        d = std::max(d, q.z + std::abs(q.y) * margin / tanY);
    }
    if (!(d > 0)) d = 1.0;
    c.target = ctr;
    c.eye = ctr + glm::dvec3(0, 0, d);
    c.up = {0, 1, 0};
    c.fitClipPlanes(box);
    return c;
}

glm::dvec3 Camera::forward() const { return glm::normalize(target - eye); }

glm::dmat4 Camera::view() const { return glm::lookAt(eye, target, up); }

glm::dmat4 Camera::projection() const {
    return glm::perspective(glm::radians(fovyDeg), static_cast<double>(width) / height, znear, zfar);
}

void Camera::fitClipPlanes(const Bounds3& box, const Bounds3* core) {
    const glm::dvec3 f = forward();
    auto depths = [&](const Bounds3& b, double& lo, double& hi) {  // of its corners along the view
        lo = 1e300, hi = -1e300;
        for (int k = 0; k < 8; ++k) {
            glm::dvec3 q((k & 1) ? b.hi.x : b.lo.x, (k & 2) ? b.hi.y : b.lo.y, (k & 4) ? b.hi.z : b.lo.z);
            double z = glm::dot(q - eye, f);
            lo = std::min(lo, z);
            hi = std::max(hi, z);
        }
    };
    double dmin, dmax;
    depths(box, dmin, dmax);
    double diag = std::max(box.diagonal(), 1e-9);
    zfar = std::max(dmax, diag * 1e-3) * 1.05 + diag * 0.05;
    if (dmin > diag * 1e-3) {
        znear = dmin * 0.9;
        return;
    }
    // Camera inside the box: near plane a small fraction of the box size,
    // and nearer than the undisplaced part where the eye is outside it.
    znear = std::max(diag * 1e-4, zfar * 1e-5);
    if (core && !core->empty()) {
        double cmin, cmax;
        depths(*core, cmin, cmax);
        if (cmin > 0) znear = std::min(znear, std::max(cmin * 0.5, zfar * 1e-7));
    }
}

double Camera::focalPixels() const { return height / (2.0 * std::tan(glm::radians(fovyDeg) * 0.5)); }

double Camera::pixelsPerUnit(double depth) const { return depth > 0 ? focalPixels() / depth : 0.0; }

bool Camera::project(const glm::dvec3& p, glm::dvec2& px, double* depth) const {
    return Projector(*this).project(p, px, depth);
}

Projector::Projector(const Camera& c) {
    eye = c.eye;
    fwd = c.forward();
    right = glm::normalize(glm::cross(fwd, c.up));
    upv = glm::cross(right, fwd);
    focal = c.focalPixels();
    cx = 0.5 * c.width;
    cy = 0.5 * c.height;
    width = c.width;
    height = c.height;
}

}  // namespace subdisp
