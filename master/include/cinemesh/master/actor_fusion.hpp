#pragma once
/// @file
/// Where the actor is, from the cameras that see her, and where she will be: rays
/// from each camera's detection are intersected (least squares) when two or more
/// see her; a single camera gives range from where its ray comes down to her middle's
/// height over the ground, or, looking level, from her apparent size (either fix sure
/// across the line of sight and less sure along it); and an interacting-multiple-model
/// Kalman filter on her ground position (Eigen) smooths the fixes, gives her heading
/// from motion and forecasts her path.

#include "cinemesh/common/actor_ray.hpp"
#include "cinemesh/common/actor_script.hpp"

#include <Eigen/Dense>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace cinemesh {

/// The point nearest, in the least-squares sense, to every ray's line; nullopt with
/// fewer than two rays or when they are too close to parallel (under about 2 deg apart)
/// to fix a range.
std::optional<Vec3> triangulate(const std::vector<ActorRay>& rays);

/// The spread of @p point triangulated from @p rays when each ray's direction is off by
/// @p angle_sigma [rad] (plus @p floor [m] across it): tight across the rays, long along
/// them when they are close to parallel. Its ground block is the fix's covariance.
Eigen::Matrix3d triangulation_covariance(const std::vector<ActorRay>& rays, const Vec3& point, double angle_sigma,
                                         double floor);

/// The actor's middle from one ray, at the range where an actor @p actor_height tall
/// looks ray.angular_height tall; nullopt for a non-positive angle.
std::optional<Vec3> range_from_size(const ActorRay& ray, double actor_height);

/// The actor's middle from one ray, where it comes down to the height of her middle
/// (half @p actor_height over flat ground); nullopt for a ray less than
/// kMinDepressionDeg below the horizontal, whose range the angle no longer fixes.
std::optional<Vec3> range_from_ground(const ActorRay& ray, double actor_height);

/// The least angle below the horizontal for range_from_ground [deg].
inline constexpr double kMinDepressionDeg = 8.0;

/// The actor's estimated ground state.
struct ActorEstimate {
  double stamp = 0.0;
  Vec3 position = Vec3::Zero();  ///< Ground point under her [m] (z = 0).
  Vec3 velocity = Vec3::Zero();  ///< [m/s] (z = 0).
  double heading = 0.0;          ///< From her motion; kept while she stands still [rad].
  double position_sigma = 0.0;   ///< Standard deviation of the position estimate [m].
  double standing = 0.0;         ///< Probability that she stands still (0..1).
  bool lost = false;             ///< No fix for over kLostAfter: held where she was last heading.
};

/// How long an unseen actor is carried on at her last velocity [s]: past it she is
/// lost, and her estimate and forecasts hold where that took her (a person out of
/// every camera's sight has not run on in a straight line; the drones look there).
inline constexpr double kLostAfter = 1.0;

/// A position fix's covariance on the ground (x, y) [m^2].
using FixCovariance = Eigen::Matrix2d;

/// @p sigma [m] the same way in every direction.
FixCovariance round_fix(double sigma);

/// An interacting-multiple-model filter over her ground state (x, y, vx, vy), of three
/// motion models: walking on (constant velocity, little acceleration), manoeuvring
/// (constant velocity, a turn's or a start's acceleration) and standing still. Each fix
/// weighs the models by how well they foresaw it, so the filter is smooth on a straight
/// walk and still quick at a stop or a turn; the forecast is the models' forecasts
/// weighted by their probabilities. A fix far outside every model's prediction (a bad
/// detection) is believed only as far as the gate.
class ActorTracker {
 public:
  ActorTracker();

  /// Folds in a position fix (its z is ignored) of ground covariance @p covariance at
  /// @p stamp; the first fix starts the track. Returns false for a fix older than the
  /// estimate (dropped).
  bool update(const Vec3& position, const FixCovariance& covariance, double stamp);
  bool started() const { return started_; }
  /// The estimate carried forward to @p stamp (not before the newest fix).
  ActorEstimate estimate(double stamp) const;
  /// True when the newest fix is more than kLostAfter older than @p stamp.
  bool lost(double stamp) const;
  /// Positions from @p stamp every @p step seconds, @p count of them (the planner's
  /// horizon: 2 s steps; the local planners': 0.5 s); a lost actor's all hold.
  std::vector<Vec3> forecast(double stamp, double step, int count) const;
  /// A forecast position and its spread: the standard deviation on the ground of the
  /// models' blend there [m], growing with the horizon.
  struct Foreseen {
    Vec3 position;
    double sigma;
  };
  /// forecast()'s positions with their spreads.
  std::vector<Foreseen> forecast_with_spread(double stamp, double step, int count) const;
  /// Fixes so far that were outliers (believed only as far as the gate).
  std::uint64_t outliers() const { return outliers_; }

