#include "cinemesh/common/planner_watch.hpp"

#include "cinemesh/common/messages.hpp"

#include <cstdio>
#include <mutex>
#include <optional>
#include <tuple>
#include <utility>

namespace cinemesh::dds {
namespace {

std::string hex(const dds_guid_t& guid) {
  std::string text;
  char digits[3];
  for (const unsigned char byte : guid.v) {
    std::snprintf(digits, sizeof digits, "%02x", byte);
    text += digits;
  }
  return text;
}

/// The participant GUID, first partition and strength of @p reader's matched writer @p writer.
std::optional<std::tuple<std::string, std::string, int>> writer_of(dds_entity_t reader, dds_instance_handle_t writer) {
  dds_builtintopic_endpoint_t* endpoint = dds_get_matched_publication_data(reader, writer);
  if (endpoint == nullptr) return std::nullopt;
  int32_t strength = 0;
  dds_qget_ownership_strength(endpoint->qos, &strength);
  std::tuple<std::string, std::string, int> found{hex(endpoint->participant_key), first_partition(endpoint->qos), strength};
  dds_builtintopic_free_endpoint(endpoint);
  return found;
}

}  // namespace

/// What the listener saw, for poll() on the node's thread: writers that came alive or went.
struct PlannerWatch::Events {
  std::mutex mutex;
  std::vector<std::pair<dds_instance_handle_t, bool>> changes;
};

void PlannerWatch::on_liveliness(dds_entity_t /*reader*/, const dds_liveliness_changed_status_t status, void* arg) {
  auto* events = static_cast<Events*>(arg);
  const std::lock_guard lock(events->mutex);
  if (status.alive_count_change > 0) events->changes.emplace_back(status.last_publication_handle, true);
  if (status.alive_count_change < 0) events->changes.emplace_back(status.last_publication_handle, false);
}

std::string planner_of_strength(int strength) {
  if (strength == kMasterStrength) return "master";
  if (strength <= kStandbyStrength && strength > kStandbyStrength - 16) return "standby-" + std::to_string(kStandbyStrength - strength);
  return "strength " + std::to_string(strength);
}

std::string ReportedPlanner::describe() const {
  return "a planner " + why + ": it claims to be " + claims + " (strength " + std::to_string(strength) + "), participant " +
         participant + "; never flown";
}

PlannerWatch::PlannerWatch(const Topics& topics, const std::string& team)
    : team_partition_(team_partition(team)), events_(std::make_shared<Events>()) {
  // Its samples are never read: the history keeps the newest one only.
  Qos qos(topics.mission_qos);
  qos.keep_last(1).partition(kEveryTeamPartition);
  // The listener's argument, events_, outlives the reader (members go in reverse order).
  dds_listener_t* listener = dds_create_listener(events_.get());
  dds_lset_liveliness_changed(listener, on_liveliness);
  const dds_entity_t reader = dds_create_reader(topics.participant.get(), topics.mission.get(), qos.get(), listener);
  dds_delete_listener(listener);
  reader_ = Entity(check(reader, "dds_create_reader (planner watch)"));
}

PlannerWatch::~PlannerWatch() = default;

std::vector<ReportedPlanner> PlannerWatch::poll() {
  std::vector<std::pair<dds_instance_handle_t, bool>> changes;
  {
    const std::lock_guard lock(events_->mutex);
    changes.swap(events_->changes);
  }
  const std::size_t before = reported_.size();
  for (const auto& [handle, alive] : changes) {
    if (!alive) {
      alive_.erase(handle);
      continue;
    }
    const auto found = writer_of(reader_.get(), handle);
    if (!found) continue;
    const Writer w{std::get<0>(*found), std::get<1>(*found), std::get<2>(*found)};
    if (w.partition != team_partition_) {
      report(w, "not of this team: it writes in " +
                    (w.partition.empty() ? std::string("no team's partition") : "partition '" + w.partition + "'") +
                    ", this team in '" + team_partition_ + "'");
    } else {
      for (const auto& [other_handle, other] : alive_) {
        if (other.partition == team_partition_ && other.strength == w.strength && other.participant != w.participant &&
            reported_participants_.count(other.participant) == 0) {
          report(w, "of this team at a strength another holds: a second " + planner_of_strength(w.strength) + " (the first: " +
                        other.participant + ")");
          break;
        }
      }
    }
    alive_[handle] = w;
  }
  return {reported_.begin() + static_cast<std::ptrdiff_t>(before), reported_.end()};
}

void PlannerWatch::report(const Writer& w, const std::string& why) {
  if (!reported_participants_.insert(w.participant).second) return;
  reported_.push_back({w.participant, w.partition, w.strength, planner_of_strength(w.strength), why, msg::wall_seconds()});
}

bool PlannerWatch::from_reported(dds_entity_t reader, dds_instance_handle_t writer) {
  if (reported_participants_.empty()) return false;
  auto known = participant_of_.find({reader, writer});
  if (known == participant_of_.end()) {
    const auto found = writer_of(reader, writer);
    if (!found) return false;
    known = participant_of_.emplace(std::pair{reader, writer}, std::get<0>(*found)).first;
  }
  return reported_participants_.count(known->second) > 0;
}

}  // namespace cinemesh::dds
