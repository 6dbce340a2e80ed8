#pragma once
/// @file
/// The onboard local trajectory optimizer (paper, Sec. IV-B, after Bonatti et al.
/// 2020): covariant gradient descent over waypoints every 0.5 s, the first fixed at
/// the drone, on smoothness, obstacle, occlusion, shot and inter-drone costs.

#include "cinemesh/common/signed_distance_field.hpp"

#include <Eigen/Cholesky>

#include <vector>

namespace cinemesh {

/// Weights and shape of the local planner's costs.
struct LocalPlannerConfig {
  int free_waypoints = 20;         ///< Waypoints after the fixed first one (10 s at 0.5 s).
  double dt = 0.5;                 ///< Time between waypoints [s].
  double smooth_velocity = 1.0;    ///< alpha_1: weight of first differences.
  double smooth_acceleration = 2.0;///< alpha_2: weight of second differences.
  double obstacle = 100.0;         ///< lambda of the obstacle cost.
  double occlusion = 20.0;         ///< lambda of the occlusion cost.
  double shot = 1.0;               ///< lambda_shot: pull towards the master's waypoints.
  /// lambda of keeping clear of the other drones and the actor (at 20, two drones chasing
  /// the footballer side by side closed to 0.7 m).
  double separation = 40.0;
  /// The drone's body (a Bebop 2 fits in a 0.25 m sphere): the distance field measures
  /// from its centre, so the obstacle cost is taken on the world inflated by it, its
  /// steep inside part starting where the body would touch [m].
  double obstacle_clearance = 0.25;
  double obstacle_margin = 1.0;    ///< epsilon: obstacle cost starts this far beyond the clearance [m].
  double occlusion_margin = 0.5;   ///< epsilon on the camera-actor segment [m].
  double separation_distance = 2.0;///< Stay at least this far from other drones' waypoints [m].
  double actor_clearance = 1.5;    ///< ... and from the actor's forecast (a runner can turn into us) [m].
  double separation_margin = 0.5;  ///< ... with the cost starting this much farther [m].
  double out_of_shot = 8.0;        ///< lambda of staying out of the other drones' camera images.
  double fov_horizontal = deg_to_rad(80.0);  ///< The cameras' field of view (Bebop 2)...
  double fov_vertical = deg_to_rad(50.0);
  double view_margin = deg_to_rad(6.0);      ///< ... widened by this on every side.
  double min_speed_weight = 0.25;  ///< Path-length weight floor [m per step], so hovering still counts.
  int segment_samples = 10;        ///< Samples on each camera-actor segment.
  int obstacle_samples = 3;        ///< Obstacle samples along each step (the last at the waypoint).
  double eta = 4.0;                ///< Step 1/eta of the covariant update.
  int max_iterations = 100;        ///< Iteration cap.
  double tolerance = 1e-4;         ///< Stop when an iteration improves the cost by less (relative).
};

/// One replan's inputs; every list has free_waypoints + 1 entries (index 0: now).
struct LocalPlanInput {
  Vec3 start = Vec3::Zero();                ///< The drone now (the fixed first waypoint).
  std::vector<Vec3> shot;                   ///< The master's plan, interpolated to each waypoint time.
  std::vector<Vec3> actor;                  ///< The actor's forecast at each waypoint time.
  std::vector<std::vector<Vec3>> others;    ///< Each other drone's expected waypoints.
  bool avoid_shots = true;                  ///< Keep out of the others' camera images (while filming).
};

/// The cost of a trajectory, by term (weighted).
struct LocalCosts {
  double smoothness = 0.0, obstacle = 0.0, occlusion = 0.0, shot = 0.0, separation = 0.0, out_of_shot = 0.0;
  double total() const { return smoothness + obstacle + occlusion + shot + separation + out_of_shot; }
};

/// One replan's answer.
struct LocalPlan {
  std::vector<Vec3> waypoints;  ///< free_waypoints + 1 positions, the first being the start.
  LocalCosts start_costs;       ///< Of the initial guess (the shot waypoints).
  LocalCosts costs;             ///< Of the answer: never above start_costs.total().
  int iterations = 0;
  bool converged = false;       ///< Stopped on the tolerance rather than the cap.
};

/// The obstacle cost of a signed distance @p d with margin @p eps (Bonatti et al.):
/// -d + eps/2 inside, (d - eps)^2 / (2 eps) within the margin, 0 beyond; @p slope gets dc/dd.
double margin_cost(double d, double eps, double& slope);

/// Covariant gradient descent planner; one per drone, reused at every replan.
class LocalPlanner {
 public:
  LocalPlanner(LocalPlannerConfig config, const SignedDistanceField& field);

  /// Optimizes from the shot waypoints until the tolerance, the iteration cap, or a
  /// cost below @p stop_below. Throws std::invalid_argument on mis-sized input.
  LocalPlan plan(const LocalPlanInput& input, double stop_below = -1.0) const;

  /// Plans with plain (non-covariant) gradient descent at step @p step, for comparison.
  LocalPlan plan_plain(const LocalPlanInput& input, double step, double stop_below = -1.0) const;

  /// The weighted cost of @p waypoints (all of them, the first fixed) and its
  /// gradient with respect to the free ones (row i - 1 for waypoint i).
  LocalCosts evaluate(const LocalPlanInput& input, const std::vector<Vec3>& waypoints,
                      Eigen::MatrixX3d* gradient) const;

  const LocalPlannerConfig& config() const { return config_; }

 private:
  LocalPlan descend(const LocalPlanInput& input, bool covariant, double step, double stop_below) const;

  LocalPlannerConfig config_;
  double tan_h_, tan_v_;  // the other cameras' images, widened by the margin
  const SignedDistanceField& field_;
  Eigen::LLT<Eigen::MatrixXd> metric_;  // M = A + lambda_shot I, factorized once
};

}  // namespace cinemesh
