#pragma once
/// @file
/// Each drone's camera image, as the bench renders it (OpenCV): a pinhole camera
/// with the Bebop 2's field of view at the drone's position, heading and gimbal
/// tilt/pan; sky, ground with a 5 m grid, the obstacles (shaded faces, back faces
/// culled, far bodies drawn first), the actor and the bystanders as walking people
/// (person_figure.hpp), and the other drones. Frames are what the onboard person
/// detector and the director consume.

#include "cinemesh/common/actor_script.hpp"
#include "cinemesh/common/camera.hpp"
#include "cinemesh/common/obstacles.hpp"
#include "cinemesh/hil/person_figure.hpp"

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace cinemesh::hil {

/// What moves in a frame besides the static world.
struct DynamicScene {
  PersonPose actor;                    ///< Her (look 0).
  std::vector<PersonPose> bystanders;  ///< Other people walking about.
  std::vector<Vec3> drones;            ///< Other drones' centres (not the camera's own).
};

/// A person of @p height in @p state (a script's) as the renderer draws her at @p t:
/// walking in step with her speed (a stride cycle a second at 1.4 m/s), still when she stops.
PersonPose person_pose(const ActorState& state, double height, double t, int look);

/// Colours used, BGR. The drones are drawn flat, in exactly their colour (the director
/// measures how much of a frame they cover).
namespace palette {
inline const cv::Scalar kSky{235, 206, 135};
inline const cv::Scalar kGround{80, 140, 90};
inline const cv::Scalar kGrid{70, 120, 78};
inline const cv::Scalar kObstacle{150, 150, 160};
inline const cv::Scalar kFoliage{40, 110, 40};
// Magenta: no clothing, skin or hair of the people, nor any blend of their edges with the
// world, comes near it (a dark grey did: the director took people's hair and trousers for drones).
inline const cv::Scalar kDrone{255, 0, 255};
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
    std::optional<PersonPose> person;  ///< Drawn as a walking person instead of faces.
  };
  static Solid box_solid(const OrientedBox& box, const cv::Scalar& colour);
  static Solid cylinder_solid(const VerticalCylinder& cylinder, const cv::Scalar& colour);
  void draw(const Solid& solid, const CameraFrame& frame, cv::Mat& image) const;
  void draw_ground(const CameraFrame& frame, cv::Mat& image) const;

  CameraModel model_;
  std::vector<Solid> world_;
};

}  // namespace cinemesh::hil
