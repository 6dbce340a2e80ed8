#include "cinemesh/master/greedy_planner.hpp"

#include "cinemesh/master/director.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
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
      step_costs_(static_cast<std::size_t>(config.lattice.steps) * lattice_.size()),
      cell_shot_types_(lattice_, config.fov_vertical, config.actor_height) {}

double orbit_cost(const SphericalLattice& lattice, int start_theta, int i_theta, int step, double rate) {
  const double target = lattice.theta(start_theta) + rate * step * lattice.config().step_dt;
  return 0.5 * (1.0 - std::cos(lattice.theta(i_theta) - target));
}

double dolly_cost(const SphericalLattice& lattice, int i_rho, double t, double period, double phase) {
  const LatticeConfig& c = lattice.config();
  const double range = c.rho_max - c.rho_min;
  if (!(range > 0.0)) return 0.0;
  const double target = c.rho_min + 0.5 * range * (1.0 + std::sin(2.0 * std::numbers::pi * (t / period + phase)));
  return std::abs(lattice.rho(i_rho) - target) / range;
}

CellShotTypes::CellShotTypes(const SphericalLattice& lattice, double vertical_fov, double actor_height)
    : sides_(static_cast<std::size_t>(lattice.config().n_theta)) {
  for (int c = 0; c < lattice.size(); ++c) {
    shapes_.push_back(shot_type_of(vertical_fov, lattice.offset(c), Vec3::Zero(), actor_height, std::nullopt));
    thetas_.push_back(lattice.cell(c).theta);
  }
  for (int i = 0; i < lattice.config().n_theta; ++i) yaws_.push_back(lattice.theta(i));
}

void CellShotTypes::fill(double lattice_heading, double her_heading, int* codes) {
  for (std::size_t i = 0; i < sides_.size(); ++i) sides_[i] = shot_angle_from(std::cos(yaws_[i] + lattice_heading - her_heading));
  for (std::size_t c = 0; c < shapes_.size(); ++c) {
    ShotType type = shapes_[c];
    if (type.angle != ShotAngle::High) type.angle = sides_[static_cast<std::size_t>(thetas_[c])];
    codes[c] = type.code();
  }
}

void GreedyPlanner::update_shot_types(const PlanningInput& asked) {
  shot_change_on_ = config_.shot_change_weight > 0.0 && static_cast<int>(asked.drones.size()) >= config_.shot_change_min_drones;
  if (!shot_change_on_) return;
  const auto type_at = [&](const Vec3& camera, const ActorState& her) {
    return shot_type_of(config_.fov_vertical, camera, her.position, config_.actor_height, her.heading).code();
  };
  exposure_.resize(kShotTypeCount, 0.0);
  // A plan comes every 0.2 s; a longer gap (a planner that took over) adds at most a second.
  const double elapsed = exposure_at_ ? std::clamp(asked.t - *exposure_at_, 0.0, 1.0) : 0.0;
  exposure_at_ = asked.t;
  for (double& e : exposure_) e *= std::exp(-elapsed / config_.shot_change_time);
  for (const Vec3& drone : asked.drones) exposure_[static_cast<std::size_t>(type_at(drone, asked.actor.front()))] += elapsed;
  const auto n = static_cast<std::size_t>(lattice_.size());
  cell_types_.resize(static_cast<std::size_t>(lattice_.steps()) * n);
  for (int step = 1; step <= lattice_.steps(); ++step) {
    const auto at = static_cast<std::size_t>(step);
    cell_shot_types_.fill(input_.actor[at].heading, asked.actor[at].heading, &cell_types_[(at - 1) * n]);
  }
}

GreedyPlanner::MotionCost GreedyPlanner::motion_cost(std::size_t self, int start_theta, int step, int cell, double t) const {
  const LatticeCell c = lattice_.cell(cell);
  MotionCost cost;
  if (config_.orbit_weight > 0.0) cost.orbit = config_.orbit_weight * orbit_cost(lattice_, start_theta, c.theta, step, config_.orbit_rate);
  if (config_.dolly_weight > 0.0) {
    cost.dolly = config_.dolly_weight * dolly_cost(lattice_, c.rho, t + step * lattice_.config().step_dt, config_.dolly_period,
                                                    static_cast<double>(self) / static_cast<double>(own_.size()));
  }
  if (shot_change_on_) {
    const auto n = static_cast<std::size_t>(lattice_.size());
    const auto type = static_cast<std::size_t>(cell_types_[static_cast<std::size_t>(step - 1) * n + static_cast<std::size_t>(cell)]);
    cost.shot_change = config_.shot_change_weight * std::min(1.0, exposure_[type] / config_.shot_change_time);
  }
  return cost;
}

void GreedyPlanner::fill_own_costs(const std::vector<int>& starts, double t) {
  own_.resize(starts.size());
  const bool moving = config_.orbit_weight > 0.0 || config_.dolly_weight > 0.0 || shot_change_on_;
  const auto n = static_cast<std::size_t>(lattice_.size());
  for (std::size_t self = 0; self < starts.size(); ++self) {
    std::vector<float>& cost = own_[self];
    cost.clear();
    if (!moving) continue;
    const int start_theta = lattice_.cell(starts[self]).theta;
    cost.resize(static_cast<std::size_t>(lattice_.steps()) * n);
    for (int step = 1; step <= lattice_.steps(); ++step) {
      for (std::size_t s = 0; s < n; ++s) {
        cost[static_cast<std::size_t>(step - 1) * n + s] =
            static_cast<float>(motion_cost(self, start_theta, step, static_cast<int>(s), t).sum());
      }
    }
  }
}

