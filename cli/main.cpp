// cinemesh: the one user-facing command of the project.

#include "commands.hpp"

#include "cinemesh/common/scenario.hpp"

#include <spdlog/spdlog.h>

#include <iostream>

// Outside the try/catch(std::exception) below only the CLI11 set-up can throw: on a
// programming error or out of memory, where std::terminate is right.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  CLI::App app{"cinemesh: a team of camera drones filming one actor (Bucker, Bonatti, Scherer, IROS 2021)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("cinemesh ") + CINEMESH_VERSION);
  const cinemesh::cli::Runner plan = cinemesh::cli::add_plan_command(app);
  const cinemesh::cli::Runner bench = cinemesh::cli::add_bench_command(app);
  const cinemesh::cli::Runner bebop = cinemesh::cli::add_bebop_commands(app);
  const cinemesh::cli::Runner fly = cinemesh::cli::add_fly_command(app);
  const cinemesh::cli::Runner run = cinemesh::cli::add_run_command(app);
  const cinemesh::cli::Runner keys = cinemesh::cli::add_keys_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (app.got_subcommand("plan")) return plan();
    if (app.got_subcommand("bench")) return bench();
    if (app.got_subcommand("fly")) return fly();
    if (app.got_subcommand("run")) return run();
    if (app.got_subcommand("keys")) return keys();
    if (app.got_subcommand("bebop") || app.got_subcommand("bebop-emulator")) return bebop();
  } catch (const cinemesh::ScenarioError& e) {
    std::cerr << "cinemesh: invalid scenario: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cinemesh: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
