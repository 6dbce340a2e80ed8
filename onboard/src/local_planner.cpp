#include "cinemesh/onboard/local_planner.hpp"

#include <cmath>
#include <stdexcept>

namespace cinemesh {

double margin_cost(double d, double eps, double& slope) {
  if (d < 0.0) {
    slope = -1.0;
    return -d + eps / 2.0;
  }
  if (d <= eps) {
    slope = (d - eps) / eps;
    return (d - eps) * (d - eps) / (2.0 * eps);
  }
  slope = 0.0;
  return 0.0;
}

LocalPlanner::LocalPlanner(LocalPlannerConfig config, const SignedDistanceField& field)
    : config_(config),
      tan_h_(std::tan(config.fov_horizontal / 2.0 + config.view_margin)),
      tan_v_(std::tan(config.fov_vertical / 2.0 + config.view_margin)),
      field_(field) {
  const int n = config_.free_waypoints;
  if (n < 2 || !(config_.dt > 0.0) || !(config_.eta > 0.0) || config_.segment_samples < 1) {
    throw std::invalid_argument("local planner needs >= 2 free waypoints, dt > 0, eta > 0 and segment samples");
  }
  // A = alpha_1 K1^T K1 + alpha_2 K2^T K2 over the free waypoints (the first one fixed).
  Eigen::MatrixXd k1 = Eigen::MatrixXd::Zero(n, n);
  for (int r = 0; r < n; ++r) {
    k1(r, r) = 1.0;
    if (r > 0) k1(r, r - 1) = -1.0;
  }
  Eigen::MatrixXd k2 = Eigen::MatrixXd::Zero(n - 1, n);
  for (int r = 0; r < n - 1; ++r) {  // second difference centred on waypoint r + 1
    if (r > 0) k2(r, r - 1) = 1.0;
    k2(r, r) = -2.0;
    k2(r, r + 1) = 1.0;
  }
  const Eigen::MatrixXd metric = config_.smooth_velocity * k1.transpose() * k1 +
                                 config_.smooth_acceleration * k2.transpose() * k2 +
                                 config_.shot * Eigen::MatrixXd::Identity(n, n);
  metric_.compute(metric);
  if (metric_.info() != Eigen::Success) throw std::invalid_argument("local planner metric is not positive definite");
}

LocalCosts LocalPlanner::evaluate(const LocalPlanInput& input, const std::vector<Vec3>& w,
                                  Eigen::MatrixX3d* gradient) const {
  const int n = config_.free_waypoints;
  LocalCosts costs;
  Eigen::MatrixX3d g = Eigen::MatrixX3d::Zero(n, 3);
  const auto add = [&](int waypoint, const Vec3& value) {
    if (waypoint >= 1) g.row(waypoint - 1) += value.transpose();
  };
  // Smoothness: first and second differences, the first waypoint fixed.
  for (int i = 1; i <= n; ++i) {
    const Vec3 d = w[i] - w[i - 1];
    costs.smoothness += 0.5 * config_.smooth_velocity * d.squaredNorm();
    add(i, config_.smooth_velocity * d);
    add(i - 1, -config_.smooth_velocity * d);
  }
  for (int i = 1; i < n; ++i) {
    const Vec3 d2 = w[i + 1] - 2.0 * w[i] + w[i - 1];
    costs.smoothness += 0.5 * config_.smooth_acceleration * d2.squaredNorm();
    add(i + 1, config_.smooth_acceleration * d2);
    add(i, -2.0 * config_.smooth_acceleration * d2);
    add(i - 1, config_.smooth_acceleration * d2);
  }
  const double floor2 = config_.min_speed_weight * config_.min_speed_weight;
  const int m = config_.segment_samples;
  for (int i = 1; i <= n; ++i) {
    // Obstacle cost integrated along the step into waypoint i (so that a fast step
    // cannot hop over a thin wall), weighted by the step's length.
    const Vec3 step = w[i] - w[i - 1];
    const double length = std::sqrt(step.squaredNorm() + floor2);
    const int samples = config_.obstacle_samples;
    for (int k = 0; k < samples; ++k) {
      const double s = (k + 1.0) / samples;  // the last sample is waypoint i itself
      Vec3 sdf_gradient;
      double slope = 0.0;
      const double c = margin_cost(field_.value(w[i - 1] + s * step, sdf_gradient) - config_.obstacle_clearance,
                                   config_.obstacle_margin, slope);
      if (c == 0.0) continue;
      const double weight = config_.obstacle / samples;
      costs.obstacle += weight * c * length;
      add(i, weight * (slope * s * length * sdf_gradient + c * step / length));
      add(i - 1, weight * (slope * (1.0 - s) * length * sdf_gradient - c * step / length));
    }

    // Occlusion: the same cost integrated along the camera-actor segment.
    const Vec3 to_actor = input.actor[i] - w[i];
    const double span = to_actor.norm();
    if (span > 1e-6) {
      for (int k = 0; k < m; ++k) {
        const double t = (k + 0.5) / m;
        const Vec3 q = w[i] + t * to_actor;
        Vec3 q_gradient;
        double q_slope = 0.0;
        const double q_cost = margin_cost(field_.value(q, q_gradient), config_.occlusion_margin, q_slope);
        costs.occlusion += config_.occlusion * q_cost * span / m;
        add(i, config_.occlusion / m * (q_slope * (1.0 - t) * span * q_gradient - q_cost * to_actor / span));
      }
    }

    // Shot: towards the master's waypoint.
    const Vec3 off = w[i] - input.shot[i];
    costs.shot += 0.5 * config_.shot * off.squaredNorm();
    add(i, config_.shot * off);

    // Keeping clear of the other drones' expected trajectories and of the actor's
    // forecast, sampled along the step like the obstacle cost: two drones that swap
    // heights within one step are apart at both of its ends.
    const auto keep_away = [&](const std::vector<Vec3>& from, double clearance, double margin) {
      for (int k = 0; k < samples; ++k) {
        const double s = (k + 1.0) / samples;
        const Vec3 away = (w[i - 1] + s * step) - (from[i - 1] + s * (from[i] - from[i - 1]));
        const double distance = away.norm();
        if (distance < 1e-9) continue;
        double k_slope = 0.0;
        const double k_cost = margin_cost(distance - clearance, margin, k_slope);
        if (k_cost == 0.0) continue;
        const double weight = config_.separation / samples;
        costs.separation += weight * k_cost;
        const Vec3 push = weight * k_slope * away / distance;
        add(i, s * push);
        add(i - 1, (1.0 - s) * push);
      }
    };
    for (const auto& other : input.others) keep_away(other, config_.separation_distance, config_.separation_margin);
    keep_away(input.actor, config_.actor_clearance, config_.separation_margin);

    // Out of the other cameras' images: each looks at the actor with a level horizon.
    // e = (x / tan_h)^2 + (y / tan_v)^2 over our image coordinates (x, y) in its view
    // is below 1 inside the image; the cost (1 - e)^2 pushes us out through the
    // nearest edge.
    for (const auto& other : input.others) {
      if (!input.avoid_shots) break;
      const CameraAxes<Vec3> axes = camera_axes(other[i], input.actor[i]);
      if (!axes.level) continue;
      const Vec3 v = w[i] - other[i];
      const double along = axes.forward.dot(v);
      if (along < 0.1) continue;  // behind it (or at it: separation handles that)
      const double x = axes.right.dot(v) / along;
      const double y = axes.up.dot(v) / along;
      const double e = x * x / (tan_h_ * tan_h_) + y * y / (tan_v_ * tan_v_);
      if (e >= 1.0) continue;
      costs.out_of_shot += config_.out_of_shot * (1.0 - e) * (1.0 - e);
      const Vec3 de = (2.0 * x / (tan_h_ * tan_h_)) * (axes.right - x * axes.forward) / along +
                      (2.0 * y / (tan_v_ * tan_v_)) * (axes.up - y * axes.forward) / along;
      add(i, -2.0 * config_.out_of_shot * (1.0 - e) * de);
    }
  }
  if (gradient != nullptr) *gradient = g;
  return costs;
}

LocalPlan LocalPlanner::descend(const LocalPlanInput& input, bool covariant, double step, double stop_below) const {
  const int n = config_.free_waypoints;
  const auto size = static_cast<std::size_t>(n) + 1;
  if (input.shot.size() != size || input.actor.size() != size) {
    throw std::invalid_argument("local planner needs " + std::to_string(size) + " shot and actor waypoints");
  }
  for (const auto& other : input.others) {
    if (other.size() != size) throw std::invalid_argument("every other drone needs " + std::to_string(size) + " waypoints");
  }
  LocalPlan plan;
  plan.waypoints = input.shot;
  plan.waypoints[0] = input.start;
  Eigen::MatrixX3d gradient;
  plan.start_costs = evaluate(input, plan.waypoints, &gradient);
  double cost = plan.start_costs.total();
  std::vector<Vec3> trial(size);
  double scale = 1.0;  // step scale, halved on a failed step and regrown on success
  for (plan.iterations = 0; plan.iterations < config_.max_iterations && cost > stop_below; ++plan.iterations) {
    const Eigen::MatrixX3d move = covariant ? Eigen::MatrixX3d(metric_.solve(gradient) / config_.eta)
                                            : Eigen::MatrixX3d(step * gradient);
    bool improved = false;
    double trial_cost = cost;
    Eigen::MatrixX3d trial_gradient;
    for (int halving = 0; halving < 30 && !improved; ++halving) {
      trial[0] = plan.waypoints[0];
      for (int i = 1; i <= n; ++i) trial[i] = plan.waypoints[i] - scale * move.row(i - 1).transpose();
      trial_cost = evaluate(input, trial, &trial_gradient).total();
      improved = trial_cost < cost;
      if (!improved) scale *= 0.5;
    }
    if (!improved) {  // no descent direction left at this resolution: a local minimum
      plan.converged = true;
      break;
    }
    scale = std::min(1.0, 2.0 * scale);
    const double gain = (cost - trial_cost) / std::max(1e-12, std::abs(cost));
    plan.waypoints = trial;
    gradient = trial_gradient;
    cost = trial_cost;
    if (gain < config_.tolerance) {
      plan.converged = true;
      ++plan.iterations;
      break;
    }
  }
  plan.costs = evaluate(input, plan.waypoints, nullptr);
  return plan;
}

LocalPlan LocalPlanner::plan(const LocalPlanInput& input, double stop_below) const {
  return descend(input, true, 0.0, stop_below);
}

LocalPlan LocalPlanner::plan_plain(const LocalPlanInput& input, double step, double stop_below) const {
  return descend(input, false, step, stop_below);
}

}  // namespace cinemesh
