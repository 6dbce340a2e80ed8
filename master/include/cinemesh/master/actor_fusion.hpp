#pragma once
/// @file
/// Where the actor is, from the cameras that see her, and where she will be: rays
/// from each camera's detection are intersected (least squares) when two or more
/// see her, a single camera gives range from her apparent size, and a
/// constant-velocity Kalman filter on her ground position (Eigen) smooths the fixes,
/// gives her heading from motion and forecasts her path.

#include "cinemesh/common/actor_ray.hpp"

#include <Eigen/Dense>

#include <optional>
#include <vector>

namespace cinemesh {

/// The point nearest, in the least-squares sense, to every ray's line; nullopt with
/// fewer than two rays or when they are too close to parallel (under about 2 deg apart)
/// to fix a range.
std::optional<Vec3> triangulate(const std::vector<ActorRay>& rays);

/// The actor's middle from one ray, at the range where an actor @p actor_height tall
/// looks ray.angular_height tall; nullopt for a non-positive angle.
std::optional<Vec3> range_from_size(const ActorRay& ray, double actor_height);

/// The actor's estimated ground state.
struct ActorEstimate {
  double stamp = 0.0;
  Vec3 position = Vec3::Zero();  ///< Ground point under her [m] (z = 0).
  Vec3 velocity = Vec3::Zero();  ///< [m/s] (z = 0).
  double heading = 0.0;          ///< From her motion; kept while she stands still [rad].
  double position_sigma = 0.0;   ///< Standard deviation of the position estimate [m].
};

/// Constant-velocity Kalman filter over (x, y, vx, vy).
class ActorTracker {
 public:
  /// @p acceleration_sigma: the white-noise acceleration the model allows [m/s^2] (a
  /// walker turns and changes pace at about 0.3 m/s^2).
  explicit ActorTracker(double acceleration_sigma = 0.3);

  /// Folds in a position fix (its z is ignored) of standard deviation @p sigma [m] at
  /// @p stamp; the first fix starts the track. A fix older than the estimate is dropped
  /// (returns false).
  bool update(const Vec3& position, double sigma, double stamp);
  bool started() const { return started_; }
  /// The estimate carried forward to @p stamp (not before the newest fix).
  ActorEstimate estimate(double stamp) const;
  /// Positions from @p stamp every @p step seconds, @p count of them (the planner's
  /// horizon: 2 s steps; the local planners': 0.5 s).
  std::vector<Vec3> forecast(double stamp, double step, int count) const;

 private:
  using State = Eigen::Vector4d;
  using Covariance = Eigen::Matrix4d;
  void predict_to(double stamp, State& x, Covariance& p) const;

  double acceleration_sigma_;
  bool started_ = false;
  double stamp_ = 0.0;
  State x_ = State::Zero();
  Covariance p_ = Covariance::Identity();
  double heading_ = 0.0;
};

}  // namespace cinemesh
