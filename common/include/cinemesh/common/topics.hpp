#pragma once
/// @file
/// The distributed flight's topics on one participant, each with its QoS
/// (docs/dds.md gives the table and the reasons). Every node makes one Topics and
/// the readers and writers it needs from it.

#include "cinemesh/common/dds.hpp"
#include "cinemesh/common/team.hpp"

#include <chrono>
#include <cstdint>
#include <thread>

namespace cinemesh::dds {

/// The topics' names (the permissions of `cinemesh keys init` name them too).
namespace topic {
inline constexpr const char* kClock = "cinemesh/clock";
inline constexpr const char* kTickDone = "cinemesh/tick_done";
inline constexpr const char* kActor = "cinemesh/actor";
inline constexpr const char* kDroneState = "cinemesh/drone_state";
inline constexpr const char* kActorObservation = "cinemesh/actor_observation";
inline constexpr const char* kPlan = "cinemesh/plan";
inline constexpr const char* kTrajectory = "cinemesh/trajectory";
inline constexpr const char* kHeartbeat = "cinemesh/heartbeat";
inline constexpr const char* kCut = "cinemesh/cut";
inline constexpr const char* kOperator = "cinemesh/operator";
inline constexpr const char* kSettings = "cinemesh/settings";
inline constexpr const char* kCamera = "cinemesh/camera";
inline constexpr const char* kMission = "cinemesh/mission";
inline constexpr const char* kMissionCommand = "cinemesh/mission_command";
inline constexpr const char* kTruth = "cinemesh/truth";
inline constexpr const char* kReplay = "cinemesh/replay";
inline constexpr const char* kReplayControl = "cinemesh/replay_control";
}  // namespace topic

/// Drone I writes its state, trajectory and actor observations in partition "drone-I" (with DDS Security,
/// its permissions allow no other), and every reader of them reads "drone-*" and
/// takes a sample only from the partition of the drone it names.
std::string drone_partition(int drone);
inline constexpr const char* kEveryDronePartition = "drone-*";

/// The partition of a team's topics, "team-NAME": the planners' plans, forecasts,
/// settings and mission, the operator's settings and commands, the director's cut and
/// the lock-step answers. A node reads and writes them in its team's partition only,
/// so another team's planner on the same domain never reaches it (nor competes for
/// ownership); with DDS Security the permissions allow these topics in "team-*" only.
std::string team_partition(const std::string& team);
inline constexpr const char* kEveryTeamPartition = "team-*";

/// The drone of a "drone-I" partition, or nullopt.
std::optional<int> partition_drone(const std::string& partition);

/// Whether a sample that says it is @p drone's came from a writer in that drone's
/// partition; sets @p why otherwise. @p writers caches the reader's writers.
bool from_drone_partition(int drone, WriterPartitions& writers, dds_entity_t reader, dds_instance_handle_t writer,
                          std::string& why);

/// How old (wall clock) a mission command may be when a planner takes it.
inline constexpr double kMissionCommandLifetime = 5.0;

/// TickDone's drone id for the master (onboard nodes use their drone index).
inline constexpr int kMasterTickId = -1;

/// Ownership strengths of the plan and forecast writers: the master's, and the base
/// of the standby planners' (drone I's standby writes kStandbyStrength - I).
inline constexpr int kMasterStrength = 100;
inline constexpr int kStandbyStrength = 50;

/// SimClock::published's count for a node the bench has lost: nobody waits for it
/// (the master plans without a lost drone; the others keep clear of its last
/// trajectory), until it answers again.
inline constexpr std::uint32_t kLostNode = 0xFFFFFFFFU;

/// SimClock::published's count for a node that did not answer the last tick (late, not
/// yet lost): nobody waits for what it would have written; it stays in the team.
inline constexpr std::uint32_t kLateNode = 0xFFFFFFFEU;

/// Whether the barrier waits for a node's samples: not for a lost or late one.
inline constexpr bool barrier_waits_for(std::uint32_t published) {
  return published != 0 && published != kLostNode && published != kLateNode;
}

/// How long a lock-step node waits for the samples the barrier names before going on
/// with the newest it has. A dead node does not hold it (its last samples arrived
/// before its last answer): only lost samples or a starved machine do. Shorter than
/// the bench takes to give up on a silent node (3 ticks of 1 s with faults), so a
/// sample lost for good costs a late tick, not the node.
inline constexpr std::chrono::seconds kBarrierTimeout{2};

/// How long lock-step waits for the Bebop link's datagrams that the other end says it
/// has sent (a datagram can lag a DDS sample on a busy machine).
inline constexpr std::chrono::milliseconds kLinkWait{50};

/// Lock-step across the Bebop link: @p drain()s until @p received() plus the datagrams
/// already given up on (@p lost) reach @p sent, or kLinkWait passes; those that never
/// came join @p lost, so each is waited for once.
template <typename Received, typename Drain>
void take_in_link(std::uint64_t sent, std::uint64_t& lost, Received received, Drain drain) {
  drain();
  const auto deadline = std::chrono::steady_clock::now() + kLinkWait;
  while (received() + lost < sent && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    drain();
  }
  if (received() + lost < sent) lost = sent - received();
}

/// @p identity's credentials in @p keys_dir, or nullopt (not secure) when @p keys_dir is empty.
inline std::optional<Credentials> credentials_in(const std::string& keys_dir, const std::string& identity) {
  if (keys_dir.empty()) return std::nullopt;
  return Credentials{keys_dir, identity};
}

struct Topics {
  /// The topics on a new participant, secure with @p credentials, for @p team (its
  /// topics' QoS carry team_partition(team)).
  explicit Topics(dds_domainid_t domain, const std::optional<Credentials>& credentials = std::nullopt,
                  const std::string& team = kDefaultTeam);

