#pragma once
/// @file
/// What a recording alone tells of a flight (`cinemesh report`): the drones' paths and
/// closest approach from their own state estimates, the plans and their age, the actor
/// as fused, the mission's phases and commands, the director's cuts, and the link (each
/// topic's samples, rate and delivery time). Every sample is decoded from its CDR and
/// checked as a node would check it (msg::accept); one that fails is counted, never used.

#include "cinemesh/common/geometry.hpp"
#include "cinemesh/common/messages.hpp"
#include "cinemesh/recorder/mcap.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace cinemesh::recorder {

/// One MCAP channel (a topic in one partition) as the recorder received it.
struct ChannelFigures {
  std::string topic;
  std::string partition;
  std::uint64_t samples = 0;
  std::uint64_t bytes = 0;
  double first_s = 0.0;             ///< receive times, wall clock (Unix s)
  double last_s = 0.0;
  std::vector<double> delivery_ms;  ///< receive time minus the writer's time, per sample
};

/// A drone's estimate of itself at one instant (flight clock).
struct StatePoint {
  double stamp = 0.0;
  Vec3 position = Vec3::Zero();
  int flying_state = 0;
};

/// The closest two drones came, by their own estimates (airborne only).
struct ClosestPair {
  double surface_m = 0.0;  ///< centre distance minus both airframes' radius
  double stamp = 0.0;
  int first = -1;
  int second = -1;
};

/// A bench recording's ground truth (cinemesh/truth) against what the team estimated.
struct TruthFigures {
  std::uint64_t samples = 0;
  std::optional<ClosestPair> closest;  ///< by the airframes' true positions, as the bench judges it
  std::vector<double> state_error_m;   ///< each drone state estimate's distance from its airframe
  std::vector<double> actor_error_m;   ///< each fused fix seen by 2+ cameras: horizontal miss of her true point
};

/// A mission phase as the mission state announced it.
struct PhaseChange {
  MissionPhase phase = MissionPhase::Preflight;
  double at_s = 0.0;
  int planner = 0;
  std::string reason;
};

struct FlightSummary {
  mcap::ReadResult file;
  std::map<std::uint16_t, ChannelFigures> channels;
  std::map<int, std::vector<StatePoint>> drones;  ///< each drone's states, in stamp order
  std::vector<Vec3> actor_path;                   ///< the fused actor's first forecast position, per forecast
  std::optional<TruthFigures> truth;              ///< a bench recording's only
  std::uint64_t plans = 0;
  /// Each plan's receive time at the recorder minus when it was planned: the plan's age
  /// on arrival (a drone's plan age, as a bench run measures it, adds the wait for its next tick).
  std::vector<double> plan_delivery_ms;
  std::vector<msg::DirectorCut> cuts;
  std::vector<PhaseChange> phases;
  std::vector<msg::MissionRecord> commands;  ///< each operator command once, as decided
  std::optional<ClosestPair> closest;
  double flight_start_s = 0.0;  ///< the flight clock's first and last stamp (drone states)
  double flight_end_s = 0.0;
  std::map<std::string, std::uint64_t> rejected;  ///< samples refused, by topic
  std::string first_rejection;
};

/// A Bebop 2 fits in a sphere of this radius (as the bench's judge has it).
inline constexpr double kAirframeRadius = 0.25;

/// Reads and summarizes @p file (a cut file: up to its last whole chunk). Throws
/// std::runtime_error when it is not an MCAP file.
FlightSummary summarize(const std::filesystem::path& file);

/// The summary's figures as metrics.json has them where a bench run measures the same
/// (min_drone_drone_m, the mission), with plan_delivery_ms, the cuts and the link's beside them.
nlohmann::json summary_metrics(const FlightSummary& summary);

}  // namespace cinemesh::recorder
