#pragma once
/// @file
/// Where the actor is, from the cameras that see her, and where she will be: rays
/// from each camera's detection are intersected (least squares) when two or more
/// see her, a single camera gives range from her apparent size, and a
/// constant-velocity Kalman filter on her ground position (Eigen) smooths the fixes,
/// gives her heading from motion and forecasts her path.

#include "cinemesh/common/actor_ray.hpp"
#include "cinemesh/common/actor_script.hpp"

#include <Eigen/Dense>

#include <cstdint>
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

/// What fusion made of the frame sets it was given.
struct FusionCounts {
  std::uint64_t triangulated = 0;  ///< Fixes from two or more cameras.
  std::uint64_t from_size = 0;     ///< Fixes from one camera's range by size.
  std::uint64_t unseen = 0;        ///< Frame sets in which no camera saw her.
};

/// The master's actor: every frame set's rays (one per camera that saw her) make a fix
/// (triangulated from two or more, else range from size), folded into the tracker; the
/// planners get forecasts of her body centre from it.
class ActorFusion {
 public:
  /// @p actor_height: her height [m] (the call sheet's), for range from size and her middle.
  explicit ActorFusion(double actor_height);

  /// The rays of one frame set, taken at @p stamp (none: nobody saw her).
  void add(double stamp, const std::vector<ActorRay>& rays);
  bool tracking() const { return tracker_.started(); }
  /// Cameras that saw her in the newest frame set.
  int seen_by() const { return seen_by_; }
  const ActorTracker& tracker() const { return tracker_; }
  FusionCounts counts() const { return counts_; }
  /// @p count states from @p stamp every @p step s (body centre, heading); before the
  /// first fix, standing at @p fallback (where the call sheet puts her).
  std::vector<ActorState> forecast(double stamp, double step, int count, const Vec3& fallback) const;

 private:
  double actor_height_;
  ActorTracker tracker_{1.0};  // camera fixes are precise (about 0.1 m): follow her turns quickly
  int seen_by_ = 0;
  FusionCounts counts_;
};

}  // namespace cinemesh
