#pragma once
/// @file
/// Geometry basics shared by every process: ENU world frame, SI units, radians.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

namespace cinemesh {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

/// Converts degrees (used only at the user-facing and Bebop boundaries) to radians.
constexpr double deg_to_rad(double degrees) { return degrees * std::numbers::pi / 180.0; }
/// Converts radians to degrees.
constexpr double rad_to_deg(double radians) { return radians * 180.0 / std::numbers::pi; }

/// Wraps an angle to [-pi, pi).
inline double wrap_angle(double angle) {
  const double two_pi = 2.0 * std::numbers::pi;
  double wrapped = std::fmod(angle + std::numbers::pi, two_pi);
  if (wrapped < 0.0) wrapped += two_pi;
  return wrapped - std::numbers::pi;
}

/// Rotates @p v about the world z axis by @p yaw (counter-clockwise seen from above).
inline Vec3 rotate_yaw(const Vec3& v, double yaw) {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
}

/// Axis-aligned box given by its two extreme corners.
struct AlignedBox {
  Vec3 min = Vec3::Zero();  ///< Corner with the smallest coordinates.
  Vec3 max = Vec3::Zero();  ///< Corner with the largest coordinates.

  /// True when @p p lies inside or on the boundary.
  bool contains(const Vec3& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
};

/// Unit axes of a camera that looks at a target with a level horizon, as the Bebop's
/// camera does (the drone yaws, the gimbal pitches, nothing rolls). Straight above or
/// below the target the yaw is arbitrary: `level` is then false and right and up are 0.
template <typename Vector>
struct CameraAxes {
  Vector forward, right, up;
  bool level = true;
};

template <typename Vector>
CameraAxes<Vector> camera_axes(const Vector& camera, const Vector& target) {
  using Real = typename Vector::Scalar;
  CameraAxes<Vector> axes;
  axes.forward = (target - camera).normalized();
  const Real horizontal = std::hypot(axes.forward.x(), axes.forward.y());
  axes.level = horizontal > Real(1e-6);
  axes.right = axes.level ? Vector(axes.forward.y() / horizontal, -axes.forward.x() / horizontal, Real(0)) : Vector::Zero();
  axes.up = axes.right.cross(axes.forward);
  return axes;
}

}  // namespace cinemesh
