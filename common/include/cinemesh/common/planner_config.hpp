#pragma once
/// @file
/// Every parameter of the centralized viewpoint planner, with the defaults the
/// scenario loader uses when a key is absent.

#include "cinemesh/common/geometry.hpp"

#include <numbers>
#include <string>
#include <vector>

namespace cinemesh {

/// The actor-centred spherical lattice and its time expansion (paper, Sec. IV-A).
struct LatticeConfig {
  int n_theta = 16;                         ///< Yaw values over [0, 2 pi) around the actor.
  int n_phi = 6;                            ///< Polar angles from the vertical over [phi_min, phi_max].
  int n_rho = 6;                            ///< Distances over [rho_min, rho_max].
  double rho_min = 2.0;                     ///< Closest camera distance [m].
  double rho_max = 7.0;                     ///< Farthest camera distance [m].
  double phi_min = 0.0;                     ///< Polar angle of the top ring [rad] (0 = overhead).
  double phi_max = std::numbers::pi / 2.0;  ///< Polar angle of the lowest ring [rad] (pi/2 = actor height).
  int steps = 5;                            ///< Planned time steps after the current one.
  double step_dt = 2.0;                     ///< Time between steps [s].
  int neighbour_radius = 1;                 ///< Largest index change per step along each lattice axis.
  /// Turn the lattice with the actor's heading (theta 0 ahead of the actor), or keep it
  /// aligned with the world (theta 0 east). A heading-aligned lattice swings every
  /// planned viewpoint round when the actor turns, which an erratic actor does often;
  /// the world-aligned one only moves with the actor. Heading-relative priors
  /// (action_line, region) need it.
  bool follow_heading = false;
};

/// Relative weights lambda of the cost terms.
struct CostWeights {
  double diversity = 1.0;   ///< Shot diversity: cameras too close to each other.
  double collision = 10.0;  ///< Inter-drone collision.
  double visibility = 1.0;  ///< Another drone inside a camera's field of view.
  double obstacle = 1.0;    ///< Occupancy near the camera [per m^3].
  double occlusion = 5.0;   ///< Mean occupancy on the camera-actor segment.
  double prior = 1.0;       ///< Cinematography prior.
  bool operator==(const CostWeights&) const = default;
};

/// A ready-made cinematography prior: a per-cell user cost in [0, 1] times its weight.
struct PriorSpec {
  enum class Kind {
    NoOverhead,         ///< Cost falls linearly from 1 overhead to 0 at `max_phi` from the vertical.
    ActionLine,         ///< The 180-degree rule: cost 1 on the far side of the actor's line of motion.
    PreferredDistance,  ///< Cost grows linearly with |rho - distance| over the lattice's distance range.
    Region,             ///< Cost 1 inside ranges of theta, phi and rho (a hand-drawn region).
  };
  Kind kind = Kind::NoOverhead;
  double weight = 1.0;                          ///< Multiplies the prior's cost.
  double max_phi = deg_to_rad(30.0);            ///< NoOverhead: angle from vertical where the cost reaches 0.
  int side = 1;                                 ///< ActionLine: +1 keeps cameras left of the actor, -1 right.
  double distance = 4.0;                        ///< PreferredDistance [m].
  double theta_from = 0.0, theta_to = 0.0;      ///< Region: yaw range relative to the actor's heading [rad].
  double phi_from = 0.0, phi_to = 0.0;          ///< Region: polar range [rad].
  double rho_from = 0.0, rho_to = 0.0;          ///< Region: distance range [m].
};

/// All parameters of the centralized planner.
struct PlannerConfig {
  LatticeConfig lattice;
  CostWeights weights;
  double diversity_d_min = 2.0;          ///< Diversity cost is 1 below this camera-camera distance [m].
  double diversity_d_max = 6.0;          ///< ... and 0 beyond this one [m].
  double collision_d_min = 1.5;          ///< Collision cost is 1 below this distance [m].
  double collision_d_max = 3.0;          ///< ... and 0 beyond this one [m].
  double fov_horizontal = deg_to_rad(80.0);  ///< Camera field of view (Bebop 2: about 80 x 50 degrees).
  double fov_vertical = deg_to_rad(50.0);
  /// Widens the field of view on every side for the inter-drone visibility term, so that
  /// tracking error and the drone's own size do not bring a neighbour into the shot [rad].
  double visibility_margin = deg_to_rad(6.0);
  /// Beyond the paper: at each step the visibility term's image is widened further by the
  /// angle her forecast's spread (ActorState::position_sigma) makes at the lattice's
  /// middle distance, up to this [rad]: a camera aims where she turns out to be, not at
  /// the forecast, so a drone beside the forecast's frame may be in the shot. 0 (the
  /// default): the paper's; it costs the team separation (docs/performance.md).
  double spread_margin_max = 0.0;
  double obstacle_radius = 1.0;          ///< r_max: occupancy is summed within this radius of a cell [m].
  double occlusion_step = 0.0;           ///< Sampling step along camera-actor segments [m]; 0 = voxel size.
  double min_altitude = 1.5;             ///< Cells lower than this are no-fly [m].
  std::vector<PriorSpec> priors;         ///< Cinematography priors, summed.
  /// Beyond the paper (its diversity is between drones at one instant): the orbit term.
  /// The greedy planner's cost of a cell for a drone grows with the yaw between the cell
  /// and where the drone would be, round her, had it kept circling her at orbit_rate
  /// from its cell now. The whole team circles her the same way at the same rate, so its
  /// spacing holds while each camera's shot type changes; 0: the paper's.
  double orbit_weight = 0.0;
  double orbit_rate = deg_to_rad(6.0);   ///< [rad/s], counter-clockwise seen from above; negative: clockwise.
  /// Beyond the paper: the dolly term. Each drone's cells cost more the farther their
  /// distance from her from a distance that sweeps the lattice's range and back once a
  /// dolly_period, the drones' sweeps spread evenly over it, so that each camera pushes
  /// in to a close shot and pulls out while the team's distances differ; 0: the paper's.
  double dolly_weight = 0.0;
  double dolly_period = 30.0;            ///< [s]
  /// Beyond the paper (its diversity is between drones at one instant): the shot-change
  /// term. The planner keeps how long the team's cameras have shown each shot type lately
  /// (the director's types: close, medium or wide from her front, side, back or high),
  /// fading with time constant shot_change_time; a cell costs this weight times that
  /// exposure of its type over shot_change_time (at most 1). A shot held long costs more
  /// and more, and types no camera has shown cost nothing, so each drone moves on to
  /// another type while the team's terms keep it apart. 0 (the default): the paper's; the
  /// shipped scenarios but soccer set 0.2 (docs/performance.md).
  double shot_change_weight = 0.0;
  double shot_change_time = 10.0;        ///< [s]
  /// The shot-change term plans teams of at least this many drones. Two cameras both carry
  /// her every fix: moved on to other shot types they fix her less well, and her forecast
  /// misses more (open-field: 0.571 to 0.604 m, docs/performance.md); a third holds it.
  int shot_change_min_drones = 3;
  double actor_height = 1.8;             ///< Hers [m] (the scenario's): a cell's shot type depends on it.
  /// Beyond the paper, whose DP sees cells only: the greedy planner finds a drone's path
  /// again round any straight move between its cells that crosses a wall (each cell
  /// outside it, as beside her walking through a gap). false: the paper's.
  bool check_moves = true;
  /// Iterated refinement after the greedy pass (beyond the paper): on by default, as it
  /// lowers every suite flight's plan cost within the 5 Hz budget (docs/performance.md).
  bool refine = true;
  int refine_max_rounds = 10;            ///< Cap on refinement rounds.
};

/// Tangents of the half-angles of the image the inter-drone visibility term tests:
/// the camera's field of view widened by the visibility margin.
struct ViewTangents {
  double horizontal;
  double vertical;
};

inline ViewTangents visibility_tangents(const PlannerConfig& config) {
  return {std::tan(config.fov_horizontal / 2.0 + config.visibility_margin),
          std::tan(config.fov_vertical / 2.0 + config.visibility_margin)};
}

}  // namespace cinemesh
