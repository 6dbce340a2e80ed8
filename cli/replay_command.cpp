// `cinemesh replay FILE.mcap`: a recorded flight played back onto a DDS domain for the
// ground station (recorder/replay.hpp).

#include "commands.hpp"

#include "cinemesh/common/team.hpp"
#include "cinemesh/recorder/replay.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <csignal>

namespace cinemesh::cli {
namespace {

volatile std::sig_atomic_t g_stop_replay = 0;

struct ReplayCommandOptions {
  std::filesystem::path file;
  int domain = 0;
  std::string dds_config;
  recorder::ReplayOptions replay;
  bool stay = false;
};

int replay(const ReplayCommandOptions& o) {
  if (!o.dds_config.empty()) setenv("CYCLONEDDS_URI", ("file://" + o.dds_config).c_str(), 1);
  std::signal(SIGINT, [](int) { g_stop_replay = 1; });
  std::signal(SIGTERM, [](int) { g_stop_replay = 1; });
  recorder::Replay replay(static_cast<dds_domainid_t>(o.domain), o.file, o.replay);
  spdlog::info("replay: {} ({} samples, {:.1f} s) onto domain {} as team {}, x{:.2f} from {:.1f} s{}: "
               "cinemesh-ground --team {} --domain {} shows it",
               o.file.string(), replay.messages(), replay.length_s(), o.domain, replay.team(), o.replay.rate, o.replay.from_s,
               o.replay.paused ? ", paused" : "", replay.team(), o.domain);
  const recorder::ReplayFigures f = replay.run(g_stop_replay, o.stay);
  spdlog::info("replay: {} at {:.1f} s of {:.1f} s; {} samples written, {} skipped", f.ended ? "ended" : "stopped", f.position_s,
               replay.length_s(), f.written, f.skipped);
  return 0;
}

}  // namespace

Runner add_replay_command(CommandLine& app) {
  auto options = std::make_shared<ReplayCommandOptions>();
  CommandLine* cmd = app.add_subcommand("replay", "Play a recorded flight back onto a DDS domain, for the ground station to show again");
  cmd->add_option("file", options->file, "The recording (`cinemesh record`'s MCAP file)")->required()->check(Check::existing_file());
  cmd->add_option("--rate", options->replay.rate, "Recording seconds per wall second")->check(Check::range(0.1, 20.0))->capture_default_str();
  cmd->add_option("--from", options->replay.from_s, "Start this far into the recording [s]")->check(Check::range(0.0, 1e6));
  cmd->add_option("--domain", options->domain, "The DDS domain to replay onto (one no team flies on)")
      ->check(Check::range(0, 230))
      ->capture_default_str();
  cmd->add_option("--dds-config", options->dds_config, "Cyclone DDS configuration file (default: $CYCLONEDDS_URI)")
      ->check(Check::existing_file());
  cmd->add_option("--team", options->replay.team, "Replay the team's topics as this team's (default: the recorded team)")
      ->check(check_team_name);
  cmd->add_flag("--paused", options->replay.paused, "Start paused (play from the ground station's page)");
  cmd->add_flag("--stay", options->stay, "At the recording's end, keep its last state published until interrupted (the page shows the end)");
  cmd->set_example("cinemesh replay out/demo/flight.mcap --domain 9 --rate 2 --stay",
              "Then: cinemesh-ground --scenario SCENARIO --domain 9 --team TEAM --stay (the team the replay names), and\n"
              "open the console: its replay bar pauses, steps and changes the rate. Not for a domain a team flies on.");
  return [options] { return replay(*options); };
}

}  // namespace cinemesh::cli
