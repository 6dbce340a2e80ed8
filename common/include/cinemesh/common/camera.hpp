#pragma once
/// @file
/// A drone's camera as geometry: the Bebop 2's pinhole model, where the camera is and
/// looks (drone heading plus gimbal tilt and pan), projection of world points, and the
/// ray back through a pixel box. The bench renders with it, the onboard detector turns
/// its pixels into rays with it, and the master never needs it (it fuses rays).

#include "cinemesh/common/actor_ray.hpp"
#include "cinemesh/common/geometry.hpp"

#include <opencv2/core/types.hpp>

#include <cmath>
#include <optional>
#include <vector>

namespace cinemesh {

/// Image size and field of view. The defaults are the Bebop 2's video stream: 856 x 480
/// with fx about 537 and fy about 527 px (bebop_autonomy's calibration), 77 x 49 degrees.
struct CameraModel {
  int width = 856;
  int height = 480;
  double horizontal_fov = 2.0 * std::atan(428.0 / 537.0);
  double vertical_fov = 2.0 * std::atan(240.0 / 527.0);
  double near = 0.1;  ///< Nearer geometry is clipped [m].
  double fx() const;
  double fy() const;
};

/// Where a camera is and where it looks.
struct CameraPose {
  Vec3 position = Vec3::Zero();
  double yaw = 0.0;   ///< ENU heading of the drone [rad].
  double tilt = 0.0;  ///< Gimbal tilt, positive up [rad].
  double pan = 0.0;   ///< Gimbal pan, positive right [rad].
};

/// The camera's axes in the world: x right, y down, z forward (OpenCV's convention).
struct CameraFrame {
  Vec3 origin, right, down, forward;
  explicit CameraFrame(const CameraPose& pose);
  /// The point in camera coordinates.
  Vec3 to_camera(const Vec3& world) const;
};

/// A camera at @p position whose heading and tilt put @p target in the image's middle
/// (no pan).
CameraPose aimed_at(const Vec3& position, const Vec3& target);

/// The pixel of a world point, if it is in front of the camera (it may lie outside the image).
std::optional<cv::Point2d> project(const CameraModel& model, const CameraPose& pose, const Vec3& world);

/// Whether a world point is in front of the camera and inside the image.
bool in_view(const CameraModel& model, const CameraPose& pose, const Vec3& world);

/// @p polygon (camera coordinates) clipped to z >= @p near (Sutherland-Hodgman, one
/// plane), into @p out: what of it is in front of the camera.
void clip_near(const std::vector<Vec3>& polygon, double near, std::vector<Vec3>& out);

/// The ray from a camera at @p pose through the middle of the pixel box @p box, and the
/// box's angular height.
ActorRay ray_through(const CameraModel& model, const CameraPose& pose, const cv::Rect2d& box);

}  // namespace cinemesh
