#include "orbit_camera.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace subdisp::view {

void OrbitCamera::setUp(const glm::dvec3& up) {
    double l = glm::length(up);
    up_ = l > 0 && std::isfinite(l) ? up / l : glm::dvec3(0, 1, 0);
    glm::dvec3 ref(0, 0, 1);
    if (std::abs(glm::dot(ref, up_)) > 0.99) ref = glm::dvec3(1, 0, 0);
    back0_ = glm::normalize(ref - up_ * glm::dot(ref, up_));
    right0_ = glm::cross(up_, back0_);
}

OrbitCamera OrbitCamera::fromCamera(const Camera& cam) {
    OrbitCamera o;
    glm::dvec3 d = cam.eye - cam.target;
    double dist = glm::length(d);
    glm::dvec3 dir = dist > 0 ? d / dist : glm::dvec3(0, 0, 1);
    // Up orthogonalised against the view direction is the same camera; the
    // basis keeps cam.up itself as its fixed axis.
    o.setUp(cam.up);
    o.target_ = cam.target;
    o.distance_ = dist > 0 ? dist : 1.0;
    o.fovy_ = cam.fovyDeg;
    double s = std::clamp(glm::dot(dir, o.up_), -1.0, 1.0);
    o.pitch_ = std::clamp(glm::degrees(std::asin(s)), -kMaxPitch, kMaxPitch);
    o.yaw_ = glm::degrees(std::atan2(glm::dot(dir, o.right0_), glm::dot(dir, o.back0_)));
    return o;
}

glm::dvec3 OrbitCamera::eye() const {
    double y = glm::radians(yaw_), p = glm::radians(pitch_);
    glm::dvec3 dir = std::cos(p) * (std::sin(y) * right0_ + std::cos(y) * back0_) + std::sin(p) * up_;
    return target_ + distance_ * dir;
}

Camera OrbitCamera::camera(int width, int height, const Bounds3& clipBox, const Bounds3* core) const {
    Camera c;
    c.eye = eye();
    c.target = target_;
    c.up = up_;
    c.fovyDeg = fovy_;
    c.width = std::max(1, width);
    c.height = std::max(1, height);
    if (!clipBox.empty()) c.fitClipPlanes(clipBox, core);
    return c;
}

void OrbitCamera::orbit(double dYawDeg, double dPitchDeg) {
    if (!std::isfinite(dYawDeg) || !std::isfinite(dPitchDeg)) return;
    yaw_ = std::remainder(yaw_ + dYawDeg, 360.0);
    pitch_ = std::clamp(pitch_ + dPitchDeg, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::pan(double dxPx, double dyPx, int viewportHeight) {
    if (viewportHeight <= 0 || !std::isfinite(dxPx) || !std::isfinite(dyPx)) return;
    Camera c = camera(1, 1);
    Projector P(c);
    double unitsPerPx = 2.0 * distance_ * std::tan(glm::radians(fovy_) * 0.5) / viewportHeight;
    // Content follows the cursor: the target moves the opposite way.
    target_ += (-dxPx * P.right + dyPx * P.upv) * unitsPerPx;
}

void OrbitCamera::zoom(double factor) {
    if (!(factor > 0) || !std::isfinite(factor)) return;
    distance_ = std::clamp(distance_ * factor, minDistance_, maxDistance_);
}

void OrbitCamera::fit(const Bounds3& box, double aspect) {
    if (box.empty()) return;
    target_ = box.center();
    double r = std::max(0.5 * box.diagonal(), 1e-9);
    double halfY = glm::radians(fovy_) * 0.5;
    double halfX = std::atan(std::tan(halfY) * (aspect > 0 ? aspect : 1.0));
    double half = std::min(halfY, halfX);
    setDistanceLimits(r * 1e-3, r * 1e3);
    distance_ = std::clamp(1.05 * r / std::sin(half), minDistance_, maxDistance_);
}

void OrbitCamera::setFovy(double deg) {
    if (std::isfinite(deg)) fovy_ = std::clamp(deg, 5.0, 120.0);
}

void OrbitCamera::setDistance(double d) {
    if (d > 0 && std::isfinite(d)) distance_ = std::clamp(d, minDistance_, maxDistance_);
}

void OrbitCamera::setAngles(double yawDeg, double pitchDeg) {
    yaw_ = 0;
    pitch_ = 0;
    orbit(yawDeg, pitchDeg);
}

void OrbitCamera::setDistanceLimits(double lo, double hi) {
    if (!(lo > 0) || !(hi >= lo)) return;
    minDistance_ = lo;
    maxDistance_ = hi;
}

}  // namespace subdisp::view
