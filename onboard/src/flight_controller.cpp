#include "cinemesh/onboard/flight_controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>

namespace cinemesh {

std::optional<DroneEstimate> StateEstimator::update(const Telemetry& telemetry, double now) {
  if (!telemetry.position || !telemetry.velocity || !telemetry.attitude) return estimate_;
  const double dt = estimate_ ? std::max(0.0, now - last_time_) : 0.0;
  last_time_ = now;
  if (!estimate_) {
    estimate_ = DroneEstimate{*telemetry.position, *telemetry.velocity, telemetry.attitude->z()};
    position_fixes_ = telemetry.position_fixes;
    altitude_updates_ = telemetry.altitude_updates;
    return estimate_;
  }
  DroneEstimate& e = *estimate_;
  e.velocity = *telemetry.velocity;
  e.yaw = telemetry.attitude->z();
  e.position += e.velocity * dt;  // dead reckoning between reports
  if (telemetry.position_fixes != position_fixes_) {
    e.position.head<2>() = telemetry.position->head<2>();
    position_fixes_ = telemetry.position_fixes;
  }
  if (telemetry.altitude && telemetry.altitude_updates != altitude_updates_) {
    e.position.z() = *telemetry.altitude;
    altitude_updates_ = telemetry.altitude_updates;
  }
  return estimate_;
}

std::vector<Vec3> return_to_launch_path(const Vec3& from, const Vec3& launch, double height,
                                        const SignedDistanceField& field) {
  std::vector<Vec3> path{from};
  const auto go = [&](const Vec3& to, double speed) {
    const Vec3 start = path.back();
    const int steps = std::max(1, static_cast<int>(std::ceil((to - start).norm() / (speed * 0.5))));
    for (int k = 1; k <= steps; ++k) path.push_back(start + (to - start) * (static_cast<double>(k) / steps));
  };
  // Get out from under the trees first: the nearest spot, in a straight line at this
  // height 0.8 m clear of everything, whose column up to the cruise height is clear;
  // at equal distance the one towards launch. None within 6 m: climb from here.
  const auto column_clear = [&](const Vec3& foot) {
    for (double z = foot.z(); z <= height; z += 0.5) {
      if (!(field.value(Vec3(foot.x(), foot.y(), z)) > 1.0)) return false;
    }
    return true;
  };
  const auto segment_clear = [&](const Vec3& a, const Vec3& b) {
    const int samples = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.25)));
    for (int k = 1; k <= samples; ++k) {
      if (!(field.value(a + (b - a) * (static_cast<double>(k) / samples)) > 0.8)) return false;
    }
    return true;
  };
  const double toward = std::atan2(launch.y() - from.y(), launch.x() - from.x());
  std::optional<Vec3> foot;
  for (double radius = 0.0; radius <= 6.0 && !foot; radius += 0.5) {
    const int directions = radius == 0.0 ? 1 : 16;
    for (int d = 0; d < directions && !foot; ++d) {
      // Directions alternate either side of the one towards launch.
      const double angle = toward + std::numbers::pi / 8.0 * ((d + 1) / 2) * (d % 2 == 0 ? 1.0 : -1.0);
      const Vec3 candidate = from + radius * Vec3(std::cos(angle), std::sin(angle), 0.0);
      if (column_clear(candidate) && segment_clear(from, candidate)) foot = candidate;
    }
  }
  if (foot) go(*foot, 1.0);
  const double cruise = std::max(from.z(), height);
  go(Vec3(path.back().x(), path.back().y(), cruise), 1.0);
  go(Vec3(launch.x(), launch.y(), cruise), 2.0);
  go(launch, 1.0);
  return path;
}

double return_height(const std::vector<Obstacle>& obstacles, int index, double ceiling) {
  double top = 0.0;
  for (const Obstacle& obstacle : obstacles) {
    for (const ConvexPart& part : obstacle.parts) top = std::max(top, bounding_box(part).max.z());
  }
  return std::min(top + 1.5 + index, ceiling);
}

FlightControllerConfig flight_config_for(const DroneDynamicsSpec& dynamics, FlightControllerConfig base) {
  base.tracker.max_tilt = dynamics.max_tilt;
  base.tracker.max_vertical_speed = dynamics.max_vertical_speed;
  base.tracker.max_rotation_speed = dynamics.max_rotation_speed;
  base.tracker.drag = dynamics.drag;
  return base;
}

FlightController::FlightController(FlightControllerConfig config, const SignedDistanceField& field)
    : config_(config), planner_(config.local, field), tracker_(config.tracker) {}

void FlightController::set_shot(Trajectory shot) { shot_ = std::move(shot); }
void FlightController::set_actor_forecast(Trajectory forecast) { forecast_ = std::move(forecast); }
void FlightController::set_others(std::vector<Trajectory> others) { others_ = std::move(others); }

void FlightController::reset() {
  trajectory_ = Trajectory();
  last_replan_.reset();
  tracker_.reset();
}

void FlightController::replan(double now, const DroneEstimate& state) {
  const LocalPlannerConfig& local = config_.local;
  const auto count = static_cast<std::size_t>(local.free_waypoints + 1);
  LocalPlanInput input;
  // Start from the reference being flown, so consecutive plans join up; from the
  // drone itself when it is far off (after a gust, a take-off, a failsafe).
  input.start = state.position;
  if (!trajectory_.empty() && (trajectory_.position(now) - state.position).norm() < config_.restart_distance) {
    input.start = trajectory_.position(now);
  }
  input.shot.reserve(count);
  input.actor.reserve(count);
  input.others.assign(others_.size(), {});
  input.avoid_shots = filming_;
  for (std::size_t i = 0; i < count; ++i) {
    const double t = now + static_cast<double>(i) * local.dt;
    input.shot.push_back(i == 0 ? input.start : shot_->position(t));
    input.actor.push_back(forecast_->position(t));
    for (std::size_t j = 0; j < others_.size(); ++j) input.others[j].push_back(others_[j].position(t));
  }
  const auto started = std::chrono::steady_clock::now();
  LocalPlan plan = planner_.plan(input);
  statistics_.last_replan_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  statistics_.last_costs = plan.costs;
  statistics_.last_iterations = plan.iterations;
  ++statistics_.replans;
  trajectory_ = Trajectory(now, local.dt, std::move(plan.waypoints));
  last_replan_ = now;
}

FlightCommand FlightController::tick(double now, const DroneEstimate& state, double dt) {
  FlightCommand out;
  ++statistics_.ticks;
  const bool due = !last_replan_ || now - *last_replan_ >= config_.replan_period - 1e-9;
  if (shot_ && forecast_ && due) {
    replan(now, state);
    out.replanned = true;
  } else if (trajectory_.empty()) {
    trajectory_ = Trajectory(now, 1.0, {state.position});  // nothing to film yet: hold here
  }
  TrackerInput in;
  in.position = state.position;
  in.velocity = state.velocity;
  in.yaw = state.yaw;
  in.target_position = trajectory_.position(now);
  in.target_velocity = trajectory_.velocity(now);
  // Face the actor; with no forecast yet, keep the heading.
  in.actor = forecast_ ? forecast_->position(now)
                       : Vec3(state.position + Vec3(std::cos(state.yaw), std::sin(state.yaw), 0.0));
  const TrackerCommand command = tracker_.step(in, dt);
  out.piloting = PilotingCommand{command.roll, command.pitch, command.yaw, command.gaz};
  out.gimbal_tilt_deg = command.gimbal_tilt_deg;
  return out;
}

}  // namespace cinemesh
