// `cinemesh mission ACTION [DRONE]`: the operator's mission commands over DDS, from any
// machine of the mesh: status (the phase, preflight go/no-go, each drone's order, the
// newest commands) and takeoff, shoot, stop, hold, land-all, land I, emergency I.

#include "commands.hpp"

#include "cinemesh/common/messages.hpp"
#include "cinemesh/common/topics.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <iostream>
#include <random>
#include <thread>
#include <vector>

namespace cinemesh::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct MissionOptions {
  std::string action;
  int drone = -1;
  int domain = 0;
  std::string dds_config;
  std::string keys;
  std::string team = kDefaultTeam;
  std::string sender = "operator";
  double timeout = 5.0;
  bool when_go = false;
  bool json = false;
  std::vector<double> at;  // select: the click X, Y in the drone's camera image [px]
};

nlohmann::json state_json(const msg::MissionState& s) {
  nlohmann::json orders = nlohmann::json::array(), commands = nlohmann::json::array();
  for (DroneOrder o : s.orders) orders.push_back(to_string(o));
  for (const msg::MissionRecord& r : s.commands) {
    commands.push_back({{"id", r.id}, {"command", to_string(r.command)}, {"drone", r.drone}, {"sender", r.sender},
                        {"accepted", r.accepted}, {"outcome", r.outcome}, {"at_s", r.stamp}});
  }
  return {{"phase", to_string(s.phase)},
          {"phase_start_s", s.phase_start},
          {"phase_reason", s.phase_reason},
          {"time_s", s.stamp},
          {"shoot_start_s", s.shoot_start ? nlohmann::json(*s.shoot_start) : nlohmann::json()},
          {"shoot_duration_s", s.shoot_duration},
          {"decided_by", msg::planner_name(s.phase_decided_by)},
          {"written_by", msg::planner_name(s.planner)},
          {"go", s.go},
          {"no_go", s.no_go},
          {"orders", orders},
          {"commands", commands}};
}

void print_state(const msg::MissionState& s) {
  std::cout << fmt::format("mission: {} since t {:.1f} s (now t {:.1f} s), decided by {}: {}{}\n", to_string(s.phase),
                           s.phase_start, s.stamp, msg::planner_name(s.phase_decided_by), s.phase_reason,
                           s.planner == s.phase_decided_by ? "" : " (as " + msg::planner_name(s.planner) + " has it)");
  std::cout << (s.go ? std::string("preflight: go\n") : "preflight: no-go: " + s.no_go + "\n");
  for (std::size_t i = 0; i < s.orders.size(); ++i) {
    if (s.orders[i] != DroneOrder::Fly) std::cout << fmt::format("drone {}: ordered to {}\n", i, to_string(s.orders[i]));
  }
  for (const msg::MissionRecord& r : s.commands) {
    std::cout << fmt::format("  t {:.1f} s  {}{} from {}: {}: {}\n", r.stamp, to_string(r.command),
                             names_a_drone(r.command) ? fmt::format(" {}", r.drone) : "", r.sender,
                             r.accepted ? "accepted" : "refused", r.outcome);
  }
}

