#pragma once
/// @file
/// The DDS messages as plain C++ values, and the gate every received sample
/// passes: a sample with a non-finite number, an out-of-range id, too many or too
/// few points, a bad time step or a stale stamp is rejected with the reason, and
/// counted; it never reaches a planner. Outgoing values become idlc's C structs
/// through small owning holders (the C structs point into their buffers).

#include "cinemesh/common/actor_ray.hpp"
#include "cinemesh/common/geometry.hpp"
#include "cinemesh/common/mission.hpp"
#include "cinemesh/common/shot_settings.hpp"
#include "cinemesh_messages.h"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cinemesh::msg {

/// What a receiver accepts.
struct Limits {
  int max_drones = 16;                 ///< Drone ids are 0..max_drones-1.
  double max_age = 2.0;                ///< Stamps older than this (against the receiver's clock) are stale [s].
  double max_future = 0.5;             ///< Stamps this far ahead of the receiver's clock are rejected [s].
  double max_coordinate = 10000.0;     ///< |x|, |y|, |z| bound [m]: anything beyond is garbage.
};

struct DroneState {
  int drone = 0;
  double stamp = 0.0;
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  double yaw = 0.0;
  int flying_state = 0;
  int battery_percent = 0;
  int failsafe = 0;  ///< FailsafeMode: 0 nominal, 1 last shot, 2 hold, 3 land, 4 link lost.
  bool position_fix = false;  ///< The Bebop reports a known GPS position.
};

/// One camera's sighting of the actor (see the IDL's ActorObservation).
struct ActorObservation {
  int drone = 0;
  double stamp = 0.0;
  double frame_stamp = -1.0;  ///< Negative: no frame yet.
  bool seen = false;
  ActorRay ray;               ///< Only when seen (its confidence the detection's).
  double wall_stamp = 0.0;
  double quality = 0.0;        ///< That frame as a shot for the director, 0..1 (0: she is not in it).
  double clear_ahead_s = -1.0; ///< How long no other drone is foreseen in the frame [s]; negative: none is.
  int shot_type = -1;          ///< The frame's shot type (master/director.hpp ShotType::code); -1: unknown.
};

/// The shot type codes on the wire: -1 (unknown) .. kLastShotType (master/director.hpp ShotType::code).
inline constexpr int kLastShotType = 11;

/// The highest cut reason on the wire (master/director.hpp CutReason::DroneInShot).
inline constexpr int kLastCutReason = 7;

/// The director's cut (see the IDL's DirectorCut): a new shot, ending the one before.
struct DirectorCut {
  int planner = 0;             ///< Who cut: 0 the master, 1 + i the standby planner on drone i.
  std::uint32_t counter = 0;   ///< The writing tick + 1.
  double stamp = 0.0;          ///< When the new shot starts.
  int camera = -1;             ///< Live from the stamp; -1: the film is over.
  double score = 0.0;          ///< The new shot's quality at the cut.
  int shot_type = -1;          ///< The new shot's type (-1: unknown).
  int reason = 0;              ///< Why the shot before ended (master/director.hpp CutReason; 0: none was).
  double ended_score = 0.0;    ///< The shot before: its mean quality.
  bool ended_pinned = false;   ///< The shot before: the operator kept it live.
};

struct Plan {
  int master = 0;   ///< The plan stream (always 0: every planner writes the same instance).
  int planner = 0;  ///< Who planned it: 0 the master, 1 + i the standby planner on drone i.
  std::uint32_t counter = 0;
  double stamp = 0.0;
  double step_dt = 2.0;
  double total_cost = 0.0;
  std::map<int, std::vector<Vec3>> drones;  ///< Each drone's waypoints, one per step from the stamp.
  double wall_stamp = 0.0;                  ///< Wall clock when planned (Unix s), for latency figures.
  std::uint32_t settings_version = 0;       ///< The PlannerSettings it was planned with.
};

/// What the ground station's operator wants (see the IDL's OperatorSettings).
struct OperatorSettings {
  std::uint32_t counter = 0;  ///< Increases by one per change.
  std::string operator_name;
  ShotSettings settings;
  double wall_stamp = 0.0;
};

/// The settings the planners plan with (see the IDL's PlannerSettings).
struct PlannerSettings {
  int planner = 0;                     ///< 0 the master, 1 + i drone i's standby.
  std::uint32_t version = 1;           ///< 1 the scenario's; one more per change applied.
  std::uint32_t operator_counter = 0;  ///< The OperatorSettings applied (0: none yet).
  std::string changed_by;
  ShotSettings settings;
  double stamp = 0.0;
};

