#include "cinemesh/common/topics.hpp"

namespace cinemesh::dds {
namespace {

using std::chrono::milliseconds;

// Writers of the samples the lock-step barrier names keep a few, and so do the clock and
// the nodes' answers to it: a lost packet is resent from the writer's history, which a
// newer sample must not have overwritten, and a reader a few ticks behind (the flight
// recorder on a loaded machine) still gets every tick. Their readers take them all and
// use the newest.
// The streams a drone or the master writes every tick (states, sightings, forecasts) are
// transient local too: a reader matched a moment after a writer's first sample (the
// flight recorder, at a drone's first tick) still gets it.
constexpr int kBarrierHistory = 4;

}  // namespace

std::string drone_partition(int drone) { return "drone-" + std::to_string(drone); }

std::string team_partition(const std::string& team) { return "team-" + team; }

std::optional<int> partition_drone(const std::string& partition) {
  const std::string prefix = "drone-";
  if (partition.rfind(prefix, 0) != 0) return std::nullopt;
  const std::string digits = partition.substr(prefix.size());
  if (digits.empty() || digits.size() > 2 || digits.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  return std::stoi(digits);
}

bool from_drone_partition(int drone, WriterPartitions& writers, dds_entity_t reader, dds_instance_handle_t writer,
                          std::string& why) {
  const std::optional<std::string> partition = writers.of(reader, writer);
  if (!partition) {
    why = "writer unknown to the reader";
    return false;
  }
  if (partition_drone(*partition) != drone) {
    why = "drone id does not match its writer's partition '" + *partition + "'";
    return false;
  }
  return true;
}

Topics::Topics(dds_domainid_t domain, const std::optional<Credentials>& credentials, const std::string& team)
    : participant(domain, credentials),
      clock(participant, topic::kClock, clock_qos.reliable().transient_local().keep_last(kBarrierHistory).liveliness_automatic(milliseconds(1000))),
      tick_done(participant, topic::kTickDone,
                tick_qos.reliable().transient_local().keep_last(kBarrierHistory).liveliness_automatic(milliseconds(1000)).partition(team_partition(team))),
      actor(participant, topic::kActor,
            actor_qos.reliable().transient_local().keep_last(kBarrierHistory).liveliness_automatic(milliseconds(1000)).exclusive_ownership().partition(
                team_partition(team))),
      drone_state(participant, topic::kDroneState, state_qos.reliable().transient_local().keep_last(kBarrierHistory).liveliness_automatic(milliseconds(1000))),
      observation(participant, topic::kActorObservation,
                  observation_qos.reliable().transient_local().keep_last(kBarrierHistory).liveliness_automatic(milliseconds(1000))),
      plan(participant, topic::kPlan,
           plan_qos.reliable().transient_local().keep_last(kBarrierHistory).liveliness_automatic(milliseconds(1000)).exclusive_ownership().partition(
               team_partition(team))),
      trajectory(participant, topic::kTrajectory,
                 trajectory_qos.reliable().transient_local().keep_last(kBarrierHistory).liveliness_automatic(milliseconds(1000))),
      heartbeat(participant, topic::kHeartbeat, heartbeat_qos.best_effort().keep_last(1).liveliness_automatic(milliseconds(1000))),
      cut(participant, topic::kCut,
          cut_qos.reliable().transient_local().keep_last(kBarrierHistory).liveliness_automatic(milliseconds(1000)).exclusive_ownership().partition(
              team_partition(team))),
      operator_settings(participant, topic::kOperator, operator_qos.reliable().transient_local().keep_last(1).partition(team_partition(team))),
      settings(participant, topic::kSettings,
               settings_qos.reliable().transient_local().keep_last(1).liveliness_automatic(milliseconds(1000)).exclusive_ownership().partition(
                   team_partition(team))),
      camera(participant, topic::kCamera, camera_qos.best_effort().keep_last(1)),
      mission(participant, topic::kMission,
              mission_qos.reliable().transient_local().keep_last(kBarrierHistory).liveliness_automatic(milliseconds(1000)).exclusive_ownership().partition(
                  team_partition(team))),
      mission_command(participant, topic::kMissionCommand,
                      command_qos.reliable().transient_local().keep_last(8).partition(team_partition(team))),
      truth(participant, topic::kTruth, truth_qos.reliable().transient_local().keep_last(kBarrierHistory)),
      replay(participant, topic::kReplay, replay_qos.reliable().transient_local().keep_last(1).partition(team_partition(team))),
      replay_control(participant, topic::kReplayControl,
                     replay_control_qos.reliable().transient_local().keep_last(1).partition(team_partition(team))) {}

}  // namespace cinemesh::dds
