// cinemesh: the one user-facing command of the project.

#include "commands.hpp"

#include "cinemesh/common/command_line.hpp"
#include "cinemesh/common/scenario.hpp"

#include <iostream>
#include <map>
#include <string>

// Outside the try/catch(std::exception) below only the command line's set-up can throw: on a
// programming error or out of memory, where std::terminate is right.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  cinemesh::CommandLine app{"cinemesh: a team of camera drones filming one actor (Bucker, Bonatti, Scherer, IROS 2021)"};
  app.require_subcommand(1);
  app.add_version_flag("cinemesh");
  namespace cli = cinemesh::cli;
  // Each subcommand's name and what runs it; the desktop build adds the bench's.
  std::map<std::string, cli::Runner> commands{{"bench", cli::add_bench_command(app)},
                                              {"bebop", cli::add_bebop_command(app)},
                                              {"keys", cli::add_keys_command(app)},
                                              {"mission", cli::add_mission_command(app)},
                                              {"record", cli::add_record_command(app)},
                                              {"replay", cli::add_replay_command(app)}};
#ifdef CINEMESH_WITH_BENCH
  commands.emplace("bebop-emulator", cli::add_bebop_emulator_command(app));
  commands.emplace("detect", cli::add_detect_command(app));
  commands.emplace("plan", cli::add_plan_command(app));
  commands.emplace("fly", cli::add_fly_command(app));
  commands.emplace("run", cli::add_run_command(app));
  commands.emplace("report", cli::add_report_command(app));
  app.set_example("cinemesh run --scenario soccer --drones 3 --out out/soccer");
#else
  app.set_example("cinemesh bebop 192.168.42.1 status");
#endif
  if (const std::optional<int> stop = app.parse(argc, argv)) return *stop;
  try {
    for (const auto& [name, runner] : commands) {
      if (app.got_subcommand(name)) return runner();
    }
  } catch (const cinemesh::ScenarioError& e) {
    std::cerr << "cinemesh: invalid scenario: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cinemesh: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
