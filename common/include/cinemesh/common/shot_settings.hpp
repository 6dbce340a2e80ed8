#pragma once
/// @file
/// What the ground station's operator may change during a shoot: the planner's cost
/// weights, three cinematography priors and a camera pinned live (land-all is a mission
/// command: common/mission.hpp). One
/// definition of the allowed ranges serves the web console's requests and the
/// planners' DDS gate.

#include "cinemesh/common/planner_config.hpp"

#include <string>

namespace cinemesh {

/// The operator's priors; a weight of 0 turns a rule off.
struct ShotRules {
  double no_overhead = 0.0;                        ///< Weight of "no overhead shots".
  double no_overhead_max_phi = deg_to_rad(30.0);   ///< Where its cost reaches 0, from the vertical [rad].
  double action_line = 0.0;                        ///< Weight of the 180-degree rule.
  int action_line_side = 1;                        ///< +1: cameras left of the actor's line of motion; -1: right.
  double preferred_distance = 0.0;                 ///< Weight of "film from this distance".
  double distance = 4.0;                           ///< The preferred distance [m].
  bool operator==(const ShotRules&) const = default;
};

/// Everything the operator sets.
struct ShotSettings {
  CostWeights weights;
  ShotRules rules;
  int pinned_camera = -1;  ///< The camera the director keeps live; -1: the director chooses.
  bool operator==(const ShotSettings&) const = default;
};

/// The allowed ranges: the scenario loader's too, so that a shoot's own settings are
/// always ones the operator may send back.
inline constexpr double kMaxWeight = 1.0e6;             ///< Every weight is in [0, kMaxWeight].
inline constexpr double kMinPreferredDistance = 0.1;    ///< [m]
inline constexpr double kMaxPreferredDistance = 1000.0; ///< [m]
inline constexpr double kMinNoOverheadDeg = 0.1;        ///< The no-overhead prior's angle [deg] ...
inline constexpr double kMaxNoOverheadDeg = 90.0;       ///< ... from the vertical.

/// The settings a planner configuration holds: its weights and, of each of the three
/// kinds of prior, the first one (weight 0 where it has none).
ShotSettings shot_settings_of(const PlannerConfig& config);

/// @p config with @p settings' weights and priors: all its no-overhead, action-line
/// and preferred-distance priors replaced by the enabled rules, one of each kind (a
/// scenario's second prior of a kind goes too); region priors kept.
PlannerConfig with_shot_settings(PlannerConfig config, const ShotSettings& settings);

/// Why @p settings cannot be applied to a team of @p cameras cameras planned on
/// @p config's lattice, or "" when they can (non-finite or out-of-range numbers, a
/// camera not in the team, the 180-degree rule on a world-aligned lattice).
std::string check_shot_settings(const ShotSettings& settings, int cameras, const PlannerConfig& config);

/// What differs from @p before to @p after, for the logs: "weights.visibility 1 -> 5,
/// pinned_camera none -> 2"; "" when nothing does.
std::string describe_change(const ShotSettings& before, const ShotSettings& after);

}  // namespace cinemesh
