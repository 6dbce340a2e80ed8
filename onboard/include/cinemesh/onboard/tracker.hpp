#pragma once
/// @file
/// The 50 Hz trajectory tracker: a PID position loop producing a velocity command,
/// turned into the Bebop 2's PCMD percentages under its tilt, vertical-speed and
/// rotation limits, plus the yaw and gimbal tilt that keep the actor centred.

#include "cinemesh/common/geometry.hpp"

#include <cstdint>
#include <vector>

namespace cinemesh {

/// Waypoints at a fixed time step (the local planner's output), sampled linearly.
class Trajectory {
 public:
  Trajectory() = default;
  /// @p waypoints at @p t0, t0 + dt, ...; needs dt > 0 and at least one waypoint.
  Trajectory(double t0, double dt, std::vector<Vec3> waypoints);

  /// Position at @p t (clamped to the trajectory's span).
  Vec3 position(double t) const;
  /// Velocity at @p t (of the segment containing t; zero outside the span).
  Vec3 velocity(double t) const;
  double start_time() const { return t0_; }
  double end_time() const;
  bool empty() const { return waypoints_.empty(); }
  /// The same trajectory with every waypoint moved into @p box (a geofence).
  Trajectory clamped(const AlignedBox& box) const;

 private:
  double t0_ = 0.0;
  double dt_ = 1.0;
  std::vector<Vec3> waypoints_;
};

/// Gains and the autopilot's limits.
struct TrackerConfig {
  double kp = 1.0;                              ///< Position error [m] -> velocity [m/s].
  double ki = 0.3;                              ///< Integral of the position error [m s] -> velocity.
  double kd = 0.4;                              ///< Velocity error [m/s] -> velocity.
  double integral_limit = 0.5;                  ///< Anti-windup bound on each integral component [m s].
  double integral_zone = 0.5;                   ///< Integrate only within this position error [m] (anti-windup).
  double max_speed = 5.0;                       ///< Horizontal velocity command bound [m/s].
  double velocity_gain = 2.0;                   ///< Velocity error [m/s] -> acceleration [m/s^2].
  double drag = 0.35;                           ///< The airframe's linear drag [1/s], fed forward (Bebop 2).
  double max_tilt = deg_to_rad(20.0);           ///< The Bebop's max tilt setting (PCMD 100 %).
  double max_vertical_speed = 1.5;              ///< The Bebop's max vertical speed setting [m/s].
  double max_rotation_speed = deg_to_rad(100.0);///< The Bebop's max rotation speed setting [rad/s].
  double yaw_gain = 2.0;                        ///< Heading error [rad] -> yaw rate [rad/s].
};

/// What the drone knows about itself and its target at one tick.
struct TrackerInput {
  Vec3 position = Vec3::Zero();         ///< ENU [m].
  Vec3 velocity = Vec3::Zero();         ///< ENU [m/s].
  double yaw = 0.0;                     ///< ENU heading [rad].
  Vec3 target_position = Vec3::Zero();  ///< The trajectory now.
  Vec3 target_velocity = Vec3::Zero();
  Vec3 actor = Vec3::Zero();            ///< Where the camera should point.
};

/// One tick's commands.
struct TrackerCommand {
  std::int8_t roll = 0;   ///< PCMD %, right positive.
  std::int8_t pitch = 0;  ///< PCMD %, forward positive.
  std::int8_t yaw = 0;    ///< PCMD %, clockwise positive.
  std::int8_t gaz = 0;    ///< PCMD %, up positive.
  double gimbal_tilt_deg = 0.0;        ///< Camera tilt within the Bebop's [-83, 17] degrees.
  Vec3 velocity_command = Vec3::Zero();///< The PID's velocity demand [m/s], for logs.
};

/// The PID tracker; one per drone, stepped at 50 Hz.
class Tracker {
 public:
  explicit Tracker(TrackerConfig config = {});

  /// Advances by @p dt seconds and returns the commands.
  TrackerCommand step(const TrackerInput& input, double dt);

  /// Forgets the integral (after take-off, a failsafe, a new trajectory far away).
  void reset();

  const Vec3& integral() const { return integral_; }

 private:
  TrackerConfig config_;
  Vec3 integral_ = Vec3::Zero();
};

}  // namespace cinemesh
