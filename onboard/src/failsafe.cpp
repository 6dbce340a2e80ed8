#include "cinemesh/onboard/failsafe.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace cinemesh {
namespace {

/// Seconds with one decimal, for the reasons.
std::string seconds(double value) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << value << " s";
  return out.str();
}

}  // namespace

const char* to_string(FailsafeMode mode) {
  switch (mode) {
    case FailsafeMode::Nominal: return "nominal";
    case FailsafeMode::LastShot: return "last-shot";
    case FailsafeMode::Hold: return "hold";
    case FailsafeMode::Land: return "land";
    case FailsafeMode::LinkLost: return "link-lost";
  }
  return "?";
}

FailsafeMode Failsafe::update(const FailsafeInputs& in) {
  if (mode_ == FailsafeMode::Land) return mode_;  // landing is not taken back
  const double silent = in.now - in.last_telemetry;
  const double plan_age = in.now - in.last_plan;
  FailsafeMode next = FailsafeMode::Nominal;
  std::string reason = "plans are fresh again";
  if (silent > config_.telemetry_loss_s) {
    next = FailsafeMode::LinkLost;
    reason = "no telemetry for " + seconds(silent) + " (limit " + seconds(config_.telemetry_loss_s) + ")";
  } else if (plan_age > config_.land_after_s) {
    next = FailsafeMode::Land;
    reason = "no plan for " + seconds(plan_age) + " (limit " + seconds(config_.land_after_s) + "): landing";
  } else if (plan_age > config_.plan_loss_s && in.now < in.shot_end) {
    next = FailsafeMode::LastShot;
    reason = "no plan for " + seconds(plan_age) + ": flying the last shot, " + seconds(in.shot_end - in.now) + " of it left";
  } else if (plan_age > config_.plan_loss_s) {
    next = FailsafeMode::Hold;
    reason = "no plan for " + seconds(plan_age) + " and the last shot is over: holding, facing the actor";
  } else if (mode_ == FailsafeMode::LinkLost) {
    reason = "telemetry is back";
  }
  if (next != mode_) {
    mode_ = next;
    transitions_.push_back({in.now, next, std::move(reason)});
  }
  return mode_;
}

namespace {

std::int8_t percent(double value, int limit) {
  return static_cast<std::int8_t>(std::lround(std::clamp(value, -static_cast<double>(limit), static_cast<double>(limit))));
}

}  // namespace

CommandLimits command_limits_for(const WorldSpec& world) {
  CommandLimits limits;
  limits.geofence = world.bounds;
  limits.geofence.min.z() = world.bounds.min.z() + 0.5;
  limits.geofence.max.z() = std::min(world.bounds.max.z(), world.ceiling) - 0.5;
  return limits;
}

AlignedBox flight_box(const CommandLimits& limits) {
  AlignedBox box = limits.geofence;
  const Vec3 margin = Vec3::Constant(limits.fence_margin);
  box.min += margin;
  box.max -= margin;
  box.max = box.max.cwiseMax(box.min);  // a world narrower than two margins: its middle
  box.min.z() = limits.geofence.min.z();  // the floor: landings go through it
  return box;
}

PilotingCommand guard_command(const PilotingCommand& wanted, const DroneEstimate& state, const CommandLimits& limits,
                              GuardCounts& counts) {
  if (!state.position.allFinite() || !state.velocity.allFinite() || !std::isfinite(state.yaw)) {
    ++counts["estimate not finite: hover"];
    return {};
  }
  // Roll and pitch as a horizontal push in the world: pitch forward, roll right.
  const Vec3 forward(std::cos(state.yaw), std::sin(state.yaw), 0.0);
  const Vec3 right(std::sin(state.yaw), -std::cos(state.yaw), 0.0);
  Vec3 push = static_cast<double>(wanted.pitch) * forward + static_cast<double>(wanted.roll) * right;
  double gaz = wanted.gaz;
  const AlignedBox& fence = limits.geofence;
  for (int axis = 0; axis < 2; ++axis) {
    if ((state.position[axis] > fence.max[axis] - limits.fence_margin && push[axis] > 0.0) ||
        (state.position[axis] < fence.min[axis] + limits.fence_margin && push[axis] < 0.0)) {
      push[axis] = 0.0;
      ++counts["towards the geofence"];
    }
  }
  if (state.position.z() < fence.min.z() && gaz < 0.0) {
    gaz = 0.0;
    ++counts["below the floor"];
  }
  if (state.position.z() > fence.max.z() && gaz > 0.0) {
    gaz = 0.0;
    ++counts["above the ceiling"];
  }
  const Vec3 horizontal_velocity(state.velocity.x(), state.velocity.y(), 0.0);
  const double speed = horizontal_velocity.norm();
  if (speed > limits.max_speed) {
    const Vec3 along = horizontal_velocity / speed;
    const double faster = push.dot(along);
    if (faster > 0.0) {
      push -= faster * along;
      ++counts["over the speed limit"];
    }
  }
  PilotingCommand out = wanted;
  out.pitch = percent(push.dot(forward), limits.max_tilt_percent);
  out.roll = percent(push.dot(right), limits.max_tilt_percent);
  out.gaz = percent(gaz, 100);
  if (std::abs(wanted.pitch) > limits.max_tilt_percent || std::abs(wanted.roll) > limits.max_tilt_percent) {
    ++counts["tilt clamped"];
  }
  return out;
}

}  // namespace cinemesh
