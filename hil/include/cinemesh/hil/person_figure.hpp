#pragma once
/// @file
/// People as the bench's cameras see them: a walking figure built from a few dozen
/// shaded 3-D facets (faceted head with hair, neck, shoulders, torso, two arms, two legs
/// with a walk cycle, shoes), projected with the pinhole model and filled with OpenCV,
/// so that a pedestrian detector (OpenCV's HOG people detector) finds her from a
/// drone's viewpoint as it would find a real person. The actor and bystanders are drawn
/// with it; person_box() is the ground truth a detection is compared with.

#include "cinemesh/common/camera.hpp"

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace cinemesh::hil {

/// Clothing and skin colours of one person (BGR).
struct PersonLook {
  cv::Scalar skin, hair, shirt, trousers, shoes;
};

/// A few distinct, everyday looks; look 0 is the actor's by default and differs from all
/// the others.
const std::vector<PersonLook>& person_looks();

/// Where a person stands and how far into her stride she is.
struct PersonPose {
  Vec3 feet = Vec3::Zero();       ///< Between her feet, on the ground [m].
  double heading = 0.0;           ///< ENU direction she faces [rad].
  double height = 1.8;            ///< Soles to the top of the head, standing [m].
  double stride_phase = 0.0;      ///< Walk cycle [rad]; the legs and arms swing with sin(stride_phase).
  double stride_amplitude = 1.0;  ///< 0: standing still, 1: a normal walk.
  int look = 0;                   ///< Index into person_looks() (taken modulo their count).
};

/// Draws the person into @p image (CV_8UC3) as the camera at @p frame sees her: her parts
/// in painter's order (far to near), back faces culled, faces shaded by the renderer's
/// fixed light (her shirt evenly, as HOG likes it), edges anti-aliased by supersampling;
/// parts behind the camera's near plane are clipped. @p model gives the projection. Pixels
/// she does not cover are left exactly as they were, and the same inputs always give the
/// same pixels. About 0.1-0.4 ms (20-200 px tall).
void draw_person(const CameraModel& model, const CameraFrame& frame, const PersonPose& pose, cv::Mat& image);

/// The person's tight image box (head top to soles, both arms) for the same camera: the
/// bounds of what draw_person() covers, which may reach beyond the image. nullopt when no
/// part of her is in front of the near plane.
std::optional<cv::Rect2d> person_box(const CameraModel& model, const CameraFrame& frame, const PersonPose& pose);

}  // namespace cinemesh::hil
