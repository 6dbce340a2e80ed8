#pragma once
/// @file
/// A paper-faithful implementation of the greedy planner, kept only as the
/// benchmark baseline and as an independent check of the fast planner.
///
/// As the paper describes it: pairwise diversity, collision and visibility are
/// precomputed into |S| x |S| lookup tables (memory grows with the square of the
/// lattice); obstacle cost sums the occupancy within r_max of every cell and
/// occlusion marches the occupancy along every cell's camera-actor segment, per
/// cell; the backward induction visits each cell's explicit neighbour list.
/// Its plans are the same as GreedyPlanner's (without refinement).

#include "cinemesh/master/plan.hpp"
#include "cinemesh/master/planning_world.hpp"
#include "cinemesh/master/spherical_lattice.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace cinemesh {

/// The baseline greedy planner with |S| x |S| tables.
class ReferencePlanner {
 public:
  /// Bytes the pair tables of a lattice with @p cells cells take.
  static std::size_t table_bytes(std::size_t cells) { return cells * cells * (2 * sizeof(float) + 1); }

  ReferencePlanner(const PlannerConfig& config, const PlanningWorld& world);

  Plan plan(const PlanningInput& asked);

 private:
  float pair(std::size_t a, std::size_t b) const;
  void build_unary(const std::vector<ActorState>& actor);

  PlannerConfig config_;
  const PlanningWorld& world_;
  SphericalLattice lattice_;
  std::vector<float> diversity_;         // |S| x |S|, unweighted falloff
  std::vector<float> collision_;         // |S| x |S|, unweighted falloff
  std::vector<std::uint8_t> visible_;    // |S| x |S|: V(a -> b)
  std::vector<std::vector<int>> neighbours_;
  std::vector<std::array<int, 3>> ball_; // voxel offsets within r_max
  std::vector<float> prior_;             // per cell, weighted
  // Per step and cell, weighted: the unary terms and their sum.
  std::vector<float> obstacle_, occlusion_, no_fly_, unary_;
};

}  // namespace cinemesh
