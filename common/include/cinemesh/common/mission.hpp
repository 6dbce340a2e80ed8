#pragma once
/// @file
/// The mission's vocabulary, shared by every node: its phases, the operator's
/// commands and what the mission orders one drone to do. The mission controller
/// (master/mission_controller.hpp) decides; the onboard nodes carry it out; the
/// bench only watches (it starts the actor's walk when the shoot starts).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace cinemesh {

/// The mission's phases, in the order a flight goes through them (the numbers travel in
/// MissionState::phase).
enum class MissionPhase {
  Preflight = 0,  ///< On the ground: the go/no-go checks run; take-off waits for go (and the operator).
  TakeOff = 1,    ///< Every drone takes off.
  Climb = 2,      ///< Every drone flies to its start position and waits there for the shoot.
  Shoot = 3,      ///< The actor's script runs; the planners plan, the drones film.
  Hold = 4,       ///< Every drone hovers where it is (the shoot command resumes); the shoot's clock runs on, as the actor does.
  Return = 5,     ///< Every drone flies back above its take-off spot.
  Land = 6,       ///< Every drone lands where it is.
  Done = 7,       ///< Every drone is on the ground: the processes end.
};
inline constexpr int kMissionPhaseCount = 8;

/// A phase's name as logs, metrics.json and the console print it ("takeoff").
const char* to_string(MissionPhase phase);
/// The phase with this number, or nullopt.
std::optional<MissionPhase> mission_phase_of(int number);
/// Whether the drones are meant to be in the air in this phase.
bool airborne(MissionPhase phase);

/// What an operator can ask of the mission (MissionCommand::command).
enum class MissionCommandKind {
  TakeOff = 0,    ///< Preflight: take off (refused unless every preflight check passes).
  Shoot = 1,      ///< Take-off or climb: start the shoot once every drone is at its start; hold: resume it.
  Stop = 2,       ///< Shoot or Hold: end the shoot: return, then land.
  Hold = 3,       ///< Shoot: every drone hovers where it is.
  LandAll = 4,    ///< Any phase in the air: every drone lands where it is, now.
  Land = 5,       ///< One drone (MissionCommand::drone) lands where it is; the others go on.
  Emergency = 6,  ///< One drone's motors stop at once (it falls): the last resort.
  Select = 7,     ///< Any phase but done: the person under a click in one drone's camera image is the actor.
};
inline constexpr int kMissionCommandCount = 8;

/// A command's name as `cinemesh mission` takes it ("land-all").
const char* to_string(MissionCommandKind kind);
/// The command named @p name, or nullopt.
std::optional<MissionCommandKind> mission_command_named(std::string_view name);
/// The command with this number, or nullopt.
std::optional<MissionCommandKind> mission_command_of(int number);
/// Whether the command names one drone (land, emergency, select).
bool names_a_drone(MissionCommandKind kind);

/// What the mission orders one drone beyond its phase (MissionState::orders).
enum class DroneOrder {
  Fly = 0,        ///< Follow the mission's phase.
  Land = 1,       ///< Land where it is and stay down.
  Emergency = 2,  ///< Stop the motors.
};

const char* to_string(DroneOrder order);

/// The person the operator picked as the actor, by clicking on her in a drone's camera
/// image (MissionState::selection): that drone's tracker takes her, and the master's
/// fusion starts again from its sightings.
struct ActorSelection {
  std::uint32_t number = 0;  ///< Selections accepted so far; 0: none yet.
  int drone = -1;            ///< Whose camera image was clicked.
  int person = -1;           ///< That drone's track id under the click; -1: none known.
  double x = 0.0, y = 0.0;   ///< The click, in that image's pixels.
  double stamp = 0.0;        ///< The mission clock when it was accepted.
  bool operator==(const ActorSelection&) const = default;
};
std::optional<DroneOrder> drone_order_of(int number);

}  // namespace cinemesh
