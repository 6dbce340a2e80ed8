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

double variety_cost(const SphericalLattice& lattice, int cell, const std::vector<int>& recent) {
  if (recent.empty()) return 0.0;
  constexpr double kAngle = 0.5, kDistance = 1.5;  // [rad], [m]
  const Vec3 here = lattice.offset(cell);
  const double here_rho = here.norm();
  double sum = 0.0;
  for (const int was : recent) {
    const Vec3 there = lattice.offset(was);
    const double there_rho = there.norm();
    const double cosine = here_rho > 1e-9 && there_rho > 1e-9 ? here.dot(there) / (here_rho * there_rho) : 1.0;
    const double angle = std::acos(std::clamp(cosine, -1.0, 1.0));
    sum += std::exp(-0.5 * (angle * angle / (kAngle * kAngle) +
                            (here_rho - there_rho) * (here_rho - there_rho) / (kDistance * kDistance)));
  }
  return sum / static_cast<double>(recent.size());
}

void GreedyPlanner::fill_variety(std::size_t self, const std::vector<int>& recent) {
  if (variety_.size() <= self) variety_.resize(self + 1);
  std::vector<float>& cost = variety_[self];
  cost.clear();
  if (config_.variety_weight <= 0.0 || recent.empty()) return;
  cost.resize(static_cast<std::size_t>(lattice_.size()));
  for (int s = 0; s < lattice_.size(); ++s) {
    cost[static_cast<std::size_t>(s)] = static_cast<float>(config_.variety_weight * variety_cost(lattice_, s, recent));
  }
}

std::vector<int> GreedyPlanner::plan_one(int start, const std::vector<std::vector<int>>& paths, std::size_t self) {
  const std::size_t n = static_cast<std::size_t>(lattice_.size());
  const GridShape shape = lattice_.shape();
  // Cost maps only where this drone can be at each step: that is all the DP reads.
  dp_.solve(static_cast<std::size_t>(start), [&](int step) {
    float* cost = &step_costs_[(step - 1) * n];
    const float* unary = costs_.unary(step);
    const std::vector<float>& variety = variety_[self];
    for_each_run(shape, dp_.region(step), [&](std::size_t begin, std::size_t end) {
      std::copy(unary + begin, unary + end, cost + begin);
      if (!variety.empty()) {
        for (std::size_t s = begin; s < end; ++s) cost[s] += variety[s];
      }
      for (std::size_t j = 0; j < paths.size(); ++j) {
        if (j != self) costs_.add_pair_costs(paths[j][step], cost, begin, end);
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
    if (!variety_[self].empty()) cost += variety_[self][static_cast<std::size_t>(s)];
    for (std::size_t j = 0; j < paths.size(); ++j) {
      if (j != self) cost += costs_.pair(s, paths[j][step]);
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
  for (std::size_t i = 0; i < starts.size(); ++i) {
    fill_variety(i, i < input.recent_cells.size() ? input.recent_cells[i] : std::vector<int>{});
  }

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
    for (int step = 1; step <= lattice_.steps() && !variety_[i].empty(); ++step) {
      costs.variety += variety_[i][static_cast<std::size_t>(paths[i][static_cast<std::size_t>(step)])];
    }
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