double GreedyPlanner::own_cost_at(std::size_t self, int step, int cell) const {
  if (own_[self].empty()) return 0.0;
  return own_[self][static_cast<std::size_t>(step - 1) * static_cast<std::size_t>(lattice_.size()) + static_cast<std::size_t>(cell)];
}

std::vector<int> GreedyPlanner::plan_one(int start, const std::vector<std::vector<int>>& paths, std::size_t self) {
  const std::size_t n = static_cast<std::size_t>(lattice_.size());
  const GridShape shape = lattice_.shape();
  for (int detour = 0;; ++detour) {
    // Cost maps only where this drone can be at each step: that is all the DP reads.
    dp_.solve(static_cast<std::size_t>(start), [&](int step) {
      float* cost = &step_costs_[(step - 1) * n];
      const float* unary = costs_.unary(step);
      const std::vector<float>& own = own_[self];
      for_each_run(shape, dp_.region(step), [&](std::size_t begin, std::size_t end) {
        std::copy(unary + begin, unary + end, cost + begin);
        if (!own.empty()) {
          const float* by_cell = &own[static_cast<std::size_t>(step - 1) * n];
          for (std::size_t s = begin; s < end; ++s) cost[s] += by_cell[s];
        }
        for (std::size_t j = 0; j < paths.size(); ++j) {
          if (j != self) costs_.add_pair_costs(paths[j][step], step, cost, begin, end);
        }
      });
      return cost;
    });
    const std::vector<std::size_t> found = dp_.path();
    std::vector<int> path(found.begin(), found.end());
    const int blocked = config_.check_moves ? first_blocked_move(path, self) : 0;
    if (blocked == 0 || detour == kMaxDetours) return path;
    // Each cell lies outside the walls, but the straight move into this one crosses a
    // wall (a drone beside her as she walks through a gap): the DP sees cells, not
    // moves, so the move's cell costs this drone kBlockedMoveCost and the path is found
    // again. Less than a no-fly cell: a drone that cannot go round keeps to free cells.
    std::vector<float>& own = own_[self];
    if (own.empty()) own.assign(static_cast<std::size_t>(lattice_.steps()) * n, 0.0F);
    own[static_cast<std::size_t>(blocked - 1) * n + static_cast<std::size_t>(path[static_cast<std::size_t>(blocked)])] += kBlockedMoveCost;
  }
}

int GreedyPlanner::first_blocked_move(const std::vector<int>& path, std::size_t self) const {
  Vec3 from = input_.drones[self];
  for (int step = 1; step <= lattice_.steps(); ++step) {
    const Vec3 to = lattice_.world_position(path[static_cast<std::size_t>(step)], input_.actor[static_cast<std::size_t>(step)]);
    if (world_.crosses_no_fly(from, to)) return step;
    from = to;
  }
  return 0;
}

double GreedyPlanner::marginal_cost(const std::vector<std::vector<int>>& paths, std::size_t self) const {
  double cost = 0.0;
  for (int step = 1; step <= lattice_.steps(); ++step) {
    const int s = paths[self][step];
    cost += costs_.unary(step)[s];
    cost += own_cost_at(self, step, s);
    for (std::size_t j = 0; j < paths.size(); ++j) {
      if (j != self) cost += costs_.pair(s, paths[j][step], step);
    }
  }
  return cost;
}

Plan GreedyPlanner::plan(const PlanningInput& asked) {
  input_ = in_lattice_frame(asked, config_.lattice.follow_heading);
  const PlanningInput& input = input_;
  if (input.drones.empty()) throw std::invalid_argument("nothing to plan: no drones");
  std::vector<int> starts;
  for (const Vec3& p : input.drones) starts.push_back(lattice_.nearest_cell(p, input.actor.front()));
  costs_.update(world_, input.actor, starts);
  update_shot_types(asked);
  fill_own_costs(starts, input.t);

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
    for (int step = 1; step <= lattice_.steps(); ++step) {
      const MotionCost motion =
          motion_cost(i, lattice_.cell(starts[i]).theta, step, paths[i][static_cast<std::size_t>(step)], input.t);
      costs.orbit += motion.orbit;
      costs.dolly += motion.dolly;
      costs.shot_change += motion.shot_change;
    }
  }
  Plan plan = make_plan(lattice_, input, paths, costs);
  plan.refine_rounds = improving_rounds;
  return plan;
}

std::size_t GreedyPlanner::memory_bytes() const {
  std::size_t motion = 0;
  for (const std::vector<float>& m : own_) motion += m.capacity() * sizeof(float);
  return costs_.memory_bytes() + dp_.memory_bytes() + step_costs_.capacity() * sizeof(float) + motion +
         cell_types_.capacity() * sizeof(int) + exposure_.capacity() * sizeof(double) +
         3 * static_cast<std::size_t>(lattice_.size()) * sizeof(float);
}

}  // namespace cinemesh