/// One operator command and what the mission did with it (see the IDL's MissionCommandRecord).
struct MissionRecord {
  std::uint32_t id = 0;
  MissionCommandKind command = MissionCommandKind::LandAll;
  int drone = -1;
  std::string sender;
  bool accepted = false;
  std::string outcome;
  double stamp = 0.0;
};

/// The mission as the strongest planner has it (see the IDL's MissionState).
struct MissionState {
  int planner = 0;  ///< 0 the master, 1 + i drone i's standby.
  std::uint32_t counter = 0;
  double stamp = 0.0;
  MissionPhase phase = MissionPhase::Preflight;
  double phase_start = 0.0;
  std::string phase_reason;  ///< Why the mission entered the phase.
  int phase_decided_by = 0;  ///< Who put it in the phase (as #planner); a standby following passes the master's on.
  std::optional<double> shoot_start;
  double shoot_duration = 0.0;
  bool shoot_armed = false;  ///< The shoot starts once every drone is at its start.
  std::vector<DroneOrder> orders;
  bool go = false;
  std::string no_go;
  std::vector<MissionRecord> commands;  ///< The newest (at most kMaxMissionRecords).
  ActorSelection selection;
  double wall_stamp = 0.0;
};
inline constexpr std::size_t kMaxMissionRecords = 8;

/// An operator's command to the mission (see the IDL's MissionCommand).
struct MissionCommand {
  std::uint32_t id = 0;
  MissionCommandKind command = MissionCommandKind::LandAll;
  int drone = -1;
  std::string sender;
  double wall_stamp = 0.0;
  int person = -1;          ///< Select: the drone's track id under the click (-1: none known).
  double x = 0.0, y = 0.0;  ///< Select: the click in the drone's camera image [px].
};

/// The planner's name as logs and the mission log print it: "master", "standby-I".
std::string planner_name(int planner);

/// The planner a name of planner_name() names (nullopt: no planner's name).
std::optional<int> planner_named(std::string_view name);

/// The largest CameraImage (the IDL's bound) [bytes].
inline constexpr std::size_t kMaxCameraImageBytes = 131072;

/// The most people a CameraImage carries (the IDL's bound).
inline constexpr std::size_t kMaxCameraPeople = 16;

/// A person in a camera frame, as the drone's tracker follows her (see the IDL's PersonBox).
struct PersonBox {
  int id = 0;  ///< The drone's track id.
  double x = 0.0, y = 0.0, width = 0.0, height = 0.0;  ///< [px of the frame]
  bool actor = false;  ///< The one the drone takes for the actor.
};

/// A drone's camera frame (JPEG) for the ground station, with the people in it.
struct CameraImage {
  int drone = 0;
  double stamp = 0.0;
  std::vector<std::uint8_t> jpeg;
  std::vector<PersonBox> people;  ///< At most kMaxCameraPeople.
};

/// A trajectory or a forecast: points every dt from the stamp.
struct TimedPoints {
  int id = 0;  ///< The drone (trajectories) or the source camera, -1 for the master's fusion (forecasts).
  std::uint32_t counter = 0;  ///< Increases by one per sample of this id.
  double stamp = 0.0;
  double dt = 0.5;
  double heading = 0.0;  ///< Forecasts only.
  std::vector<Vec3> points;
  double wall_stamp = 0.0;  ///< Wall clock when written (Unix s; a forecast's: its observation), for latency figures.
  int seen_by = -1;  ///< Forecasts only: cameras that saw her in the newest frames fused (-1: from the script).
};

/// The wall clock as Unix seconds: what wall_stamp fields hold. Only latency figures
/// compare it across processes (on one machine, or NTP-synchronized ones).
double wall_seconds();

/// Conversions from received samples: the value, or nothing with @p why set.
std::optional<DroneState> accept(const cinemesh_msg_DroneState& m, double now, const Limits& limits, std::string& why);
std::optional<ActorObservation> accept(const cinemesh_msg_ActorObservation& m, double now, const Limits& limits,
                                       std::string& why);
/// A cut of a film with at most limits.max_drones cameras: camera -1..max_drones-1,
/// scores in [0, 1], a reason 0..kLastCutReason, a planner 0..max_drones; of any age.
std::optional<DirectorCut> accept(const cinemesh_msg_DirectorCut& m, const Limits& limits, std::string& why);
std::optional<Plan> accept(const cinemesh_msg_Plan& m, double now, const Limits& limits, std::string& why);
std::optional<TimedPoints> accept(const cinemesh_msg_ExpectedTrajectory& m, double now, const Limits& limits,
                                  std::string& why);
std::optional<TimedPoints> accept(const cinemesh_msg_ActorForecast& m, double now, const Limits& limits,
                                  std::string& why);
