#pragma once
/// @file
/// The centralized greedy viewpoint planner (paper, Sec. IV-A and Algorithm 1).
///
/// Drones are planned one after another. For drone i the cost map of every step is
/// the unary map plus the pair costs against the cells drones 1..i-1 already hold;
/// backward induction gives the cost-to-go and the optimal path from the drone's
/// current cell. Optionally (not in the paper) the plan is then refined: each drone
/// is re-planned against all the others until no drone's path improves. Also beyond
/// the paper, with PlannerConfig::variety_weight each drone's cells cost more the nearer
/// they are (in direction and distance from her) to the cells it started its recent plans
/// from (PlanningInput::recent_cells), so that every camera's shot changes over time.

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
  /// Fills variety_[self] from @p recent (empty: no variety cost).
  void fill_variety(std::size_t self, const std::vector<int>& recent);

  PlannerConfig config_;
  const PlanningWorld& world_;
  SphericalLattice lattice_;
  CostModel costs_;
  LatticeDP dp_;
  std::vector<float> step_costs_;  // steps x cells, this drone's cost maps
  std::vector<std::vector<float>> variety_;  // per drone: per cell, weighted (empty: none)
};

/// The variety term's unweighted cost of lattice @p cell for a drone that started recent
/// plans from @p recent: the mean closeness, 1 at the same direction and distance from
/// her, falling with the angle between the directions (0.5 rad) and the distances' difference (1.5 m).
double variety_cost(const SphericalLattice& lattice, int cell, const std::vector<int>& recent);

/// Turns per-drone cell paths into a Plan with world positions and @p costs.
Plan make_plan(const SphericalLattice& lattice, const PlanningInput& input,
               const std::vector<std::vector<int>>& paths, const CostBreakdown& costs);

}  // namespace cinemesh