int run_mission(const MissionOptions& o) {
  std::optional<MissionCommandKind> kind;
  if (o.action != "status") kind = mission_command_named(o.action);
  if (o.action != "status" && !kind) throw std::invalid_argument("unknown mission action '" + o.action + "'");
  if (kind && names_a_drone(*kind) && o.drone < 0) {
    throw std::invalid_argument(fmt::format("mission {} needs the drone: cinemesh mission {} I", o.action, o.action));
  }
  if (kind && !names_a_drone(*kind) && o.drone >= 0) {
    throw std::invalid_argument(fmt::format("mission {} takes no drone", o.action));
  }
  const bool select = kind == MissionCommandKind::Select;
  if (select != !o.at.empty()) {
    throw std::invalid_argument(select ? "mission select needs the click: cinemesh mission select I --at X,Y"
                                       : fmt::format("mission {} takes no --at (select does)", o.action));
  }
  if (!o.dds_config.empty()) setenv("CYCLONEDDS_URI", ("file://" + o.dds_config).c_str(), 1);
  // Only the ground station's identity may command a secure team (its permissions).
  dds::Topics topics(static_cast<dds_domainid_t>(o.domain), dds::credentials_in(o.keys, "ground"), o.team);
  const dds::Reader<cinemesh_msg_MissionState> states(topics.participant, topics.mission, topics.mission_qos);
  std::optional<msg::MissionState> newest;
  std::uint32_t rejected = 0;
  const auto take = [&] {
    states.take([&](const cinemesh_msg_MissionState& m) {
      std::string why;
      if (auto s = msg::accept(m, why)) {
        newest = std::move(s);
      } else {
        ++rejected;
        std::cerr << "mission: a mission state rejected: " << why << "\n";
      }
    });
  };
  const auto deadline = Clock::now() + std::chrono::duration<double>(o.timeout);
  if (!kind) {
    while (!newest && Clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      take();
    }
    if (!newest) {
      std::cerr << fmt::format("mission: no planner's mission state on domain {} within {:.1f} s\n", o.domain, o.timeout);
      return 1;
    }
    if (o.json) {
      std::cout << state_json(*newest).dump(2) << "\n";
    } else {
      print_state(*newest);
    }
    return 0;
  }
  if (o.when_go) {  // hold the command until the preflight says go
    while ((!newest || !newest->go) && Clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      take();
    }
    if (!newest || !newest->go) {
      std::cerr << fmt::format("mission: no go within {:.1f} s{}: {} not sent\n", o.timeout,
                               newest ? " (" + newest->no_go + ")" : std::string(" (no planner's mission state)"), o.action);
      return 1;
    }
  }
  const dds::Writer<cinemesh_msg_MissionCommand> writer(topics.participant, topics.mission_command, topics.command_qos);
  // Wait for a planner: a command written before any matched would reach none.
  while (writer.matched() == 0 && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (writer.matched() == 0) {
    std::cerr << fmt::format("mission: no planner on domain {} within {:.1f} s: {} not sent\n", o.domain, o.timeout, o.action);
    return 1;
  }
  std::random_device entropy;
  const std::uint32_t id = std::uniform_int_distribution<std::uint32_t>(1, 0xFFFFFFFEU)(entropy);
  writer.write(msg::to_message(msg::MissionCommand{id, *kind, o.drone, o.sender, msg::wall_seconds(), -1,
                                                   select ? o.at[0] : 0.0, select ? o.at[1] : 0.0}));
  const auto answer_deadline = Clock::now() + std::chrono::duration<double>(o.timeout);  // its own wait: after discovery
  for (;;) {
    take();
    if (newest) {
      for (const msg::MissionRecord& r : newest->commands) {
        if (r.id != id) continue;
        if (o.json) {
          std::cout << nlohmann::json{{"command", to_string(r.command)}, {"drone", r.drone}, {"accepted", r.accepted},
                                      {"outcome", r.outcome}, {"decided_by", msg::planner_name(newest->planner)}}
                           .dump()
                    << "\n";
        } else {
          std::cout << fmt::format("mission: {}{}: {}: {} ({})\n", o.action,
                                   names_a_drone(*kind) ? fmt::format(" {}", o.drone) : "",
                                   r.accepted ? "accepted" : "refused", r.outcome, msg::planner_name(newest->planner));
        }
        return r.accepted ? 0 : 3;
      }
    }
    if (Clock::now() > answer_deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::cerr << fmt::format("mission: {} sent, but no planner answered within {:.1f} s\n", o.action, o.timeout);
  return 1;
}

}  // namespace

Runner add_mission_command(CommandLine& app) {
  auto options = std::make_shared<MissionOptions>();
  CommandLine* cmd = app.add_subcommand(
      "mission", "Send the operator's mission commands, or read the mission's status, over DDS from any machine of the mesh");
  cmd->add_option("action", options->action, "status, takeoff, shoot, stop, hold, land-all, land, emergency, select")
      ->required()
      ->check(Check::one_of({"status", "takeoff", "shoot", "stop", "hold", "land-all", "land", "emergency", "select"}));
  cmd->add_option("drone", options->drone, "The drone, for land, emergency and select")->check(Check::range(0, 15));
  cmd->add_option("--at", options->at, "select: the person at X,Y in the drone's camera image [px]")
      ->delimiter(',')
      ->expected(2)
      ->check(Check::range(0.0, 8192.0));
  cmd->add_option("--domain", options->domain, "The team's DDS domain id")->check(Check::range(0, 230))->capture_default_str();
  cmd->add_option("--dds-config", options->dds_config, "Cyclone DDS configuration file (default: $CYCLONEDDS_URI)")
      ->check(Check::existing_file());
  cmd->add_option("--team", options->team, "The team to command (its nodes' --team)")->check(check_team_name)->capture_default_str();
  cmd->add_option("--keys", options->keys, "Secure team: the ground identity's bundle (`cinemesh keys export DIR --for ground OUT`)")
      ->check(Check::existing_directory());
  cmd->add_option("--sender", options->sender, "Who sends it, in the mission's log")->capture_default_str();
  cmd->add_option("--timeout", options->timeout, "Wait this long for the planners [s]")
      ->check(Check::range(0.1, 600.0))
      ->capture_default_str();
  cmd->add_flag("--when-go", options->when_go, "Send the command once the preflight says go (within --timeout)");
  cmd->add_flag("--json", options->json, "Print JSON");
  cmd->set_example("cinemesh mission land-all --domain 7 --dds-config out/run/cyclonedds.xml",
              "Actions:\n"
              "  status                    the phase, preflight go/no-go, orders and the newest commands\n"
              "  takeoff | shoot | stop | hold | land-all\n"
              "  land I | emergency I      one drone lands where it is / stops its motors\n"
              "  select I --at X,Y         the person at pixel X,Y of drone I's camera image is the actor\n"
              "Exit 0: done (accepted); 3: refused (the reason is printed); 1: no planner answered.");
  return [options] { return run_mission(*options); };
}

}  // namespace cinemesh::cli
