#include "cinemesh/onboard/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cinemesh {
namespace {

constexpr double kGravity = 9.81;

std::int8_t percent(double fraction) {
  return static_cast<std::int8_t>(std::lround(std::clamp(fraction, -1.0, 1.0) * 100.0));
}

}  // namespace

Trajectory::Trajectory(double t0, double dt, std::vector<Vec3> waypoints)
    : t0_(t0), dt_(dt), waypoints_(std::move(waypoints)) {
  if (!(dt > 0.0) || waypoints_.empty()) throw std::invalid_argument("trajectory needs dt > 0 and a waypoint");
}

double Trajectory::end_time() const { return t0_ + dt_ * static_cast<double>(waypoints_.size() - 1); }

Trajectory Trajectory::clamped(const AlignedBox& box) const {
  Trajectory out = *this;
  for (Vec3& p : out.waypoints_) p = p.cwiseMax(box.min).cwiseMin(box.max);
  return out;
}

Vec3 Trajectory::position(double t) const {
  const double u = std::clamp((t - t0_) / dt_, 0.0, static_cast<double>(waypoints_.size() - 1));
  const auto i = std::min(static_cast<std::size_t>(u), waypoints_.size() - 1);
  if (i + 1 >= waypoints_.size()) return waypoints_.back();
  const double f = u - static_cast<double>(i);
  return waypoints_[i] + f * (waypoints_[i + 1] - waypoints_[i]);
}

Vec3 Trajectory::velocity(double t) const {
  if (waypoints_.size() < 2 || t < t0_ || t >= end_time()) return Vec3::Zero();
  const auto i = std::min(static_cast<std::size_t>((t - t0_) / dt_), waypoints_.size() - 2);
  return (waypoints_[i + 1] - waypoints_[i]) / dt_;
}

Tracker::Tracker(TrackerConfig config) : config_(config) {}

void Tracker::reset() { integral_ = Vec3::Zero(); }

TrackerCommand Tracker::step(const TrackerInput& in, double dt) {
  TrackerCommand out;
  const Vec3 error = in.target_position - in.position;
  const Vec3 error_rate = in.target_velocity - in.velocity;

  // PID on position with velocity feed-forward; the derivative acts on the velocity
  // error, so that a jump of the target does not kick.
  // Anti-windup, twice: integrate only near the target, and not while saturated (below).
  const Vec3 increment = error.norm() < config_.integral_zone ? Vec3(error * dt) : Vec3::Zero();
  const Vec3 candidate_integral =
      (integral_ + increment).cwiseMax(-config_.integral_limit).cwiseMin(config_.integral_limit);
  Vec3 command = in.target_velocity + config_.kp * error + config_.ki * candidate_integral + config_.kd * error_rate;
  // Saturate: horizontal speed and vertical speed.
  bool saturated = false;
  const double horizontal = std::hypot(command.x(), command.y());
  if (horizontal > config_.max_speed) {
    command.x() *= config_.max_speed / horizontal;
    command.y() *= config_.max_speed / horizontal;
    saturated = true;
  }
  if (std::abs(command.z()) > config_.max_vertical_speed) {
    command.z() = std::copysign(config_.max_vertical_speed, command.z());
    saturated = true;
  }
  if (!saturated) integral_ = candidate_integral;  // anti-windup: no integration while saturated
  out.velocity_command = command;

  // Velocity loop to tilt: acceleration demand along the drone's forward and right axes.
  // Drag is fed forward so that a steady velocity needs no velocity error.
  const Vec3 acceleration = config_.velocity_gain * (command - in.velocity) + config_.drag * command;
  const double forward = std::cos(in.yaw) * acceleration.x() + std::sin(in.yaw) * acceleration.y();
  const double right = std::sin(in.yaw) * acceleration.x() - std::cos(in.yaw) * acceleration.y();
  out.pitch = percent(std::atan(forward / kGravity) / config_.max_tilt);
  out.roll = percent(std::atan(right / kGravity) / config_.max_tilt);
  out.gaz = percent(command.z() / config_.max_vertical_speed);

  // Heading at the actor; the Bebop's yaw is clockwise positive, ENU yaw counter-clockwise.
  const Vec3 to_actor = in.actor - in.position;
  if (std::hypot(to_actor.x(), to_actor.y()) > 1e-3) {
    const double heading_error = wrap_angle(std::atan2(to_actor.y(), to_actor.x()) - in.yaw);
    const double rate = std::clamp(config_.yaw_gain * heading_error, -config_.max_rotation_speed,
                                   config_.max_rotation_speed);
    out.yaw = percent(-rate / config_.max_rotation_speed);
  }
  // Gimbal: the actor vertically centred, within the camera's range.
  const double elevation = std::atan2(to_actor.z(), std::hypot(to_actor.x(), to_actor.y()));
  out.gimbal_tilt_deg = std::clamp(rad_to_deg(elevation), -83.0, 17.0);
  return out;
}

}  // namespace cinemesh
