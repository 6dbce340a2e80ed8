#pragma once
/// @file
/// Scenario files: the world, its obstacles, the actor's script, the drones and
/// the planner parameters. YAML, validated on load; the format is documented in
/// `scenarios/README.md`.

#include "cinemesh/common/director_config.hpp"
#include "cinemesh/common/geodesy.hpp"
#include "cinemesh/common/obstacles.hpp"
#include "cinemesh/common/planner_config.hpp"

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace cinemesh {

/// An invalid scenario or config file. what() reads "FILE:LINE:COL: KEY: REASON".
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, std::string key, std::string reason, int line = -1, int column = -1);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::string key_;
  std::string reason_;
};

/// The volume the world occupies and how finely it is rasterized.
struct WorldSpec {
  AlignedBox bounds{Vec3(-20.0, -20.0, 0.0), Vec3(20.0, 20.0, 12.0)};
  double resolution = 0.25;  ///< Voxel edge [m].
  double ceiling = 1e9;      ///< The flight ceiling [m] (world.ceiling; default: the bounds' top): enforced onboard.
  GeoOrigin origin;          ///< The GPS point at ENU (0, 0, 0) (world.origin): where the shoot is on Earth.
};

/// One leg of a scripted walk.
struct ActorLeg {
  Vec2 to = Vec2::Zero();  ///< Where the leg ends (ground plane) [m].
  double speed = 1.4;      ///< Walking speed on the leg [m/s].
  double pause = 0.0;      ///< Time standing still at the end of the leg [s].
};

/// Seeded random running with abrupt turns, like a soccer player.
struct ErraticSpec {
  std::uint64_t seed = 1;
  double min_speed = 1.0, max_speed = 5.0;        ///< [m/s]
  double min_interval = 0.8, max_interval = 3.0;  ///< Time between abrupt turns [s].
  Vec2 region_min{-15.0, -10.0};                  ///< The actor stays inside this rectangle.
  Vec2 region_max{15.0, 10.0};
};

/// The actor: a person of given height, walking a script or moving erratically.
struct ActorSpec {
  enum class Mode { Script, Erratic };
  Mode mode = Mode::Script;
  double height = 1.8;            ///< [m]; the planner centres its lattice at half this height.
  double radius = 0.3;            ///< [m]
  Vec2 start = Vec2::Zero();      ///< Start position on the ground [m].
  double start_heading = 0.0;     ///< [rad], ENU yaw; used until the actor first moves.
  std::vector<ActorLeg> path;     ///< Script mode: the legs, walked in order.
  ErraticSpec erratic;            ///< Erratic mode parameters.
};

/// The drones' flight limits and response (Parrot Bebop 2 defaults). The limits are
/// the Bebop's piloting settings, within the ranges its controller may set.
struct DroneDynamicsSpec {
  double max_tilt = deg_to_rad(20.0);            ///< [rad], 5-30 deg: PCMD roll/pitch 100 %.
  double max_vertical_speed = 1.5;               ///< [m/s], 0.5-2.5: PCMD gaz 100 %.
  double max_rotation_speed = deg_to_rad(100.0); ///< [rad/s], 10-200 deg/s: PCMD yaw 100 %.
  double drag = 0.35;                            ///< Linear drag [1/s].
  double attitude_time_constant = 0.15;          ///< Tilt response lag [s].
  double vertical_time_constant = 0.25;          ///< Climb-rate response lag [s].
};

/// The drone team.
///
/// Each drone takes off from the ground under its start, (x, y, 0), and climbs straight up
/// to it. parse_scenario refuses a listed start that lies outside world.bounds, below the
/// ground or below planner.min_altitude, within the actor's radius + 1 m of her start
/// (horizontally: she stands there), within a drone's body radius (0.25 m) of an obstacle
/// (at the start, at the take-off spot or anywhere on the climb between them), or less
/// than 2 m from another listed start.
struct DronesSpec {
  int count = 3;             ///< Drones flying by default.
  std::vector<Vec3> starts;  ///< Hover positions after take-off; may be fewer than the drones flown.
  DroneDynamicsSpec dynamics;
};

/// The drones' cameras as they stream (camera.frame_rate).
struct CameraSpec {
  double frame_rate = 15.0;  ///< Frames per second: the bench's 15, or a Bebop 2's 24, 25 or 30.
};

/// A whole scenario.
struct Scenario {
  std::string name;
  std::string description;
  std::string source;       ///< File it was read from (for messages).
  WorldSpec world;
  std::vector<Obstacle> obstacles;
  ActorSpec actor;
  /// Other people walking about (scripted like her): the bench renders them; no planner
  /// knows of them, and the cameras must not take one for her.
  std::vector<ActorSpec> bystanders;
  DronesSpec drones;
  PlannerConfig planner;
  DirectorConfig director;  ///< The live cut's shot lengths and score time constants.
  CameraSpec camera;
  double duration = 0.0;    ///< Length of the shoot [s]; defaults to the end of the actor's script.
};

/// The largest scenario file load_scenario reads [bytes]: 16 MiB, far above any world's
/// (the shipped ones are under 4 KiB), so that a wrong path (a device, a log) is refused
/// before it is read.
inline constexpr std::uintmax_t kMaxScenarioFileBytes = std::uintmax_t{16} * 1024 * 1024;

/// Reads and validates a scenario file: a regular file of at most kMaxScenarioFileBytes,
/// no key given twice in one mapping. Throws ScenarioError naming file, key and reason.
Scenario load_scenario(const std::filesystem::path& file);

/// A scenario given as a path, or as the name of a shipped one ("suburban"): shipped
/// scenarios are looked up beside an installed executable (bin/../share/cinemesh/scenarios),
/// else in the source tree. Throws std::runtime_error naming what was looked for.
std::filesystem::path resolve_scenario(const std::string& name_or_path);

/// A file or folder the project ships: @p installed under share/cinemesh beside an installed
/// executable (bin/../share/cinemesh, as `cmake --install` lays it out), else @p in_source_tree.
std::filesystem::path shipped_path(const std::filesystem::path& installed, const std::filesystem::path& in_source_tree);

/// Parses scenario YAML text; @p source names it in errors.
Scenario parse_scenario(const std::string& yaml_text, const std::string& source);

/// Start positions for @p count drones: the scenario's list, then further ones spaced on a
/// ring of 6 m around the actor's start at 3 m height (planner.min_altitude if higher), in the
/// order the list leaves off. A further start obeys the rules of DronesSpec and keeps 3 m from
/// every other start where the world has room (2 m at least).
/// @throws ScenarioError (key `drones.start`) naming the drone, its point and what is in the
///   way when a further drone finds no start that obeys the rules.
std::vector<Vec3> drone_start_positions(const Scenario& scenario, int count);

}  // namespace cinemesh
