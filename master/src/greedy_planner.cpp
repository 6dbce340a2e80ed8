#include "cinemesh/master/greedy_planner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cinemesh {

Plan make_plan(const SphericalLattice& lattice, const PlanningInput& input,
               const std::vector<std::vector<int>>& paths, const CostBreakdown& costs) {
  Plan plan;
  plan.costs = costs;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    DronePlan drone;
    drone.id = static_cast<int>(i);
    drone.cells = paths[i];
    // Step 0 is where the drone is, not its nearest cell: two drones close together can
    // share a cell, and a shot that started from it would fly them through each other.
    drone.positions.push_back(input.drones[i]);
    for (std::size_t step = 1; step < paths[i].size(); ++step) {
      drone.positions.push_back(lattice.world_position(paths[i][step], input.actor[step]));
    }
    plan.drones.push_back(std::move(drone));
  }
  return plan;
}

GreedyPlanner::GreedyPlanner(const PlannerConfig& config, const PlanningWorld& world)
    : config_(config),
      world_(world),
      lattice_(config.lattice),
      costs_(lattice_, config_),
      dp_(lattice_.shape(), config.lattice.neighbour_radius, config.lattice.steps),
      step_costs_(static_cast<std::size_t>(config.lattice.steps) * lattice_.size()) {}

double orbit_cost(const SphericalLattice& lattice, int start_theta, int i_theta, int step, double rate) {
  const double target = lattice.theta(start_theta) + rate * step * lattice.config().step_dt;
  return 0.5 * (1.0 - std::cos(lattice.theta(i_theta) - target));
}

void GreedyPlanner::fill_orbit(std::size_t self, int start) {
  if (orbit_.size() <= self) orbit_.resize(self + 1);
  std::vector<float>& cost = orbit_[self];
  cost.clear();
  if (config_.orbit_weight <= 0.0) return;
  const int start_theta = lattice_.cell(start).theta;
  const auto n_theta = static_cast<std::size_t>(lattice_.n_theta());
  cost.resize(static_cast<std::size_t>(lattice_.steps()) * n_theta);
  for (int step = 1; step <= lattice_.steps(); ++step) {
    for (std::size_t t = 0; t < n_theta; ++t) {
      cost[static_cast<std::size_t>(step - 1) * n_theta + t] = static_cast<float>(
          config_.orbit_weight * orbit_cost(lattice_, start_theta, static_cast<int>(t), step, config_.orbit_rate));
    }
  }
}

double GreedyPlanner::orbit_at(std::size_t self, int step, int cell) const {
  if (orbit_[self].empty()) return 0.0;
  const auto n_theta = static_cast<std::size_t>(lattice_.n_theta());
  return orbit_[self][static_cast<std::size_t>(step - 1) * n_theta + static_cast<std::size_t>(cell) % n_theta];
}

std::vector<int> GreedyPlanner::plan_one(int start, const std::vector<std::vector<int>>& paths, std::size_t self) {
  const std::size_t n = static_cast<std::size_t>(lattice_.size());
  const GridShape shape = lattice_.shape();
  // Cost maps only where this drone can be at each step: that is all the DP reads.
  dp_.solve(static_cast<std::size_t>(start), [&](int step) {
    float* cost = &step_costs_[(step - 1) * n];
    const float* unary = costs_.unary(step);
    const std::vector<float>& orbit = orbit_[self];
    const auto n_theta = static_cast<std::size_t>(lattice_.n_theta());
    for_each_run(shape, dp_.region(step), [&](std::size_t begin, std::size_t end) {
      std::copy(unary + begin, unary + end, cost + begin);
      if (!orbit.empty()) {
        // Cells are numbered yaw fastest: the yaw index walks round with the cell index.
        const float* by_yaw = &orbit[static_cast<std::size_t>(step - 1) * n_theta];
        for (std::size_t s = begin, t = begin % n_theta; s < end; ++s, t = t + 1 == n_theta ? 0 : t + 1) cost[s] += by_yaw[t];
      }
      for (std::size_t j = 0; j < paths.size(); ++j) {
        if (j != self) costs_.add_pair_costs(paths[j][step], step, cost, begin, end);
      }
    });
    return cost;
  });
  const std::vector<std::size_t> path = dp_.path();
  return {path.begin(), path.end()};
}

double GreedyPlanner::marginal_cost(const std::vector<std::vector<int>>& paths, std::size_t self) const {
  double cost = 0.0;
  for (int step = 1; step <= lattice_.steps(); ++step) {
    const int s = paths[self][step];
    cost += costs_.unary(step)[s];
    cost += orbit_at(self, step, s);
    for (std::size_t j = 0; j < paths.size(); ++j) {
      if (j != self) cost += costs_.pair(s, paths[j][step], step);
    }
  }
  return cost;
}

Plan GreedyPlanner::plan(const PlanningInput& asked) {
  const PlanningInput input = in_lattice_frame(asked, config_.lattice.follow_heading);
  if (input.drones.empty()) throw std::invalid_argument("nothing to plan: no drones");
  std::vector<int> starts;
  for (const Vec3& p : input.drones) starts.push_back(lattice_.nearest_cell(p, input.actor.front()));
  costs_.update(world_, input.actor, starts);
  for (std::size_t i = 0; i < starts.size(); ++i) fill_orbit(i, starts[i]);

  // Algorithm 1: each drone sees only those planned before it.
  std::vector<std::vector<int>> paths;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    paths.push_back(plan_one(starts[i], paths, paths.size()));
  }

  int improving_rounds = 0;
  if (config_.refine && paths.size() > 1) {
    for (int round = 0; round < config_.refine_max_rounds; ++round) {
      bool improved = false;
      for (std::size_t i = 0; i < paths.size(); ++i) {
        std::vector<int> candidate = plan_one(starts[i], paths, i);
        const double before = marginal_cost(paths, i);
        std::swap(paths[i], candidate);
        const double after = marginal_cost(paths, i);
        if (after < before - 1e-4 * std::max(1.0, before)) {
          improved = true;
        } else {
          std::swap(paths[i], candidate);  // keep the old path: no real gain
        }
      }
      if (!improved) break;
      ++improving_rounds;
    }
  }

  CostBreakdown costs = costs_.evaluate(paths);
  for (std::size_t i = 0; i < paths.size(); ++i) {
    for (int step = 1; step <= lattice_.steps(); ++step) costs.orbit += orbit_at(i, step, paths[i][static_cast<std::size_t>(step)]);
  }
  Plan plan = make_plan(lattice_, input, paths, costs);
  plan.refine_rounds = improving_rounds;
  return plan;
}

std::size_t GreedyPlanner::memory_bytes() const {
  return costs_.memory_bytes() + dp_.memory_bytes() + step_costs_.capacity() * sizeof(float) +
         3 * static_cast<std::size_t>(lattice_.size()) * sizeof(float);
}

}  // namespace cinemesh
