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
/// now (the orbit term), with PlannerConfig::dolly_weight more the farther their
/// distance from one that sweeps in and out over time (the dolly term), and with
/// PlannerConfig::shot_change_weight more the longer the team's cameras have lately shown
/// their shot type (the shot-change term), so that every camera's shot changes over time. The DP sees cells, not the moves between them: a
/// path whose straight move into a cell crosses a wall (each cell outside it) is found
/// again with that cell costly for the drone, so that no plan flies a drone through a wall.

#include "cinemesh/master/cost_model.hpp"
#include "cinemesh/master/director.hpp"
#include "cinemesh/master/lattice_dp.hpp"
#include "cinemesh/master/plan.hpp"

#include <optional>
#include <vector>

namespace cinemesh {

/// The shot types (master/director.hpp shot_type_of) of a lattice's cells, for every step
/// of every plan: a cell's distance from her and height above her stay as the lattice
/// moves with her, so they are typed once; only which side of her it lies on turns.
class CellShotTypes {
 public:
  CellShotTypes(const SphericalLattice& lattice, double vertical_fov, double actor_height);
  /// Each cell's type code (ShotType::code) into @p codes (one per cell), the lattice
  /// turned to @p lattice_heading and her heading @p her_heading [rad].
  void fill(double lattice_heading, double her_heading, int* codes);

 private:
  std::vector<ShotType> shapes_;  // per cell: the distance, and high or side
  std::vector<int> thetas_;       // per cell: its yaw index
  std::vector<double> yaws_;      // per yaw index [rad]
  std::vector<ShotAngle> sides_;  // per yaw index, in fill
};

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
  /// The weighted orbit, dolly and shot-change terms of one cell for one drone.
  struct MotionCost {
    double orbit = 0.0, dolly = 0.0, shot_change = 0.0;
    double sum() const { return orbit + dolly + shot_change; }
  };
  /// Drone @p self's motion terms of lattice @p cell at @p step, the drone having started
  /// at yaw index @p start_theta at time @p t (own_ has one entry per drone of the team).
  MotionCost motion_cost(std::size_t self, int start_theta, int step, int cell, double t) const;
  /// Fills own_ with the motion terms for drones starting at lattice cells @p starts at
  /// time @p t (each empty when neither term is on).
  void fill_own_costs(const std::vector<int>& starts, double t);
  /// Drone @p self's own cost of lattice @p cell at @p step: its motion terms and
  /// blocked moves (0 without them).
  double own_cost_at(std::size_t self, int step, int cell) const;
  /// The first step of @p path (1..steps) whose straight move from the step before
  /// crosses a no-fly voxel, drone @p self starting where it is; 0: none does.
  int first_blocked_move(const std::vector<int>& path, std::size_t self) const;

  /// Paths found again, each time with one more blocked move costed, before a drone's
  /// path is kept as it is.
  static constexpr int kMaxDetours = 8;
  /// What a blocked move's cell costs the drone: a tenth of a no-fly cell.
  static constexpr float kBlockedMoveCost = 0.1F * kNoFlyCost;

  PlannerConfig config_;
  const PlanningWorld& world_;
  SphericalLattice lattice_;
  CostModel costs_;
  LatticeDP dp_;
  std::vector<float> step_costs_;  // steps x cells, this drone's cost maps
  PlanningInput input_;  // the plan's input in the lattice's frame
  /// Per drone, steps x cells: the orbit, dolly and shot-change terms, weighted, and
  /// kBlockedMoveCost on each blocked move's cell (empty: none of them).
  std::vector<std::vector<float>> own_;
  /// The shot-change term: how long the team's cameras have shown each shot type lately
  /// (by ShotType::code) [camera s], fading with time constant shot_change_time.
  std::vector<double> exposure_;
  std::optional<double> exposure_at_;  ///< The plan time exposure_ was brought up to.
  /// Whether this plan has the shot-change term (its weight, and a team large enough).
  bool shot_change_on_ = false;
  /// Per step, each cell's shot type code (filled only with the shot-change term on).
  std::vector<int> cell_types_;
  CellShotTypes cell_shot_types_;
  /// Adds the shot types @p asked puts the drones' cameras at now to exposure_, and fills
  /// cell_types_ for its forecast.
  void update_shot_types(const PlanningInput& asked);
};

/// The orbit term's unweighted cost, in [0, 1], of yaw index @p i_theta at @p step for a
/// drone now at yaw index @p start_theta: (1 - cos(yaw - target)) / 2, the target yaw
/// having turned @p rate x step x the step's seconds from the start's.
double orbit_cost(const SphericalLattice& lattice, int start_theta, int i_theta, int step, double rate);

/// The dolly term's unweighted cost, in [0, 1], of distance index @p i_rho at time @p t:
/// its distance from rho_min + (rho_max - rho_min) (1 + sin(2 pi (t / period + phase))) / 2
/// over the lattice's distance range (@p phase in turns: drone i of n has i / n).
double dolly_cost(const SphericalLattice& lattice, int i_rho, double t, double period, double phase);

/// Turns per-drone cell paths into a Plan with world positions and @p costs.
Plan make_plan(const SphericalLattice& lattice, const PlanningInput& input,
               const std::vector<std::vector<int>>& paths, const CostBreakdown& costs);

}  // namespace cinemesh
