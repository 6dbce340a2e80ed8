#pragma once
/// @file
/// What a planner is asked and what it answers.

#include "cinemesh/common/actor_script.hpp"

#include <vector>

namespace cinemesh {

/// One planning instant: the actor now and at each future step, and where the drones are.
struct PlanningInput {
  std::vector<ActorState> actor;  ///< steps + 1 states: now, then one per step (the forecast).
  std::vector<Vec3> drones;       ///< Current drone positions, in planning order.
  double t = 0.0;                 ///< The time of actor.front() [s]: the dolly term's clock.
};

/// @p input as the lattice sees it: with every heading 0 when the lattice is
/// world-aligned (LatticeConfig::follow_heading false). Every planner plans on this.
PlanningInput in_lattice_frame(PlanningInput input, bool follow_heading);

/// Weighted contribution of each cost term to a plan (steps 1..T; the current cells are given).
struct CostBreakdown {
  double diversity = 0.0;
  double collision = 0.0;
  double visibility = 0.0;
  double obstacle = 0.0;
  double occlusion = 0.0;
  double prior = 0.0;
  double no_fly = 0.0;  ///< Penalty for cells below the floor, outside the world or inside obstacles.
  double orbit = 0.0;   ///< Beyond the paper: each drone off its circle round her (greedy planner).
  double dolly = 0.0;   ///< Beyond the paper: each drone off its sweeping distance (greedy planner).
  double shot_change = 0.0;  ///< Beyond the paper: shot types the team has shown lately (greedy planner).
  double total() const { return diversity + collision + visibility + obstacle + occlusion + prior + no_fly + orbit + dolly + shot_change; }
};

/// One drone's planned viewpoints.
struct DronePlan {
  int id = 0;                  ///< Position of the drone in PlanningInput::drones.
  std::vector<int> cells;      ///< Lattice cell per step, the first being the current one.
  std::vector<Vec3> positions; ///< World position per step: the drone's own now, then its cells'.
};

/// A plan for the whole team.
struct Plan {
  std::vector<DronePlan> drones;
  CostBreakdown costs;
  int refine_rounds = 0;  ///< Refinement rounds that improved the plan (0 without refinement).
};

/// The actor at @p t and at each of the next @p steps steps of @p dt seconds, from its script
/// (the ground-truth forecast; the master's own forecast replaces it once perception exists).
std::vector<ActorState> actor_forecast(const ActorScript& script, double t, int steps, double dt);

}  // namespace cinemesh