/// The operator's and the planners' settings carry no simulated stamp to gate: their
/// numbers and names are checked (check_shot_settings() then checks them against the team).
std::optional<OperatorSettings> accept(const cinemesh_msg_OperatorSettings& m, std::string& why);
std::optional<PlannerSettings> accept(const cinemesh_msg_PlannerSettings& m, std::string& why);
/// The mission's state and commands carry no stamp to gate against a receiver's clock (the
/// CLI has none): their numbers, names and enumerations are checked.
std::optional<MissionState> accept(const cinemesh_msg_MissionState& m, std::string& why);
std::optional<MissionCommand> accept(const cinemesh_msg_MissionCommand& m, std::string& why);
/// A camera image must be a JPEG (it starts with the JPEG start-of-image marker).
std::optional<CameraImage> accept(const cinemesh_msg_CameraImage& m, double now, const Limits& limits, std::string& why);

/// Counts rejected samples by topic and reason, for logs and status.
class Rejections {
 public:
  /// Counts a rejected sample under "topic: reason", the reason's numbers written N (so
  /// that "stamp 3.1 s in the future" and "stamp 2.9 s ..." are one kind).
  void add(const std::string& topic, const std::string& reason);
  std::uint64_t total() const { return total_; }
  /// By "topic: kind of reason".
  const std::map<std::string, std::uint64_t>& counts() const { return counts_; }
  /// The first full reason of each kind, for the log.
  const std::map<std::string, std::string>& examples() const { return examples_; }
  /// By topic.
  const std::map<std::string, std::uint64_t>& by_topic() const { return by_topic_; }

 private:
  std::map<std::string, std::uint64_t> counts_, by_topic_;
  std::map<std::string, std::string> examples_;
  std::uint64_t total_ = 0;
};

/// Outgoing samples: each holder owns the buffers its C struct points into.
cinemesh_msg_DroneState to_message(const DroneState& value);
cinemesh_msg_ActorObservation to_message(const ActorObservation& value);
cinemesh_msg_DirectorCut to_message(const DirectorCut& value);
cinemesh_msg_OperatorSettings to_message(const OperatorSettings& value);
cinemesh_msg_PlannerSettings to_message(const PlannerSettings& value);
cinemesh_msg_MissionCommand to_message(const MissionCommand& value);
/// The C struct points into @p value's bytes: keep @p value alive while it is written.

class PlanMessage {
 public:
  explicit PlanMessage(const Plan& plan);
  PlanMessage(const PlanMessage&) = delete;
  PlanMessage& operator=(const PlanMessage&) = delete;
  const cinemesh_msg_Plan& get() const { return message_; }

 private:
  std::vector<std::vector<cinemesh_msg_Vector3>> points_;
  std::vector<cinemesh_msg_DroneWaypoints> drones_;
  cinemesh_msg_Plan message_{};
};

class CameraImageMessage {
 public:
  explicit CameraImageMessage(const CameraImage& v);
  CameraImageMessage(const CameraImageMessage&) = delete;
  CameraImageMessage& operator=(const CameraImageMessage&) = delete;
  const cinemesh_msg_CameraImage& get() const { return message_; }

 private:
  std::vector<cinemesh_msg_PersonBox> people_;
  cinemesh_msg_CameraImage message_{};
};

class MissionStateMessage {
 public:
  explicit MissionStateMessage(const MissionState& v);
  MissionStateMessage(const MissionStateMessage&) = delete;
  MissionStateMessage& operator=(const MissionStateMessage&) = delete;
  const cinemesh_msg_MissionState& get() const { return message_; }

 private:
  std::vector<std::int32_t> orders_;
  std::vector<cinemesh_msg_MissionCommandRecord> records_;
  cinemesh_msg_MissionState message_{};
};

class TrajectoryMessage {
 public:
  explicit TrajectoryMessage(const TimedPoints& trajectory);
  TrajectoryMessage(const TrajectoryMessage&) = delete;
  TrajectoryMessage& operator=(const TrajectoryMessage&) = delete;
  const cinemesh_msg_ExpectedTrajectory& get() const { return message_; }

 private:
  std::vector<cinemesh_msg_Vector3> points_;
  cinemesh_msg_ExpectedTrajectory message_{};
};

class ForecastMessage {
 public:
  explicit ForecastMessage(const TimedPoints& forecast);
  ForecastMessage(const ForecastMessage&) = delete;
  ForecastMessage& operator=(const ForecastMessage&) = delete;
  const cinemesh_msg_ActorForecast& get() const { return message_; }

 private:
  std::vector<cinemesh_msg_Vector3> points_;
  cinemesh_msg_ActorForecast message_{};
};

}  // namespace cinemesh::msg
