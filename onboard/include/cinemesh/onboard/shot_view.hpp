#pragma once
/// @file
/// A drone's own camera as a shot for the director (master/director.hpp), from what the
/// drone itself knows: whether its person tracker found her in the newest frame, where
/// its own estimate puts the camera, the other drones' expected trajectories and the
/// master's forecast of her. Nothing of the bench's truth: a drone on a field can tell it.

#include "cinemesh/common/camera.hpp"
#include "cinemesh/common/signed_distance_field.hpp"
#include "cinemesh/master/director.hpp"
#include "cinemesh/onboard/tracker.hpp"

#include <optional>
#include <vector>

namespace cinemesh {

/// How far ahead a camera is foreseen to stay clear of the other drones [s], and the step.
inline constexpr double kForeseenClearS = 4.0;
inline constexpr double kForeseenStepS = 0.25;
/// How far from where a drone's trajectory puts another drone it may really be, beside its
/// body, when judging whether it reaches into the frame [m].
inline constexpr double kOtherDroneSlackM = 0.25;

/// What one drone knows of its camera's frame at time t.
struct ShotViewInputs {
  int camera = 0;              ///< The drone's id.
  double t = 0.0;              ///< When the frame arrived [s].
  CameraModel model;           ///< The frame's size and the lens.
  CameraPose pose;             ///< Where its own estimate has the camera, looking where the gimbal was told to.
  /// Her visible share (0..1: the tracker's score) when the tracker found her in this very
  /// frame; nullopt when it did not.
  std::optional<double> actor_seen;
  /// This drone's planned trajectory (empty: it stays where it is).
  Trajectory own;
  std::vector<Trajectory> others;  ///< The other airborne drones' expected trajectories.
  std::optional<Trajectory> actor;  ///< The forecast of her middle (none: she is not known yet).
  /// Her heading as the forecast gives it (the fusion keeps it while she stands); her
  /// motion along the forecast when she walks.
  std::optional<double> actor_heading;
  double actor_height = 1.7;       ///< [m]
  double drone_radius = 0.25;      ///< A Bebop 2 fits in this sphere [m].
  double visible_range = 40.0;     ///< A drone farther than this is a speck, not "in frame" [m].
  /// The mapped obstacles (nullptr: none known): a detector finds a person whose middle a
  /// pillar hides from her legs and head, but the shot does not show her.
  const SignedDistanceField* world = nullptr;
};

/// The share of the frame the other drones cover (their spheres' projected discs) at the
/// frame's time, each within visible_range and in the frame.
double other_drones_share(const ShotViewInputs& in);

/// How long no other drone is foreseen in the frame [s]: everyone flying on along their
/// trajectories and this camera turning to keep her in the middle; 0 when one reaches into
/// it now, infinity when none does within kForeseenClearS. A drone reaches into the frame
/// when its body, and kOtherDroneSlackM round it, does: one whose middle is just outside
/// the edge counts.
double foreseen_clear_s(const ShotViewInputs& in);

/// Whether a mapped obstacle stands between the camera and her middle as the forecast has
/// it at the frame's time (false with no map or no forecast).
bool hidden_by_world(const ShotViewInputs& in);

/// The camera's view as the director weighs it: shot_quality of her visible share (none
/// while hidden_by_world), the
/// other drones' share and the prior (0 seen from her front, 1 from behind; her heading
/// from the forecast's motion, half when she stands), foreseen_clear_s and the shot type.
CameraView shot_view(const ShotViewInputs& in);

}  // namespace cinemesh
