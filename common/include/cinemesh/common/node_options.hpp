#pragma once
/// @file
/// What every cinemesh node takes on its command line besides its own options:
/// the scenario, the team size, the DDS domain and configuration, and how long
/// to wait for the others.

#include "cinemesh/common/command_line.hpp"
#include "cinemesh/common/team.hpp"

#include <cstdlib>
#include <optional>
#include <string>

namespace cinemesh {

struct NodeOptions {
  std::string scenario;    ///< Scenario file (the shared map, script and drone starts).
  int drones = 0;          ///< Team size; 0: the scenario's.
  int domain = 0;          ///< DDS domain id (0..230).
  std::string dds_config;  ///< Cyclone DDS XML; default: $CYCLONEDDS_URI.
  std::string keys;        ///< DDS Security: the node's bundle (`cinemesh keys export`); empty: not secure.
  bool sim_time = false;   ///< Follow the bench's simulated time (cinemesh/clock), not the wall clock.
  std::string team = kDefaultTeam;  ///< The team: its topics are in partition "team-NAME".

  void add_to(CommandLine& app) {
    app.add_option("--scenario", scenario, "Scenario file")->required()->check(Check::existing_file());
    app.add_option("--drones", drones, "Team size (default: the scenario's)")->check(Check::range(1, 16));
    app.add_option("--domain", domain, "DDS domain id")->check(Check::range(0, 230));
    app.add_option("--dds-config", dds_config, "Cyclone DDS configuration file (default: $CYCLONEDDS_URI)")
        ->check(Check::existing_file());
    app.add_option("--keys", keys,
                   "Secure mode: DDS Security with this node's bundle of the team's keys (`cinemesh keys export DIR --for IDENTITY OUT`)")
        ->check(Check::existing_directory());
    app.add_option("--team", team,
                   "The team this node is one of: every node of a team takes the same (`cinemesh run` gives each run "
                   "its own); a planner of another team is reported and never flown")
        ->check(check_team_name)
        ->capture_default_str();
  }
  /// --sim-time, for the nodes whose loop runs on ticks (master, onboard).
  void add_clock_to(CommandLine& app) {
    app.add_flag("--sim-time", sim_time,
                 "Follow a bench's simulated time (cinemesh/clock, lock-step) instead of the wall clock");
  }
  /// Points Cyclone DDS at the configuration before the first participant.
  void apply() const {
    if (!dds_config.empty()) setenv("CYCLONEDDS_URI", ("file://" + dds_config).c_str(), 1);
  }
};

/// A drone and a stretch of the bench's clock, written I@T+D (drone I, from T s for D s):
/// the fault windows of `cinemesh run` and `cinemesh-hil`.
struct DroneWindow {
  int drone = 0;
  double from = 0.0;
  double duration = 0.0;
};

/// Parses I@T+D; nullopt unless I is a drone index, T >= 0 and D > 0 are numbers.
inline std::optional<DroneWindow> parse_drone_window(const std::string& text) {
  const auto at = text.find('@');
  const auto plus = text.find('+', at == std::string::npos ? 0 : at);
  if (at == std::string::npos || plus == std::string::npos || at == 0) return std::nullopt;
  const std::string index = text.substr(0, at);
  if (index.find_first_not_of("0123456789") != std::string::npos || index.size() > 2) return std::nullopt;
  try {
    std::size_t used_from = 0, used_for = 0;
    const std::string from = text.substr(at + 1, plus - at - 1), duration = text.substr(plus + 1);
    DroneWindow window{std::stoi(index), std::stod(from, &used_from), std::stod(duration, &used_for)};
    if (used_from != from.size() || used_for != duration.size() || !(window.from >= 0.0) || !(window.duration > 0.0)) {
      return std::nullopt;
    }
    return window;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace cinemesh
