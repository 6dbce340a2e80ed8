#pragma once
/// @file
/// Cost maps of the greedy and exact planners: per-step unary costs of every cell
/// and pairwise costs between cells, evaluated without |S| x |S| tables.

#include "cinemesh/master/cost_terms.hpp"
#include "cinemesh/master/lattice_dp.hpp"
#include "cinemesh/master/plan.hpp"
#include "cinemesh/master/planning_world.hpp"
#include "cinemesh/master/spherical_lattice.hpp"

#include <vector>

namespace cinemesh {

/// Cost maps for one planning instant.
///
/// Unary terms (obstacle, occlusion, prior, no-fly) depend on where the actor is;
/// they are rebuilt by update() once per plan, one cumulative sum per (theta, phi)
/// ray. Pair terms (diversity, collision, visibility) depend only on the relative
/// geometry of two cells at the same step, so they are computed in the actor frame
/// from the lattice offsets, against the cells other drones already hold.
class CostModel {
 public:
  CostModel(const SphericalLattice& lattice, const PlannerConfig& config);

  /// Rebuilds the unary maps for steps 1..T around @p actor (steps + 1 states), for
  /// the cells that drones starting in @p starts can reach (see LatticeDP::solve);
  /// other cells keep stale values that no path reads. Each state's position_sigma
  /// widens that step's visibility image (PlannerConfig::spread_margin_max).
  void update(const PlanningWorld& world, const std::vector<ActorState>& actor, const std::vector<int>& starts);

  const SphericalLattice& lattice() const { return lattice_; }
  const PlannerConfig& config() const { return config_; }

  /// Weighted unary cost of @p cell at @p step (1..T) as a contiguous map over cells.
  const float* unary(int step) const { return &unary_[(step - 1) * static_cast<std::size_t>(lattice_.size())]; }

  /// Weighted pair cost of two drones in cells @p a and @p b at @p step (1..T: its
  /// visibility image widened by her spread there, as update() was given it; 0: not).
  float pair(int a, int b, int step) const;
  /// costs[s] += pair(s, @p other, @p step) for every cell s in [@p begin, @p end).
  void add_pair_costs(int other, int step, float* costs, std::size_t begin, std::size_t end) const;

  /// Every term of the plan given by @p paths (one cell per step 0..T for each drone).
  CostBreakdown evaluate(const std::vector<std::vector<int>>& paths) const;

  /// Bytes held by the maps.
  std::size_t memory_bytes() const;

 private:
  struct PairTerms {
    float diversity, collision, visibility;
  };
  PairTerms pair_terms(int a, int b, int step) const;

  struct PairWeights {
    float diversity, diversity_min, diversity_max;
    float collision, collision_min, collision_max;
    float visibility;
  };

  const SphericalLattice& lattice_;
  PlannerConfig config_;
  // The visibility frustum's tangents per step 0..T, widened by her spread (step 0: never).
  std::vector<float> step_tan_h_, step_tan_v_;
  PairWeights pair_weights_{};
  // Per cell, the axes of a camera there looking at the actor (forward, right, up;
  // right is horizontal), for the vectorized visibility test.
  std::vector<float> forward_x_, forward_y_, forward_z_, right_x_, right_y_, up_x_, up_y_, up_z_;
  std::vector<float> level_;  // 1: a level camera; 0: straight above the actor (a cone)
  std::vector<float> prior_;      // per cell, weighted
  std::vector<float> unary_;      // steps x cells, weighted total
  std::vector<float> obstacle_;   // steps x cells, weighted (kept for evaluate())
  std::vector<float> occlusion_;  // steps x cells, weighted
  std::vector<char> no_fly_;      // steps x cells
  std::vector<Eigen::Vector3f> ray_dirs_;  // per (theta, phi) ray, actor frame
  double prepared_resolution_ = 0.0;       // voxel size the tables below were built for
  std::vector<float> rhos_;                // per distance index [m]
  std::vector<int> samples_before_;        // occlusion samples closer than each distance
  std::vector<float> occlusion_factor_;    // per distance: summed levels -> weighted mean occupancy
  std::vector<int> skip_samples_;          // by whole voxels of clearance: samples a free voxel skips
  std::vector<float> ray_scratch_obstacle_, ray_scratch_occlusion_;  // one ray's cells
  std::vector<char> ray_scratch_no_fly_;
  std::vector<int> ray_rho_lo_, ray_rho_hi_;  // per ray at one step: the distance indices needed
};

}  // namespace cinemesh
