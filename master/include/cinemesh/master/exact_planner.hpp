#pragma once
/// @file
/// Exact joint viewpoint planner: backward induction over the product lattice of
/// all drones, so that the greedy planner's optimality gap can be measured.
///
/// The joint state is one cell per drone; a joint step moves every drone to a
/// neighbouring cell at once. The product neighbourhood is again a box, so the
/// separable min filter of LatticeDP applies unchanged to the 3n-axis grid.
/// Memory and time grow as |S|^n: meant for two or three drones.

#include "cinemesh/master/cost_model.hpp"
#include "cinemesh/master/lattice_dp.hpp"
#include "cinemesh/master/plan.hpp"

namespace cinemesh {

/// Optimal joint planner for small teams.
class ExactPlanner {
 public:
  /// Largest product lattice accepted (joint states per step).
  static constexpr std::size_t kMaxJointStates = 40'000'000;

  /// Throws std::invalid_argument when |S|^drones exceeds kMaxJointStates.
  ExactPlanner(const PlannerConfig& config, const PlanningWorld& world, int drones);
  ExactPlanner(const ExactPlanner&) = delete;  // the cost model refers to the lattice member
  ExactPlanner& operator=(const ExactPlanner&) = delete;

  /// The jointly optimal plan; asked.drones must hold exactly the configured number.
  Plan plan(const PlanningInput& asked);

  std::size_t memory_bytes() const;

 private:
  void fill_joint_costs(int step, float* joint) const;

  PlannerConfig config_;
  const PlanningWorld& world_;
  SphericalLattice lattice_;
  CostModel costs_;
  int drones_;
  std::vector<float> pair_table_;  // |S| x |S| weighted pair costs (static geometry)
  LatticeDP dp_;
  std::vector<float> joint_costs_;
};

}  // namespace cinemesh
