#include "cinemesh/onboard/flight_controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <queue>
#include <utility>
#include <vector>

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

namespace {

/// The way out from under (or from over) the trees: the shortest path at the height of
/// @p from, over a horizontal grid of the field's voxels, to the nearest spot whose column
/// from @p low to @p high is clear, never closer to an obstacle than @p from is (or than
/// 0.7 m), then pulled straight where the way is clear. Empty when @p from's own column
/// is clear or no such spot lies within reach.
std::vector<Vec3> way_out(const Vec3& from, double low, double high, const SignedDistanceField& field) {
  const auto column_clear = [&](const Vec3& at) {
    for (double z = low; z <= high; z += 0.5) {
      if (!(field.value(Vec3(at.x(), at.y(), z)) > 1.0)) return false;
    }
    return true;
  };
  if (column_clear(from)) return {};
  const double clearance = std::clamp(field.value(from) - 0.05, 0.1, 0.7);
  const auto segment_clear = [&](const Vec3& a, const Vec3& b) {
    const int samples = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.125)));
    for (int k = 1; k <= samples; ++k) {
      if (!(field.value(a + (b - a) * (static_cast<double>(k) / samples)) > clearance)) return false;
    }
    return true;
  };
  const VoxelGrid<float>& grid = field.grid();
  const double step = grid.resolution();
  const int nx = grid.dims()[0], ny = grid.dims()[1];
  const auto centre = [&](int i, int j) {
    return Vec3(grid.origin().x() + (i + 0.5) * step, grid.origin().y() + (j + 0.5) * step, from.z());
  };
  const int i0 = std::clamp(static_cast<int>(std::floor((from.x() - grid.origin().x()) / step)), 0, nx - 1);
  const int j0 = std::clamp(static_cast<int>(std::floor((from.y() - grid.origin().y()) / step)), 0, ny - 1);
  const auto cell = [&](int i, int j) { return static_cast<std::size_t>(j) * nx + i; };
  std::vector<double> cost(static_cast<std::size_t>(nx) * ny, std::numeric_limits<double>::infinity());
  std::vector<std::size_t> parent(cost.size(), std::numeric_limits<std::size_t>::max());
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  cost[cell(i0, j0)] = 0.0;
  open.emplace(0.0, cell(i0, j0));
  std::optional<std::size_t> goal;
  while (!open.empty() && !goal) {
    const auto [c, index] = open.top();
    open.pop();
    if (c > cost[index] || c > 40.0) continue;
    const int i = static_cast<int>(index % nx), j = static_cast<int>(index / nx);
    if (index != cell(i0, j0) && column_clear(centre(i, j))) {
      goal = index;
      break;
    }
    for (int di = -1; di <= 1; ++di) {
      for (int dj = -1; dj <= 1; ++dj) {
        const int ni = i + di, nj = j + dj;
        if ((di == 0 && dj == 0) || ni < 0 || nj < 0 || ni >= nx || nj >= ny) continue;
        const double next = c + step * std::hypot(di, dj);
        const std::size_t n = cell(ni, nj);
        if (next >= cost[n] || !(field.value(centre(ni, nj)) > clearance)) continue;
        cost[n] = next;
        parent[n] = index;
        open.emplace(next, n);
      }
    }
  }
  if (!goal) return {};
  std::vector<Vec3> cells;
  for (std::size_t index = *goal; index != cell(i0, j0); index = parent[index]) {
    cells.push_back(centre(static_cast<int>(index % nx), static_cast<int>(index / nx)));
  }
  std::reverse(cells.begin(), cells.end());
  // Pull the staircase of cells straight: from each corner, the farthest cell in view.
  std::vector<Vec3> corners;
  Vec3 at = from;
  for (std::size_t k = 0; k < cells.size();) {
    std::size_t farthest = k;
    for (std::size_t m = cells.size(); m-- > k + 1;) {
      if (segment_clear(at, cells[m])) {
        farthest = m;
        break;
      }
    }
    at = cells[farthest];
    corners.push_back(at);
    k = farthest + 1;
  }
  return corners;
}

}  // namespace

std::vector<Vec3> return_to_launch_path(const Vec3& from, const Vec3& launch, double height,
                                        const SignedDistanceField& field) {
  std::vector<Vec3> path{from};
  const auto go = [&](const Vec3& to, double speed) {
    const Vec3 start = path.back();
    const int steps = std::max(1, static_cast<int>(std::ceil((to - start).norm() / (speed * 0.5))));
    for (int k = 1; k <= steps; ++k) path.emplace_back(start + (to - start) * (static_cast<double>(k) / steps));
  };
  // Get out from under the trees first, at this height, then climb where the sky is open.
  for (const Vec3& corner : way_out(from, from.z(), height, field)) go(corner, 1.0);
  const double cruise = std::max(from.z(), height);
  go(Vec3(path.back().x(), path.back().y(), cruise), 1.0);
  go(Vec3(launch.x(), launch.y(), cruise), 2.0);
  go(launch, 1.0);
  return path;
}

std::vector<Vec3> landing_path(const Vec3& from, const SignedDistanceField& field) {
  std::vector<Vec3> path{from};
  for (const Vec3& corner : way_out(from, 0.5, from.z(), field)) {
    const Vec3 start = path.back();
    const int steps = std::max(1, static_cast<int>(std::ceil((corner - start).norm() / 0.5)));  // 1 m/s
    for (int k = 1; k <= steps; ++k) path.emplace_back(start + (corner - start) * (static_cast<double>(k) / steps));
  }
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
    : config_(std::move(config)), planner_(config_.local, field), tracker_(config_.tracker) {}

void FlightController::set_shot(Trajectory shot) { shot_ = config_.geofence ? shot.clamped(*config_.geofence) : std::move(shot); }
void FlightController::set_actor_forecast(Trajectory forecast) {
  forecast_ = std::move(forecast);
  fresh_forecast_ = true;
}
void FlightController::set_others(std::vector<Trajectory> others) { others_ = std::move(others); }

void FlightController::reset() {
  trajectory_ = Trajectory();
  last_replan_.reset();
  tracker_.reset();
}

void FlightController::replan(double now, const DroneEstimate& state) {
  const LocalPlannerConfig& local = config_.local;
  const auto count = static_cast<std::size_t>(local.free_waypoints) + 1;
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
  const bool due = !last_replan_ || now - *last_replan_ >= config_.replan_period - 1e-9 ||
                   (fresh_forecast_ && now - *last_replan_ >= config_.fresh_forecast_gap - 1e-9);
  if (shot_ && forecast_ && due) {
    replan(now, state);
    fresh_forecast_ = false;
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
