#pragma once
/// @file
/// Planners this team must not fly, seen as soon as their writers are. Every planner
/// (the master, each standby) writes the mission state at least twice a second, with
/// exclusive ownership and a strength that says which planner it is. A watch reads
/// that topic in every team's partition and follows each writer's liveliness; it
/// reports a planner whose writer is alive
/// - in another team's partition (a second `cinemesh-master` started by hand, or
///   another team's on the same domain): its samples never reach this team's readers;
/// - in this team's, at a strength an alive planner of another participant already
///   holds (a second master, or a second standby of one drone): the readers drop its
///   samples (PlannerWatch::from_reported).

#include "cinemesh/common/topics.hpp"

#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace cinemesh::dds {

/// A planner reported by the watch.
struct ReportedPlanner {
  std::string participant;  ///< Its participant's GUID (32 hex digits).
  std::string partition;    ///< The partition its writers write in ("team-NAME"; "" the default).
  int strength = 0;         ///< Its ownership strength.
  std::string claims;       ///< The planner that strength names: "master", "standby-I", or "strength S".
  std::string why;          ///< "not of this team (...)" or "a second planner at ... (the first: GUID)".
  double seen_wall = 0.0;   ///< Wall clock (Unix s) when the watch saw it.

  /// One line for a log: its why, claims, GUID and that it is never flown.
  [[nodiscard]] std::string describe() const;
};

/// The planner an ownership strength names ("master", "standby-I", or "strength S").
std::string planner_of_strength(int strength);

class PlannerWatch {
 public:
  /// Watches the planners on @p topics' domain for @p team.
  PlannerWatch(const Topics& topics, const std::string& team);
  ~PlannerWatch();
  PlannerWatch(const PlannerWatch&) = delete;
  PlannerWatch& operator=(const PlannerWatch&) = delete;

  /// Takes in what changed since the last call; returns the planners reported now
  /// (each planner once).
  std::vector<ReportedPlanner> poll();
  /// Every planner reported so far.
  [[nodiscard]] const std::vector<ReportedPlanner>& reported() const { return reported_; }
  /// Whether @p reader's writer @p writer belongs to a reported planner's participant.
  bool from_reported(dds_entity_t reader, dds_instance_handle_t writer);

 private:
  struct Events;
  struct Writer {
    std::string participant, partition;
    int strength = 0;
  };
  void report(const Writer& w, const std::string& why);
  static void on_liveliness(dds_entity_t reader, dds_liveliness_changed_status_t status, void* arg);

  std::string team_partition_;
  std::shared_ptr<Events> events_;  // filled by DDS's listener thread
  Entity reader_;
  std::map<dds_instance_handle_t, Writer> alive_;
  std::set<std::string> reported_participants_;
  std::vector<ReportedPlanner> reported_;
  std::map<std::pair<dds_entity_t, dds_instance_handle_t>, std::string> participant_of_;  // a reader's writers
};

}  // namespace cinemesh::dds