  Participant participant;
  /// Plans and the fused actor forecast use exclusive ownership (strength 0 here): a
  /// planner writes them with a copy of the QoS given its strength.
  /// state_qos and trajectory_qos are the topics'; a drone's writers add its partition,
  /// readers kEveryDronePartition.
  /// observation_qos is like state_qos (a drone's partition).
  /// settings_qos and cut_qos are exclusive like plan_qos; camera_qos is a drone's, like state_qos.
  /// tick_qos, actor_qos, plan_qos, cut_qos, operator_qos, settings_qos, mission_qos
  /// and command_qos are in the team's partition.
  Qos clock_qos, tick_qos, actor_qos, state_qos, observation_qos, plan_qos, trajectory_qos, heartbeat_qos, cut_qos,
      operator_qos, settings_qos, camera_qos, mission_qos, command_qos, truth_qos, replay_qos, replay_control_qos;
  Topic<cinemesh_msg_SimClock> clock;
  Topic<cinemesh_msg_TickDone> tick_done;
  Topic<cinemesh_msg_ActorForecast> actor;
  Topic<cinemesh_msg_DroneState> drone_state;
  Topic<cinemesh_msg_ActorObservation> observation;
  Topic<cinemesh_msg_Plan> plan;
  Topic<cinemesh_msg_ExpectedTrajectory> trajectory;
  Topic<cinemesh_msg_Heartbeat> heartbeat;
  /// The director's live camera: state, so transient local (a late joiner gets the current one).
  Topic<cinemesh_msg_DirectorCut> cut;
  /// The ground station's operator settings: state (the whole of it per sample), transient local.
  Topic<cinemesh_msg_OperatorSettings> operator_settings;
  /// The settings the strongest planner plans with: state, transient local, exclusive ownership.
  Topic<cinemesh_msg_PlannerSettings> settings;
  /// Each drone's newest camera frame, best effort (a lost one is replaced within a second).
  Topic<cinemesh_msg_CameraImage> camera;
  /// The mission as the strongest planner has it: state, transient local, exclusive ownership
  /// (a planner writes it with mission_qos given its strength).
  Topic<cinemesh_msg_MissionState> mission;
  /// The operator's commands: reliable and transient local, so that a planner matched a moment
  /// after the command was written still gets it; planners take only commands younger than
  /// kMissionCommandLifetime (a command is for the mission now, not for a planner that restarts later).
  Topic<cinemesh_msg_MissionCommand> mission_command;
  /// The bench's ground truth, for recordings (no node reads it): reliable, transient local (a recorder matched a
  /// moment after the first tick still gets it).
  Topic<cinemesh_msg_BenchTruth> truth;
  /// A replay's position (`cinemesh replay`), in the replayed team's partition: state, transient local.
  Topic<cinemesh_msg_ReplayStatus> replay;
  /// The ground station's steering of a replay: state (the whole of it per sample), transient local.
  Topic<cinemesh_msg_ReplayControl> replay_control;
};

}  // namespace cinemesh::dds
