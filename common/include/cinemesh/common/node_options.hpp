#pragma once
/// @file
/// What every cinemesh node takes on its command line besides its own options:
/// the scenario, the team size, the DDS domain and configuration, and how long
/// to wait for the others.

#include <CLI/CLI.hpp>

#include <cstdlib>
#include <string>

namespace cinemesh {

struct NodeOptions {
  std::string scenario;    ///< Scenario file (the shared map, script and drone starts).
  int drones = 0;          ///< Team size; 0: the scenario's.
  int domain = 0;          ///< DDS domain id (0..230).
  std::string dds_config;  ///< Cyclone DDS XML; default: $CYCLONEDDS_URI.

  void add_to(CLI::App& app) {
    app.add_option("--scenario", scenario, "Scenario file")->required()->check(CLI::ExistingFile);
    app.add_option("--drones", drones, "Team size (default: the scenario's)")->check(CLI::Range(1, 16));
    app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 230));
    app.add_option("--dds-config", dds_config, "Cyclone DDS configuration file (default: $CYCLONEDDS_URI)")
        ->check(CLI::ExistingFile);
  }
  /// Points Cyclone DDS at the configuration before the first participant.
  void apply() const {
    if (!dds_config.empty()) setenv("CYCLONEDDS_URI", ("file://" + dds_config).c_str(), 1);
  }
};

}  // namespace cinemesh
