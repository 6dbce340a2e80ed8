#pragma once
/// @file
/// The mission controller: the flight's timeline, decided from the drones' own reports
/// (DroneState) and the clock, and the operator's commands. It runs in the master and,
/// following the master's decisions, in every standby planner, so that a standby that
/// takes over goes on in the phase the master left. Plain inputs and outputs: the
/// master node adapts it to DDS, the in-process flight calls it directly.
///
/// preflight --takeoff (go)--> takeoff --(all up)--> climb --(shoot, then all at the starts)--> shoot
///   <--shoot-- hold <--hold--   shoot --(script over, stop)--> return --(above home)--> land --> done
/// land-all goes to land from any phase in the air; land I / emergency I order one drone;
/// select I picks the actor in drone I's camera image (any phase but done).

#include "cinemesh/common/geometry.hpp"
#include "cinemesh/common/mission.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace cinemesh {

/// What the controller is told about its flight.
struct MissionConfig {
  std::vector<Vec3> starts;         ///< Each drone's hover position before the shoot (and after the return).
  double shoot_duration = 60.0;     ///< Seconds of shoot (the actor's script) before the return.
  int min_battery_percent = 30;     ///< Preflight: every battery at least this full.
  bool automatic = false;           ///< Take off at go and shoot once at the starts (a rehearsal, the bench's runs).
  double phase_timeout = 20.0;      ///< A take-off, climb or landing that takes longer is cut short [s].
  double return_timeout = 60.0;     ///< Likewise the return (it climbs over the obstacles) [s].
  double at_start_tolerance = 0.5;  ///< A drone this close to its start is there [m] (horizontally).
  double above_home_tolerance = 1.5;  ///< The return ends with every drone over its take-off spot, this near its start's height [m].
  double preflight_timeout = 0.0;   ///< No take-off for this long ends the mission on the ground [s]; 0: wait.
};

/// One drone as its onboard node reports it (DroneState), as fresh as the master has it.
struct DroneReport {
  bool reporting = false;  ///< A state came within the lease: the node is on DDS and its Bebop answers.
  Vec3 position = Vec3::Zero();
  int flying_state = 0;    ///< ARSDK3 FlyingState (0 landed, 2 hovering, 3 flying, 5 emergency, ...).
  int battery_percent = 0;
  bool position_fix = false;
};

/// Everything the controller decides from, once per tick.
struct MissionInputs {
  double time = 0.0;                 ///< The mission clock [s].
  std::vector<DroneReport> drones;   ///< One per drone of the team, in order.
  bool actor_seen = false;           ///< A camera sees her now (or her position was given).
};

/// One go/no-go check of the preflight.
struct PreflightCheck {
  std::string name;    ///< "drones reporting", "position fix", "battery", "home recorded", "actor seen".
  bool ok = false;
  std::string detail;  ///< What failed ("drone 1 at 12 % (needs 30 %)"); empty when ok.
};

/// An operator's command as it arrived.
struct MissionCommand {
  std::uint32_t id = 0;  ///< The sender's number for it, echoed in the command log.
  MissionCommandKind kind = MissionCommandKind::LandAll;
  int drone = -1;        ///< For land, emergency and select.
  std::string sender;    ///< Who sent it (the operator's name, or the identity).
  int person = -1;          ///< Select: the drone's track id under the click (-1: none known).
  double x = 0.0, y = 0.0;  ///< Select: the click in the drone's camera image [px].
};

/// A command and what the mission did with it.
struct CommandRecord {
  MissionCommand command;
  double time = 0.0;
  bool accepted = false;
  std::string outcome;  ///< What it did, or why it was refused.
};

/// A phase as it began: when, who decided it, why.
struct PhaseChange {
  MissionPhase phase = MissionPhase::Preflight;
  double time = 0.0;
  std::string decided_by;  ///< The planner's name ("master", "standby-1").
  std::string reason;
};

/// What a standby takes over from the strongest planner's published state.
struct MissionSnapshot {
  MissionPhase phase = MissionPhase::Preflight;
  double phase_start = 0.0;
  std::optional<double> shoot_start;
  std::vector<DroneOrder> orders;
  std::string decided_by;  ///< Who put the mission in the phase.
  std::string reason;      ///< Why, as the one who decided said.
  bool shoot_armed = false;
  ActorSelection selection;
};

class MissionController {
 public:
  /// @p name: who decides, in the log ("master", "standby-0").
  MissionController(MissionConfig config, std::string name);

  /// Moves the mission on from @p in; true when the phase changed.
  bool update(const MissionInputs& in);
  /// Carries out (or refuses, saying why) an operator's command; it is logged either way.
  CommandRecord command(const MissionCommand& command, const MissionInputs& in);
  /// Follows a stronger planner's decisions (a standby while the master lives).
  void adopt(const MissionSnapshot& snapshot, double time);

  /// The go/no-go checks now (homes as recorded so far).
  std::vector<PreflightCheck> preflight(const MissionInputs& in) const;
  /// Whether every check passes.
  static bool go(const std::vector<PreflightCheck>& checks);

  MissionPhase phase() const { return phase_; }
  double phase_start() const { return phase_start_; }
  /// When the shoot (the actor's script) started; nullopt before.
  std::optional<double> shoot_start() const { return shoot_start_; }
  /// Seconds into the shoot at @p time (0 before it).
  double shoot_time(double time) const;
  const std::vector<DroneOrder>& orders() const { return orders_; }
  /// The operator said shoot during the take-off or climb: it starts once every drone is at its start.
  bool shoot_armed() const { return shoot_armed_; }
  /// Whom the operator picked last (number 0: nobody yet; the scenario names her).
  const ActorSelection& selection() const { return selection_; }
  /// Drone @p i's take-off spot, once recorded (its first landed, fixed report).
  const std::optional<Vec3>& home(int i) const { return homes_[static_cast<std::size_t>(i)]; }
  const std::vector<PhaseChange>& phases() const { return phases_; }
  const std::vector<CommandRecord>& commands() const { return commands_; }
  /// Whether every drone landed (not cut short, not in emergency) at the end.
  bool all_landed() const { return all_landed_; }
  const MissionConfig& config() const { return config_; }

 private:
  void enter(MissionPhase next, double time, std::string reason);
  /// Why @p command cannot be carried out now; empty: it can.
  std::string refusal(const MissionCommand& command, const MissionInputs& in) const;
  bool every(const MissionInputs& in, bool (*test)(const DroneReport&, DroneOrder)) const;
  /// Every flying drone within at_start_tolerance of its start horizontally, @p height_tolerance vertically.
  bool at_starts(const MissionInputs& in, double height_tolerance) const;
  bool at_starts(const MissionInputs& in) const { return at_starts(in, config_.at_start_tolerance); }

  MissionConfig config_;
  std::string name_;
  MissionPhase phase_ = MissionPhase::Preflight;
  double phase_start_ = 0.0;
  std::optional<double> shoot_start_;
  std::vector<DroneOrder> orders_;
  std::vector<std::optional<Vec3>> homes_;
  std::vector<PhaseChange> phases_;
  std::vector<CommandRecord> commands_;
  bool all_landed_ = false;
  bool started_ = false;      ///< update() has run once.
  std::optional<double> go_since_;  ///< Automatic: when the preflight's go began (and has held since).
  bool shoot_armed_ = false;  ///< The operator said shoot during the climb: it starts once every drone is at its start.
  ActorSelection selection_;
};

}  // namespace cinemesh
