#pragma once
/// @file
/// Each drone's camera image, as the bench renders it (OpenCV): a pinhole camera
/// with the Bebop 2's field of view at the drone's position, heading and gimbal
/// tilt/pan; sky, ground with a 5 m grid, the obstacles (shaded faces, back faces
/// culled, far bodies drawn first), the actor in a colour nothing else has, and the
/// other drones. Frames are what detection (onboard) and the director consume.

#include "cinemesh/common/obstacles.hpp"

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace cinemesh::hil {

/// Image size and field of view (Bebop 2: about 80 x 50 degrees).
struct CameraModel {
  int width = 640;
  int height = 360;
  double horizontal_fov = deg_to_rad(80.0);
  double vertical_fov = deg_to_rad(50.0);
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

/// The pixel of a world point, if it is in front of the camera (it may lie outside the image).
std::optional<cv::Point2d> project(const CameraModel& model, const CameraPose& pose, const Vec3& world);

/// Whether a world point is in front of the camera and inside the image.
bool in_view(const CameraModel& model, const CameraPose& pose, const Vec3& world);

/// What moves in a frame besides the static world.
struct DynamicScene {
  Vec3 actor_base = Vec3::Zero();  ///< Actor's feet [m].
  double actor_height = 1.8;
  double actor_radius = 0.3;
  std::vector<Vec3> drones;        ///< Other drones' centres (not the camera's own).
};

/// Colours used, BGR. The actor's is unique in every frame (detection relies on it); the
/// actor and the drones are drawn flat, in exactly these colours.
namespace palette {
inline const cv::Scalar kSky{235, 206, 135};
inline const cv::Scalar kGround{80, 140, 90};
inline const cv::Scalar kGrid{70, 120, 78};
inline const cv::Scalar kObstacle{150, 150, 160};
inline const cv::Scalar kFoliage{40, 110, 40};
inline const cv::Scalar kActor{40, 40, 230};
inline const cv::Scalar kDrone{30, 30, 30};
}  // namespace palette

/// Renders frames of one static world.
class CameraRenderer {
 public:
  CameraRenderer(CameraModel model, const std::vector<Obstacle>& obstacles);
  /// Draws the frame of @p pose into @p image (reallocated to the model's size if needed).
  void render(const CameraPose& pose, const DynamicScene& scene, cv::Mat& image) const;
  const CameraModel& model() const { return model_; }

 private:
  struct Face {
    std::vector<Vec3> corners;  ///< Counter-clockwise seen from outside.
    Vec3 normal;
  };
  struct Solid {
    std::vector<Face> faces;
    Vec3 centre;
    cv::Scalar colour;
    std::optional<Sphere> sphere;  ///< Drawn as a shaded disc instead of faces.
    bool flat = false;             ///< Unshaded: every face in exactly its colour.
  };
  static Solid box_solid(const OrientedBox& box, const cv::Scalar& colour);
  static Solid cylinder_solid(const VerticalCylinder& cylinder, const cv::Scalar& colour);
  void draw(const Solid& solid, const CameraFrame& frame, cv::Mat& image) const;
  void draw_ground(const CameraFrame& frame, cv::Mat& image) const;

  CameraModel model_;
  std::vector<Solid> world_;
};

}  // namespace cinemesh::hil
