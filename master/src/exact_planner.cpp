#include "cinemesh/master/exact_planner.hpp"

#include "cinemesh/master/greedy_planner.hpp"

#include <cstddef>
#include <stdexcept>

namespace cinemesh {
namespace {

std::size_t joint_states(int cells, int drones) {
  std::size_t states = 1;
  for (int i = 0; i < drones; ++i) {
    states *= static_cast<std::size_t>(cells);
    if (states > ExactPlanner::kMaxJointStates) {
      throw std::invalid_argument("exact planner: " + std::to_string(drones) + " drones on " + std::to_string(cells) +
                                  " cells exceed " + std::to_string(ExactPlanner::kMaxJointStates) +
                                  " joint states; use fewer drones or a coarser lattice");
    }
  }
  return states;
}

// Validates the team size first, so a too-large product fails before any allocation.
GridShape product_shape(const SphericalLattice& lattice, int drones) {
  if (drones < 1) throw std::invalid_argument("exact planner needs at least one drone");
  joint_states(lattice.size(), drones);
  const GridShape one = lattice.shape();
  GridShape shape;
  for (int i = 0; i < drones; ++i) {
    shape.dims.insert(shape.dims.end(), one.dims.begin(), one.dims.end());
    shape.wraps.insert(shape.wraps.end(), one.wraps.begin(), one.wraps.end());
  }
  return shape;
}

}  // namespace

ExactPlanner::ExactPlanner(const PlannerConfig& config, const PlanningWorld& world, int drones)
    : config_(config),
      world_(world),
      lattice_(config.lattice),
      costs_(lattice_, config_),
      drones_(drones),
      dp_(product_shape(lattice_, drones), config.lattice.neighbour_radius, config.lattice.steps),
      joint_costs_(joint_states(lattice_.size(), drones)) {
  const int n = lattice_.size();
  if (drones > 1) {
    // The base image, not widened by a forecast's spread: exact plans are for her script.
    pair_table_.resize(static_cast<std::size_t>(n) * n);
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) pair_table_[static_cast<std::size_t>(a) * n + b] = costs_.pair(a, b, 0);
    }
  }
}

void ExactPlanner::fill_joint_costs(int step, float* joint) const {
  // joint[s_0 + S s_1 + S^2 s_2 ...] = sum_i U(s_i) + sum_{i<j} P(s_i, s_j), drone 0 the fastest
  // axis, on the joint cells reachable at this step: the product of each drone's reachable cells.
  const std::size_t n = static_cast<std::size_t>(lattice_.size());
  const float* unary = costs_.unary(step);
  const GridRegion& region = dp_.region(step);
  const GridShape one = lattice_.shape();
  std::vector<std::vector<std::size_t>> cells(drones_);
  for (int i = 0; i < drones_; ++i) {
    const auto first = region.begin() + std::ptrdiff_t{3} * i;
    const GridRegion own(first, first + 3);
    for_each_run(one, own, [&](std::size_t begin, std::size_t end) {
      for (std::size_t s = begin; s < end; ++s) cells[i].push_back(s);
    });
  }
  std::vector<std::size_t> chosen(drones_);
  auto fill = [&](auto&& self, int level, std::size_t offset, std::size_t scale, float partial) -> void {
    if (level < 0) {
      joint[offset] = partial;
      return;
    }
    for (std::size_t s : cells[level]) {
      float added = unary[s];
      for (int k = level + 1; k < drones_; ++k) added += pair_table_[chosen[k] * n + s];
      chosen[level] = s;
      self(self, level - 1, offset + s * (scale / n), scale / n, partial + added);
    }
  };
  std::size_t top_scale = 1;
  for (int i = 0; i < drones_; ++i) top_scale *= n;
  fill(fill, drones_ - 1, 0, top_scale, 0.0F);
}

Plan ExactPlanner::plan(const PlanningInput& asked) {
  const PlanningInput input = in_lattice_frame(asked, config_.lattice.follow_heading);
  if (static_cast<int>(input.drones.size()) != drones_) {
    throw std::invalid_argument("exact planner built for " + std::to_string(drones_) + " drones, asked for " +
                                std::to_string(input.drones.size()));
  }
  const std::size_t n = static_cast<std::size_t>(lattice_.size());
  std::vector<int> starts;
  std::size_t start = 0;
  std::size_t scale = 1;
  for (const Vec3& p : input.drones) {
    starts.push_back(lattice_.nearest_cell(p, input.actor.front()));
    start += static_cast<std::size_t>(starts.back()) * scale;
    scale *= n;
  }
  costs_.update(world_, input.actor, starts);
  dp_.solve(start, [&](int step) {
    fill_joint_costs(step, joint_costs_.data());
    return joint_costs_.data();
  });
  const std::vector<std::size_t> joint_path = dp_.path();
  std::vector<std::vector<int>> paths(drones_);
  for (std::size_t joint : joint_path) {
    for (int i = 0; i < drones_; ++i) {
      paths[i].push_back(static_cast<int>(joint % n));
      joint /= n;
    }
  }
  return make_plan(lattice_, input, paths, costs_.evaluate(paths));
}

std::size_t ExactPlanner::memory_bytes() const {
  return costs_.memory_bytes() + dp_.memory_bytes() + (pair_table_.capacity() + joint_costs_.capacity()) * sizeof(float);
}

}  // namespace cinemesh
