#pragma once
/// @file
/// The onboard loop as a plain library, driven by its caller's clock: the state
/// estimate from the autopilot's telemetry, the local planner re-run at 5 Hz on the
/// master's latest shot waypoints, the actor forecast and the other drones'
/// expected trajectories, and the 50 Hz tracker producing the piloting command and
/// gimbal tilt. The DDS node (and the in-process tests) feed it and forward its output.

#include "cinemesh/common/scenario.hpp"
#include "cinemesh/onboard/autopilot.hpp"
#include "cinemesh/onboard/local_planner.hpp"
#include "cinemesh/onboard/tracker.hpp"

#include <optional>
#include <vector>

namespace cinemesh {

/// Where the drone is, as the onboard stack believes.
struct DroneEstimate {
  Vec3 position = Vec3::Zero();  ///< ENU [m].
  Vec3 velocity = Vec3::Zero();  ///< ENU [m/s].
  double yaw = 0.0;              ///< ENU heading [rad].
};

/// Fuses the Bebop's telemetry (GPS at 1 Hz; speed, attitude and altitude at 5 Hz)
/// into a 50 Hz estimate: each new fix resets the position, the reported velocity
/// carries it forward in between.
class StateEstimator {
 public:
  /// The estimate at @p now [s], or nothing until position, velocity and attitude were reported.
  std::optional<DroneEstimate> update(const Telemetry& telemetry, double now);

 private:
  std::optional<DroneEstimate> estimate_;
  std::uint64_t position_fixes_ = 0;
  std::uint64_t altitude_updates_ = 0;
  double last_time_ = 0.0;
};

/// Return to launch as autopilots fly it, as waypoints every 0.5 s: where the column
/// above is clear (from under tree crowns, first along the shortest way at this height,
/// clear of obstacles, to the nearest open column), climb to @p height at 1 m/s, fly
/// over at 2 m/s, descend to @p launch at 1 m/s.
std::vector<Vec3> return_to_launch_path(const Vec3& from, const Vec3& launch, double height,
                                        const SignedDistanceField& field);

/// Where to land from @p from, as waypoints every 0.5 s at 1 m/s at this height: @p from
/// alone when the column below it is clear (a Bebop lands straight down), else the way to
/// the nearest spot whose column down to the ground is (out from over a tree crown).
std::vector<Vec3> landing_path(const Vec3& from, const SignedDistanceField& field);

/// The return height of drone @p index: 1.5 m over the highest obstacle, one metre
/// more per drone so that crossing paths pass apart, below @p ceiling.
double return_height(const std::vector<Obstacle>& obstacles, int index, double ceiling);

/// Rates and parts of the onboard loop.
struct FlightControllerConfig {
  LocalPlannerConfig local;
  TrackerConfig tracker;
  double replan_period = 0.2;          ///< Local replanning period [s] (5 Hz).
  /// A new actor forecast is replanned on at the next tick once this long has passed since the
  /// last replan [s]: the forecasts come with the cameras' frames, and the shot follows her sooner.
  double fresh_forecast_gap = 0.06;
  double restart_distance = 1.0;       ///< Replan from the drone, not the reference, when this far off it [m].
  /// Where every shot is flown: waypoints outside are moved in, so that a plan or a failsafe's
  /// shot beyond the geofence holds the drone at its edge (flight_box()); none: anywhere.
  std::optional<AlignedBox> geofence;
};

/// @p base with the tracker set to the limits the drones' Bebops are set to.
FlightControllerConfig flight_config_for(const DroneDynamicsSpec& dynamics, FlightControllerConfig base = {});

/// One tick's output.
struct FlightCommand {
  PilotingCommand piloting;
  double gimbal_tilt_deg = 0.0;
  bool replanned = false;  ///< The local trajectory was re-optimized this tick.
};

/// Counters for logs and status.
struct FlightControllerStatistics {
  std::uint64_t ticks = 0;
  std::uint64_t replans = 0;
  double last_replan_ms = 0.0;
  LocalCosts last_costs;
  int last_iterations = 0;
};

class FlightController {
 public:
  /// @p field must outlive the controller.
  FlightController(FlightControllerConfig config, const SignedDistanceField& field);

  /// The master's waypoints for this drone (one every 2 s from the plan's time).
  void set_shot(Trajectory shot);
  /// The actor's forecast (every 0.5 s from its time).
  void set_actor_forecast(Trajectory forecast);
  /// The other drones' latest expected trajectories.
  void set_others(std::vector<Trajectory> others);
  /// While filming the local planner also keeps out of the other cameras' images;
  /// otherwise (take-off, return, landing) it only keeps clear of them.
  void set_filming(bool filming) { filming_ = filming; }

  /// Runs one control tick at @p now [s]; replans when replan_period has passed, or
  /// fresh_forecast_gap has and a new forecast came.
  /// Without a shot yet, it holds the position where it first ticked.
  FlightCommand tick(double now, const DroneEstimate& state, double dt);

  /// The trajectory being flown (what the other drones should expect of this one).
  const Trajectory& trajectory() const { return trajectory_; }
  const FlightControllerStatistics& statistics() const { return statistics_; }
  /// Forgets the trajectory and the tracker's integral (after take-off, a failsafe).
  void reset();

 private:
  void replan(double now, const DroneEstimate& state);

  FlightControllerConfig config_;
  LocalPlanner planner_;
  Tracker tracker_;
  std::optional<Trajectory> shot_;
  std::optional<Trajectory> forecast_;
  bool filming_ = false;
  std::vector<Trajectory> others_;
  Trajectory trajectory_;
  std::optional<double> last_replan_;
  bool fresh_forecast_ = false;  ///< A forecast came since the last replan.
  FlightControllerStatistics statistics_;
};

}  // namespace cinemesh