 private:
  using State = Eigen::Vector4d;
  using Covariance = Eigen::Matrix4d;
  static constexpr int kModels = 3;
  struct Mode {
    State x = State::Zero();
    Covariance p = Covariance::Identity();
  };
  void start(const Vec3& position, const FixCovariance& covariance, double stamp);
  /// A state carried @p dt seconds on by motion model @p model.
  static void predict(int model, double dt, State& x, Covariance& p);
  /// The @p weights' mean and spread of @p modes.
  static Mode blend(const std::array<Mode, kModels>& modes, const std::array<double, kModels>& weights);
  /// Every mode carried on to @p stamp by its own model, as known at @p now (when she
  /// is lost then, only up to kLostAfter past the newest fix).
  std::array<Mode, kModels> carried(double stamp, double now) const;

  bool started_ = false;
  double stamp_ = 0.0;
  std::array<Mode, kModels> modes_{};
  std::array<double, kModels> weight_{};
  double heading_ = 0.0;
  std::uint64_t outliers_ = 0;
};

/// What fusion made of the frame sets it was given.
struct FusionCounts {
  std::uint64_t triangulated = 0;  ///< Fixes from two or more cameras.
  std::uint64_t from_ground = 0;   ///< Fixes from one camera, her middle's height over the ground.
  std::uint64_t from_size = 0;     ///< Fixes from one camera's range by size (looking level).
  std::uint64_t unseen = 0;        ///< Frame sets in which no camera saw her.
  std::uint64_t outliers = 0;      ///< Fixes the tracker found to be outliers.
  std::uint64_t gated = 0;         ///< Rays dropped for passing far from her, once the operator picked her.
  std::uint64_t selections = 0;    ///< Tracks started again from the camera the operator picked her in.
};

/// How long fusion waits for the picking camera's sighting of whom the operator picked
/// before it gives up on the pick and fuses every camera again [s].
inline constexpr double kSelectionWait = 2.0;
/// After a pick, her track is fixed from the picking camera alone this long [s]: the other
/// cameras need a moment to take whom the forecast now points at for her.
inline constexpr double kSelectionSettle = 3.0;
/// Once the operator has picked her, a ray passing farther than this plus three times her
/// estimate's standard deviation from where she should be (her middle) is someone else's
/// and is dropped, unless she is lost [m]. (Not before a pick: in soccer on the cameras,
/// gating every flight lost her.)
inline constexpr double kSelectionGate = 1.0;

/// "N triangulated, N from the ground, N from size (N outliers), N frame sets without her".
std::string describe(const FusionCounts& counts);

/// The master's actor: every frame set's rays (one per camera that saw her) make a fix
/// (triangulated from two or more, else one camera's range from the ground or size),
/// with its spread, folded into the tracker; the planners get forecasts of her body
/// centre from it.
class ActorFusion {
 public:
  /// @p actor_height: her height [m] (the call sheet's), for range from size and her middle.
  explicit ActorFusion(double actor_height);

  /// The rays of one frame set, taken at @p stamp (none: nobody saw her).
  void add(double stamp, const std::vector<ActorRay>& rays);
  /// The operator picked the actor in camera @p camera's image at @p stamp: her track
  /// starts again from that camera's first sighting of a frame after @p stamp and is fixed
  /// from that camera alone for kSelectionSettle (the other cameras still see whom they
  /// took for her); from then on a ray that passes farther than kSelectionGate from her is
  /// dropped (another person), unless she is lost. With no such sighting within
  /// kSelectionWait, fusion goes on as before the pick.
  void select(int camera, double stamp);
  bool tracking() const { return tracker_.started(); }
  /// Cameras that saw her in the newest frame set.
  int seen_by() const { return seen_by_; }
  const ActorTracker& tracker() const { return tracker_; }
  FusionCounts counts() const;
  /// @p count states from @p stamp every @p step s (body centre, heading, spread); before
  /// the first fix, standing at @p fallback (where the call sheet puts her).
  std::vector<ActorState> forecast(double stamp, double step, int count, const Vec3& fallback) const;

 private:
  /// The rays of @p rays fusion takes at @p stamp: while a pick settles, the picking
  /// camera's only; after a pick, those passing within kSelectionGate of her middle.
  std::vector<ActorRay> gated(double stamp, const std::vector<ActorRay>& rays);

  double actor_height_;
  ActorTracker tracker_;
  int seen_by_ = 0;
  FusionCounts counts_;
  struct Pick {
    int camera = -1;
    double stamp = 0.0;
  };
  std::optional<Pick> pending_pick_;  // a pick whose camera's sighting has not come yet
  std::optional<Pick> settling_;      // the pick her track started again from: its camera alone until stamp
  bool picked_ = false;               // the operator has picked her: rays are gated
};

}  // namespace cinemesh
