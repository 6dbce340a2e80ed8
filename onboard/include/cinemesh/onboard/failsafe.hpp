#pragma once
/// @file
/// What the onboard process does when its inputs fail, and the last check on every
/// command it sends. After the escalation the trusted autopilots use (PX4's
/// COM_OF_LOSS_T and NAV_DLL_ACT, the MRS UAV system's failsafes): a lost plan
/// first lets the drone finish the shot it has, then hold facing the actor, then
/// land; a silent autopilot link leaves only hover commands (and the Bebop brakes
/// to a hover by itself when PCMD stops: 0.5 s in the emulator).

#include "cinemesh/common/geometry.hpp"
#include "cinemesh/common/scenario.hpp"
#include "cinemesh/onboard/autopilot.hpp"
#include "cinemesh/onboard/flight_controller.hpp"

#include <map>
#include <string>
#include <vector>

namespace cinemesh {

/// The failsafe's named timeouts [s].
struct FailsafeConfig {
  double plan_loss_s = 1.0;       ///< No new plan for this long: the plan is lost (5 plans a second are due).
  double land_after_s = 15.0;     ///< No new plan for this long: land where it is.
  double telemetry_loss_s = 1.0;  ///< No telemetry from the autopilot for this long: the link is lost.
};

enum class FailsafeMode {
  Nominal,   ///< Flying the master's fresh plans.
  LastShot,  ///< Plan lost: flying the last shot while it lasts.
  Hold,      ///< The last shot is over: holding position, facing the actor.
  Land,      ///< Lost for land_after_s: landing (final for this flight).
  LinkLost,  ///< The autopilot is silent: hover commands only, until it answers again.
};

const char* to_string(FailsafeMode mode);

/// What the failsafe looks at, at one tick (times on the caller's clock [s]).
struct FailsafeInputs {
  double now = 0.0;
  double last_plan = 0.0;       ///< When the newest plan arrived (the shoot's start before any).
  double shot_end = 0.0;        ///< Where the newest plan's waypoints end.
  double last_telemetry = 0.0;  ///< When the autopilot last reported.
};

/// The failsafe state machine; update() once per control tick while filming.
class Failsafe {
 public:
  explicit Failsafe(FailsafeConfig config = {}) : config_(config) {}

  /// The mode for @p in. Every change of mode is kept, with its reason.
  FailsafeMode update(const FailsafeInputs& in);
  FailsafeMode mode() const { return mode_; }

  struct Transition {
    double at = 0.0;
    FailsafeMode to = FailsafeMode::Nominal;
    std::string reason;
  };
  const std::vector<Transition>& transitions() const { return transitions_; }

 private:
  FailsafeConfig config_;
  FailsafeMode mode_ = FailsafeMode::Nominal;
  std::vector<Transition> transitions_;
};

/// The envelope every piloting command must keep the drone in.
struct CommandLimits {
  AlignedBox geofence;           ///< The drone stays inside this box [m] (its z range: floor and ceiling).
  double fence_margin = 1.0;     ///< Commands towards a face closer than this are cut [m].
  double max_speed = 6.0;        ///< Above this horizontal speed, commands may only slow the drone [m/s].
  int max_tilt_percent = 100;    ///< Roll and pitch are clamped to this % of the Bebop's max tilt.
};

/// The envelope of a shoot in @p world: its bounds, from 0.5 m over the ground to 0.5 m
/// under its top or its ceiling, whichever is lower.
CommandLimits command_limits_for(const WorldSpec& world);

/// Where shots are flown inside @p limits: the geofence less its margin on every side
/// (the guard cuts commands within the margin), so that a drone told to leave holds inside.
AlignedBox flight_box(const CommandLimits& limits);

/// Why the guard changed commands, by kind, for logs and reports.
using GuardCounts = std::map<std::string, std::uint64_t>;

/// @p wanted, made safe for a drone in @p state: a non-finite estimate gives a hover
/// command; a command towards a geofence face (or below the floor, above the
/// ceiling) within the margin loses that part; above max_speed it loses the part
/// that speeds the drone up; tilt is clamped. Each change is counted in @p counts.
PilotingCommand guard_command(const PilotingCommand& wanted, const DroneEstimate& state, const CommandLimits& limits,
                              GuardCounts& counts);

}  // namespace cinemesh
