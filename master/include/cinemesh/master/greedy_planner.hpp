#pragma once
/// @file
/// The centralized greedy viewpoint planner (paper, Sec. IV-A and Algorithm 1).
///
/// Drones are planned one after another. For drone i the cost map of every step is
/// the unary map plus the pair costs against the cells drones 1..i-1 already hold;
/// backward induction gives the cost-to-go and the optimal path from the drone's
/// current cell. Optionally (not in the paper) the plan is then refined: each drone
/// is re-planned against all the others until no drone's path improves. Also beyond
/// the paper, with PlannerConfig::orbit_weight each drone's cells cost more the farther
/// their yaw from a circle round her at PlannerConfig::orbit_rate from where the drone is
/// now (the orbit term), so that every camera's shot changes over time.

#include "cinemesh/master/cost_model.hpp"
#include "cinemesh/master/lattice_dp.hpp"
#include "cinemesh/master/plan.hpp"

namespace cinemesh {

/// Greedy sequential planner; one instance is reused for every plan (no allocation per plan).
class GreedyPlanner {
 public:
  GreedyPlanner(const PlannerConfig& config, const PlanningWorld& world);
  GreedyPlanner(const GreedyPlanner&) = delete;  // the cost model refers to the lattice member
  GreedyPlanner& operator=(const GreedyPlanner&) = delete;

  /// Plans all drones of @p asked. With config.refine the greedy plan is refined.
  Plan plan(const PlanningInput& asked);

  const SphericalLattice& lattice() const { return lattice_; }
  const CostModel& cost_model() const { return costs_; }
  /// Bytes of the planner's own buffers (grows linearly with the lattice).
  std::size_t memory_bytes() const;

 private:
  /// Optimal path for one drone from @p start given the other drones' @p paths (skipping @p self).
  std::vector<int> plan_one(int start, const std::vector<std::vector<int>>& paths, std::size_t self);
  /// Cost drone @p self adds to the plan: its unary terms plus its pairs with the others.
  double marginal_cost(const std::vector<std::vector<int>>& paths, std::size_t self) const;
  /// Fills orbit_[self] for a drone starting at lattice cell @p start (empty: no orbit cost).
  void fill_orbit(std::size_t self, int start);
  /// Drone @p self's weighted orbit cost of lattice @p cell at @p step (0 without the term).
  double orbit_at(std::size_t self, int step, int cell) const;

  PlannerConfig config_;
  const PlanningWorld& world_;
  SphericalLattice lattice_;
  CostModel costs_;
  LatticeDP dp_;
  std::vector<float> step_costs_;  // steps x cells, this drone's cost maps
  std::vector<std::vector<float>> orbit_;  // per drone: steps x yaw indices, weighted (empty: none)
};

/// The orbit term's unweighted cost, in [0, 1], of yaw index @p i_theta at @p step for a
/// drone now at yaw index @p start_theta: (1 - cos(yaw - target)) / 2, the target yaw
/// having turned @p rate x step x the step's seconds from the start's.
double orbit_cost(const SphericalLattice& lattice, int start_theta, int i_theta, int step, double rate);

/// Turns per-drone cell paths into a Plan with world positions and @p costs.
Plan make_plan(const SphericalLattice& lattice, const PlanningInput& input,
               const std::vector<std::vector<int>>& paths, const CostBreakdown& costs);

}  // namespace cinemesh
