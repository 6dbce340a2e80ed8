#pragma once
/// @file
/// What the ground station shows: the newest of every sample the team publishes,
/// gathered from plain values (the node feeds it from DDS) and served as JSON. Not
/// thread-safe: the node holds it under one mutex.

#include "cinemesh/common/messages.hpp"
#include "cinemesh/common/scenario.hpp"

#include <nlohmann/json.hpp>

#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cinemesh::ground {

/// Where a replay (`cinemesh replay`) is, as it says.
struct ReplayPosition {
  double position_s = 0.0;
  double length_s = 0.0;
  bool paused = false;
  bool ended = false;
  double rate = 1.0;
  std::string file;
};

/// An entry of the console's log: operator changes, refusals, what the planners applied.
struct LogEntry {
  double wall = 0.0;  ///< Unix s.
  std::string level;  ///< "info", "warn".
  std::string text;
};

class Console {
 public:
  /// The console of @p drones drones flying @p scenario.
  Console(const Scenario& scenario, int drones);

  /// The team's clock (a bench's simulated time, or the mission's stamps on the wall clock).
  void on_clock(double time);
  void on_mission(const msg::MissionState& mission);
  void on_state(const msg::DroneState& state);
  void on_plan(const msg::Plan& plan);
  void on_forecast(const msg::TimedPoints& forecast);
  void on_trajectory(const msg::TimedPoints& trajectory);
  /// The director's cut; returns false for one already taken (a late joiner's copy).
  bool on_cut(const msg::DirectorCut& cut);
  void on_settings(const msg::PlannerSettings& settings);
  void on_camera(msg::CameraImage image);
  /// A replay's position: the page then shows its replay bar.
  void on_replay(ReplayPosition replay);
  void log(double wall, std::string level, std::string text);

  /// The clock's time: receivers gate stamps against it.
  double time() const { return time_; }
  int drones() const { return drones_; }
  /// The planners' settings, once one has published them.
  const std::optional<msg::PlannerSettings>& settings() const { return settings_; }

  /// The map's fixed part: bounds, obstacles (boxes and circles seen from above), launch spots.
  nlohmann::json world() const;
  /// Everything that moves, at @p wall_now (Unix s): clock, drones, plan, actor, cut,
  /// settings, key figures, the log, and each camera image's stamp and people (their
  /// boxes, the actor marked), and whom the operator picked last.
  nlohmann::json state(double wall_now) const;
  /// Drone @p drone's newest camera image (shared: the caller may send it after the lock).
  std::shared_ptr<const std::vector<std::uint8_t>> camera(int drone) const;
  /// The track id of the person whose box holds (@p x, @p y) in drone @p drone's newest
  /// camera image (the nearest centre if several do), or nullopt.
  std::optional<int> person_at(int drone, double x, double y) const;

 private:
  struct Camera {
    std::shared_ptr<const std::vector<std::uint8_t>> jpeg;
    double stamp = 0.0;
    std::uint64_t count = 0;
    std::vector<msg::PersonBox> people;  // in that image
  };
  Scenario scenario_;
  int drones_;
  std::vector<Vec3> launches_;
  double time_ = 0.0;
  std::optional<msg::MissionState> mission_;
  std::map<int, msg::DroneState> states_;
  std::optional<msg::Plan> plan_;
  std::uint64_t plans_ = 0;
  std::optional<msg::TimedPoints> forecast_;
  std::map<int, msg::TimedPoints> trajectories_;
  std::optional<int> live_camera_;
  double live_score_ = 0.0, live_since_ = 0.0;
  std::uint64_t cuts_ = 0;
  std::optional<std::pair<int, std::uint32_t>> last_cut_;  // planner, counter
  std::optional<msg::PlannerSettings> settings_;
  std::map<int, Camera> cameras_;
  std::optional<ReplayPosition> replay_;
  std::deque<LogEntry> log_;
};

}  // namespace cinemesh::ground
