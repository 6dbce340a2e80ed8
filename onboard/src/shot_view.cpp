#include "cinemesh/onboard/shot_view.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace cinemesh {
namespace {

/// Where this drone's camera is at @p t: on its trajectory (or where it is now).
Vec3 camera_at(const ShotViewInputs& in, double t) { return in.own.empty() ? in.pose.position : in.own.position(t); }

/// Whether drone @p other_at, counted with @p reach [m] round its middle, reaches into a
/// frame from @p pose, near enough to count (reach 0: its middle is in the frame).
bool reaches_frame(const ShotViewInputs& in, const CameraPose& pose, const Vec3& other_at, double reach) {
  const double distance = (other_at - pose.position).norm();
  if (distance > in.visible_range) return false;
  const std::optional<cv::Point2d> pixel = project(in.model, pose, other_at);
  if (!pixel) return false;
  const double margin = std::sqrt(in.model.fx() * in.model.fy()) * reach / std::max(distance, in.model.near);  // [px]
  return pixel->x >= -margin && pixel->x < in.model.width + margin && pixel->y >= -margin && pixel->y < in.model.height + margin;
}

/// What a drone's foresight counts as in its frame: another's body and kOtherDroneSlackM
/// round it, as the bench's image (or a field's) comes from the gimbal's real pose and the
/// other's real position, neither of which a drone knows to the pixel.
double foreseen_reach(const ShotViewInputs& in) { return in.drone_radius + kOtherDroneSlackM; }

}  // namespace

double other_drones_share(const ShotViewInputs& in) {
  double share = 0.0;
  const double frame = static_cast<double>(in.model.width) * static_cast<double>(in.model.height);
  for (const Trajectory& other : in.others) {
    if (other.empty()) continue;
    const Vec3 at = other.position(in.t);
    if (!reaches_frame(in, in.pose, at, 0.0)) continue;
    const double distance = std::max((at - in.pose.position).norm(), in.model.near);
    const double radius_px = std::sqrt(in.model.fx() * in.model.fy()) * in.drone_radius / distance;
    share += std::numbers::pi * radius_px * radius_px / frame;
  }
  return std::min(share, 1.0);
}

double foreseen_clear_s(const ShotViewInputs& in) {
  for (const Trajectory& other : in.others) {
    if (!other.empty() && reaches_frame(in, in.pose, other.position(in.t), foreseen_reach(in))) return 0.0;
  }
  if (!in.actor) return std::numeric_limits<double>::infinity();  // no aim to foresee: only now counts
  for (double ahead = kForeseenStepS; ahead <= kForeseenClearS + 1e-9; ahead += kForeseenStepS) {
    const double when = in.t + ahead;
    const CameraPose pose = aimed_at(camera_at(in, when), in.actor->position(when));
    for (const Trajectory& other : in.others) {
      if (!other.empty() && reaches_frame(in, pose, other.position(when), foreseen_reach(in))) return ahead;
    }
  }
  return std::numeric_limits<double>::infinity();
}

bool hidden_by_world(const ShotViewInputs& in) {
  if (in.world == nullptr || !in.actor) return false;
  // Sampled finer than any obstacle is thin, and not where the drone or she stands (a
  // grid cell rasterized around them reads as inside).
  constexpr double kStep = 0.1, kClearOfEnds = 0.3;  // [m]
  const Vec3 from = in.pose.position, to = in.actor->position(in.t);
  const double length = (to - from).norm();
  for (double s = kClearOfEnds; s < length - kClearOfEnds; s += kStep) {
    if (in.world->value(from + (to - from) * (s / length)) < 0.0) return true;
  }
  return false;
}

CameraView shot_view(const ShotViewInputs& in) {
  CameraView view;
  view.camera = in.camera;
  const std::optional<double> seen = hidden_by_world(in) ? std::nullopt : in.actor_seen;
  view.sees_actor = seen.has_value();
  // From her front: the cosine between her heading (where the forecast moves her) and the
  // direction from her to the camera; a standing actor has no front to prefer.
  double from_front = 0.0;
  if (in.actor) {
    const Vec3 motion = in.actor->velocity(in.t);
    const Vec3 to_camera = in.pose.position - in.actor->position(in.t);
    const double speed = motion.head<2>().norm(), distance = to_camera.head<2>().norm();
    constexpr double kWalking = 0.2;  // [m/s]
    const bool walking = speed >= kWalking;
    if (walking && distance > 1e-6) from_front = motion.head<2>().dot(to_camera.head<2>()) / (speed * distance);
    const std::optional<double> heading = walking ? std::optional<double>(std::atan2(motion.y(), motion.x())) : in.actor_heading;
    view.type = shot_type_of(in.model.vertical_fov, in.pose.position, in.actor->position(in.t), in.actor_height, heading);
  }
  const double prior_cost = 0.5 * (1.0 - std::clamp(from_front, -1.0, 1.0));
  view.quality = shot_quality(seen.value_or(0.0), other_drones_share(in), prior_cost);
  view.clear_ahead_s = foreseen_clear_s(in);
  return view;
}

}  // namespace cinemesh
