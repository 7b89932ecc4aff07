// The viewer's camera controller: the eye on a sphere around a target, with
// a fixed world "up" (no roll), and the pan / zoom / fit operations the mouse
// and keys drive. Pure math (no GL): it produces core Cameras.
//
// Parameters: the eye is
//   target + distance * (cos(pitch) * (sin(yaw) * right0 + cos(yaw) * back0) + sin(pitch) * up)
// where (right0, up, back0) is a right-handed orthonormal basis fixed when
// the controller is made: up = the camera's up vector, back0 = +Z projected
// perpendicular to up (+X when up is along Z). yaw = 0, pitch = 0 looks
// along -back0. Angles in degrees; pitch is clamped to +-kMaxPitch so the
// view direction is never parallel to up (Camera::make would reject it).
#pragma once

#include "core/camera.h"
#include "core/mesh.h"

namespace subdisp::view {

class OrbitCamera {
public:
    static constexpr double kMaxPitch = 89.0;

    OrbitCamera() { setUp({0, 1, 0}); }
    // The orbit that reproduces cam's eye, target, up and fov (the up vector
    // is orthogonalised: the controller has no roll).
    static OrbitCamera fromCamera(const Camera& cam);

    // Camera of the given pixel size, clip planes fitted to `clipBox` (when
    // not empty; `core`: Camera::fitClipPlanes). Eye, target, up and fov as
    // the parameters say.
    Camera camera(int width, int height, const Bounds3& clipBox = {}, const Bounds3* core = nullptr) const;

    glm::dvec3 eye() const;
    glm::dvec3 target() const { return target_; }
    double distance() const { return distance_; }
    double yawDeg() const { return yaw_; }
    double pitchDeg() const { return pitch_; }
    double fovyDeg() const { return fovy_; }
    glm::dvec3 up() const { return up_; }

    // Rotates the eye about the target: yaw about up, pitch toward up.
    void orbit(double dYawDeg, double dPitchDeg);
    // Moves the target (and eye) in the view plane so that the point at the
    // target's depth follows the cursor: a drag of (dx, dy) pixels (y down)
    // in a view `viewportHeight` pixels tall.
    void pan(double dxPx, double dyPx, int viewportHeight);
    // Multiplies the distance by `factor` (> 0; < 1 moves closer), keeping it
    // within [minDistance, maxDistance].
    void zoom(double factor);
    // Looks at the centre of `box` from the current direction, from the
    // nearest distance at which the box's bounding sphere fits the view
    // (both field-of-view axes) with a 5% margin. Limits follow the box.
    void fit(const Bounds3& box, double aspect);
    void setFovy(double deg);   // clamped to [5, 120]
    void setTarget(const glm::dvec3& t) { target_ = t; }
    void setDistance(double d);
    void setAngles(double yawDeg, double pitchDeg);
    // Zoom limits (object units); fit() sets them from the box.
    void setDistanceLimits(double lo, double hi);

private:
    void setUp(const glm::dvec3& up);
    glm::dvec3 target_{0}, up_{0, 1, 0}, right0_{1, 0, 0}, back0_{0, 0, 1};
    double distance_ = 5, yaw_ = 0, pitch_ = 0, fovy_ = 40;
    double minDistance_ = 1e-6, maxDistance_ = 1e9;
};

}  // namespace subdisp::view
