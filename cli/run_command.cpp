// `cinemesh run`: the distributed flight. Starts cinemesh-hil (the bench), then
// cinemesh-master and one cinemesh-onboard per drone, each a process of its own
// that talks to the others only over DDS (and ARSDK3 to its emulated Bebop), on
// a loopback-only DDS configuration and a fresh domain; shows the bench's
// progress; stops them cleanly; writes report.md beside the bench's outputs.

#include "commands.hpp"
#include "report_sections.hpp"
#include "dds_config.hpp"
#include "mesh_network.hpp"
#include "output_folder.hpp"
#include "cinemesh/common/statistics.hpp"

#include "cinemesh/common/messages.hpp"
#include "cinemesh/common/mission.hpp"
#include "cinemesh/common/net.hpp"
#include "cinemesh/common/node_options.hpp"
#include "cinemesh/common/scenario.hpp"
#include "cinemesh/common/topics.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <fstream>
#include <random>
#include <sstream>
#include <iostream>
#include <thread>

namespace cinemesh::cli {
namespace {

using namespace std::chrono_literals;

struct RunOptions {
  std::string scenario = "suburban";
  int drones = 0;
  std::string out = "out/run";
  bool force = false;  // write into a folder that holds files already
  bool realtime = false;
  bool lockstep = false;  // the default; the flag is there to say it
  bool field = false;     // a field rehearsal: every node on the wall clock, the bench only hardware and world
  double duration = 0.0;
  bool no_video = false;
  bool no_record = false;         // leave the flight recorder out (OUT/flight.mcap)
  int standbys = -1;  // standby planners on drones 0..standbys-1; -1: on every drone
  bool mesh = false;    // every node in a network namespace of its own (root)
  bool secure = false;  // DDS Security on every node
  std::string team;     // every node's --team; empty: a fresh one for the run
  std::string keys;     // its credentials; empty: made in OUT/keys
  std::vector<std::string> faults;
  std::string commands;           // the operator's mission commands, scripted (empty: an automatic mission)
  std::string actor = "cameras";  // the master's actor: fused camera sightings, or the script (oracle)
  std::string nodes_from;         // where cinemesh-master and cinemesh-onboard are; empty: beside this program
  std::string nodes_emulator;     // what runs them ("qemu-aarch64 -L SYSROOT"); empty: nothing
  bool ground = false;            // start the ground station's web console with the flight
  std::string ground_listen = "127.0.0.1:8080";
  double pace = -1.0;             // lock-step at most this many times real time; 0: none; -1: 1 with --ground, else none
};

/// A fault to inject: processes killed (or started again) once the bench's clock reaches at_s.
struct Fault {
  std::string spec;
  bool restart = false;                // restart-drone: start the drone's processes again
  std::vector<std::string> processes;  // "master", or a drone's "onboard-I" and "standby-I"
  std::string node;                    // as the bench names it in lost_nodes: "master" or "drone I"
  double at_s = 0.0;
  bool done = false;
  double packet_loss = 0.0;            // link-loss:P: the fraction of DDS packets every process drops
  std::optional<DroneWindow> freeze = std::nullopt;     // freeze-telemetry:I@T+D: the bench stops drone I's telemetry
  std::optional<DroneWindow> partition = std::nullopt;  // partition:I@T+D: drone I's mesh link down (--mesh)
  bool healed = false;                                  // the partition's link is up again
  double applied_at_s = 0.0;                            // the bench's clock when the launcher applied it
  std::vector<std::string> bench_args = {};  // what the bench injects: freeze-telemetry, video-loss, low-battery, no-fix
  bool rogue = false;                   // rogue-planner / rogue-standby: a planner started by hand that must not be flown
  std::optional<int> rogue_standby = std::nullopt;  // rogue-standby:I: a second standby of drone I, of the team
  double started_wall = 0.0;            // when the rogue was started (Unix s)
  std::filesystem::path rogue_report = {};  // the rogue's --report: when it wrote its first mission sample
};

/// Parses --fault SPEC; throws std::invalid_argument naming what is wrong.
Fault parse_fault(const std::string& spec, int drones) {
  for (const std::string kind : {"link-loss:", "video-loss:"}) {
    if (spec.rfind(kind, 0) != 0) continue;
    double fraction = -1.0;
    try {
      std::size_t used = 0;
      fraction = std::stod(spec.substr(kind.size()), &used);
      if (used != spec.size() - kind.size()) fraction = -1.0;
    } catch (const std::exception&) {
    }
    if (!(fraction > 0.0 && fraction < 1.0)) {
      throw std::invalid_argument("--fault " + spec + ": P must be a fraction of packets in (0, 1), e.g. " + kind + "0.1");
    }
    if (kind == "link-loss:") return {spec, false, {}, "", 0.0, true, fraction};
    Fault video{spec, false, {}, "", 0.0, true};  // every Bebop's video stream loses P of its RTP packets
    video.bench_args = {"--video-loss", spec.substr(kind.size())};
    return video;
  }
  for (const std::string kind : {"freeze-telemetry:", "partition:"}) {
    if (spec.rfind(kind, 0) != 0) continue;
    const std::optional<DroneWindow> window = parse_drone_window(spec.substr(kind.size()));
    if (!window || window->drone >= drones) {
      throw std::invalid_argument("--fault " + spec + ": expected " + kind + "I@T+D with I a drone of the " +
                                  std::to_string(drones) + ", T >= 0 and D > 0 seconds");
    }
    const std::string node = "drone " + std::to_string(window->drone);
    if (kind == "partition:") return {spec, false, {}, node, window->from, false, 0.0, std::nullopt, window};
    Fault freeze{spec, false, {}, node, window->from, true, 0.0, window};  // the bench injects it
    freeze.bench_args = {"--freeze-telemetry", spec.substr(kind.size())};
    return freeze;
  }
  // Preflight faults: the bench's Bebop reports them from the start.
  for (const std::string kind : {"low-battery:", "no-fix:"}) {
    if (spec.rfind(kind, 0) != 0) continue;
    const std::string rest = spec.substr(kind.size());
    const std::string index = rest.substr(0, rest.find(':'));
    const std::string percent = rest.find(':') == std::string::npos ? "15" : rest.substr(rest.find(':') + 1);
    const bool digits = !index.empty() && index.size() <= 2 && index.find_first_not_of("0123456789") == std::string::npos;
    const bool charge = !percent.empty() && percent.size() <= 3 && percent.find_first_not_of("0123456789") == std::string::npos &&
                        std::stoi(percent) <= 100;
    if (!digits || std::stoi(index) >= drones || (kind == "no-fix:" && rest.find(':') != std::string::npos) || !charge) {
      throw std::invalid_argument("--fault " + spec + ": expected " + (kind == "no-fix:" ? "no-fix:I" : "low-battery:I[:P]") +
                                  " with I a drone of the " + std::to_string(drones) + (kind == "no-fix:" ? "" : " and P in 0..100 % (default 15)"));
    }
    Fault fault{spec, false, {}, "drone " + index, 0.0, true};
    fault.bench_args = kind == "no-fix:" ? std::vector<std::string>{"--no-fix", index}
                                         : std::vector<std::string>{"--battery", index + ":" + percent};
    return fault;
  }
  const auto at = spec.find('@');
  if (at == std::string::npos) throw std::invalid_argument("--fault " + spec + ": expected WHAT@T");
  const std::string what = spec.substr(0, at);
  double time = 0.0;
  try {
    std::size_t used = 0;
    time = std::stod(spec.substr(at + 1), &used);
    if (used != spec.size() - at - 1 || !(time >= 0.0)) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw std::invalid_argument("--fault " + spec + ": T must be a time in seconds of the bench's clock");
  }
  if (what == "kill-master") return {spec, false, {"master"}, "master", time};
  if (what == "rogue-planner") {
    Fault rogue{spec, false, {}, "rogue planner", time};
    rogue.rogue = true;
    return rogue;
  }
  if (what.rfind("rogue-standby:", 0) == 0) {
    const std::string index = what.substr(std::string("rogue-standby:").size());
    if (index.empty() || index.size() > 2 || index.find_first_not_of("0123456789") != std::string::npos || std::stoi(index) >= drones) {
      throw std::invalid_argument("--fault " + spec + ": no drone " + index + " in a team of " + std::to_string(drones));
    }
    Fault rogue{spec, false, {}, "rogue standby-" + index, time};
    rogue.rogue = true;
    rogue.rogue_standby = std::stoi(index);
    return rogue;
  }
  for (const std::string kind : {"kill-drone:", "restart-drone:"}) {
    if (what.rfind(kind, 0) != 0) continue;
    const std::string index = what.substr(kind.size());
    const bool digits = !index.empty() && index.find_first_not_of("0123456789") == std::string::npos;
    if (!digits || std::stoi(index) >= drones) {
      throw std::invalid_argument("--fault " + spec + ": no drone " + index + " in a team of " + std::to_string(drones));
    }
    // The drone's companion computer goes (and comes back) with it: its onboard process and its standby planner.
    return {spec, kind == "restart-drone:", {"onboard-" + index, "standby-" + index}, "drone " + index, time};
  }
  throw std::invalid_argument("--fault " + spec + ": unknown fault '" + what +
                              "' (this build injects kill-master@T, kill-drone:I@T, restart-drone:I@T, freeze-telemetry:I@T+D, "
                              "partition:I@T+D, link-loss:P, video-loss:P, low-battery:I[:P], no-fix:I, rogue-planner@T and "
                              "rogue-standby:I@T)");
}

/// One line of a --commands file: when, then what `cinemesh mission` sends.
struct ScriptedCommand {
  std::optional<double> at;  ///< Seconds on the flight's clock; nullopt: once the preflight says go.
  std::string action;        ///< takeoff, shoot, stop, hold, land-all, land, emergency.
  std::optional<int> drone;  ///< For land and emergency.
};

/// Reads a --commands file: a command a line, `WHEN ACTION [DRONE]`, WHEN seconds on the
/// flight's clock or `go`; `#` starts a comment. Throws std::invalid_argument naming the line.
std::vector<ScriptedCommand> read_commands(const std::filesystem::path& file, int drones) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument("--commands " + file.string() + ": cannot open the file");
  std::vector<ScriptedCommand> script;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::string when, action, drone, extra;
    if (!(words >> when)) continue;
    const auto fail = [&](const std::string& why) {
      throw std::invalid_argument(fmt::format("--commands {}:{}: {} (expected WHEN ACTION [DRONE], WHEN seconds or go)",
                                              file.string(), number, why));
    };
    words >> action >> drone >> extra;
    ScriptedCommand c{std::nullopt, action, std::nullopt};
    if (when != "go") {
      std::size_t used = 0;
      try {
        c.at = std::stod(when, &used);
      } catch (const std::logic_error&) {
        fail("'" + when + "' is neither seconds nor go");
      }
      if (used != when.size() || !std::isfinite(*c.at) || *c.at < 0.0) fail("'" + when + "' is not a time >= 0 s");
    }
    const std::optional<MissionCommandKind> kind = mission_command_named(action);
    if (!kind) fail("unknown command '" + action + "'");
    if (*kind == MissionCommandKind::Select) fail("select is a click on a person in a camera tile: the ground station sends it");
    if (names_a_drone(*kind)) {
      if (drone.empty() || drone.find_first_not_of("0123456789") != std::string::npos || drone.size() > 2 ||
          std::stoi(drone) >= drones) {
        fail(action + " needs a drone of the " + std::to_string(drones));
      }
      c.drone = std::stoi(drone);
    } else if (!drone.empty()) {
      fail(action + " takes no drone");
    }
    if (!extra.empty()) fail("'" + extra + "' is one word too many");
    script.push_back(c);
  }
  return script;
}

/// The DDS configuration @p base (loopback only, or the mesh's); with link-loss:P, every
/// process drops that fraction of its outgoing packets (Cyclone's own test setting, in
/// packets per thousand).
std::string dds_config_text(std::string config, const std::vector<Fault>& faults) {
  double loss = 0.0;
  for (const Fault& f : faults) loss = std::max(loss, f.packet_loss);
  if (loss > 0.0) {
    const std::string end = "  </Domain>";
    // A lost participant announcement leaves two nodes strangers until the next one
    // (30 s by default): announce every second.
    const std::string discovery_end = "    </Discovery>";
    if (config.rfind(discovery_end) == std::string::npos) throw std::logic_error("DDS configuration without Discovery");
    if (config.find("<SPDPInterval>") == std::string::npos) {  // the mesh's configuration has it already
      config.insert(config.rfind(discovery_end), "      <SPDPInterval>1 s</SPDPInterval>\n");
    }
    // Lost packets are resent on the next heartbeat and NACK: make those quick, so
    // that a lock-step tick (20 ms) does not wait out the default 100 ms. (These
    // replace the mesh's own, looser heartbeat settings.)
    if (const auto from = config.find("    <Internal>"); from != std::string::npos) {
      const std::string close = "    </Internal>\n";
      config.erase(from, config.find(close, from) + close.size() - from);
    }
    config.insert(config.rfind(end),
                  fmt::format("    <Internal>\n"
                              "      <HeartbeatInterval min=\"2 ms\" minsched=\"2 ms\" max=\"20 ms\">5 ms</HeartbeatInterval>\n"
                              "      <NackDelay>1 ms</NackDelay>\n"
                              "      <AckDelay>1 ms</AckDelay>\n"
                              "      <AutoReschedNackDelay>20 ms</AutoReschedNackDelay>\n"
                              "      <Test>\n        <XmitLossiness>{}</XmitLossiness>\n      </Test>\n"
                              "    </Internal>\n",
                              static_cast<int>(std::lround(loss * 1000.0))));
  }
  return config;
}

/// A restart needs the same drone killed before it, a partition the mesh; throws
/// std::invalid_argument otherwise.
void check_faults(const std::vector<Fault>& faults, bool mesh) {
  for (const Fault& f : faults) {
    if (f.partition && !mesh) {
      throw std::invalid_argument("--fault " + f.spec + ": a partition takes a drone's network link down: it needs --mesh "
                                  "(every node in a network namespace; root)");
    }
  }
  for (const Fault& restart : faults) {
    if (!restart.restart) continue;
    const bool killed_before = std::any_of(faults.begin(), faults.end(), [&](const Fault& f) {
      return !f.restart && !f.processes.empty() && f.node == restart.node && f.at_s < restart.at_s;
    });
    if (!killed_before) {
      throw std::invalid_argument("--fault " + restart.spec + ": restarts " + restart.node +
                                  ", which no earlier kill-drone fault stops");
    }
  }
}

/// The bench's clock in its latest progress line ("t   12.0 s ..."), or a negative number.
double progress_time(const std::string& line) {
  if (line.rfind("t ", 0) != 0) return -1.0;
  try {
    return std::stod(line.substr(2));
  } catch (const std::exception&) {
    return -1.0;
  }
}

volatile std::sig_atomic_t g_interrupted = 0;

/// A child process with its output in a log file.
struct Child {
  std::string name;
  pid_t pid = -1;
  int exit_code = -1;
  bool killed = false;  // by an injected fault: its exit code is not a failure
  std::string log;      // its log's file name in DIR/logs
};

/// Starts @p command (argv; argv[0] looked up in PATH) with its output in @p log.
Child spawn(const std::string& name, const std::vector<std::string>& command, const std::filesystem::path& log) {
  std::vector<std::string> argv_storage = command;
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed for " + name);
  if (pid == 0) {
    setpgid(0, 0);                   // the launcher forwards Ctrl-C itself
    prctl(PR_SET_PDEATHSIG, SIGTERM);  // and if the launcher dies, its flight ends too
    FILE* out = std::fopen(log.c_str(), "w");
    if (out != nullptr) {
      dup2(fileno(out), STDOUT_FILENO);
      dup2(fileno(out), STDERR_FILENO);
    }
    std::vector<char*> argv;
    argv.reserve(argv_storage.size() + 1);
    for (std::string& a : argv_storage) argv.push_back(a.data());
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    std::perror(("exec " + command[0]).c_str());
    _exit(127);
  }
  return Child{name, pid, -1, false, log.filename().string()};
}

bool reap(Child& child, bool block) {
  if (child.exit_code >= 0 || child.pid <= 0) return true;
  int status = 0;
  const pid_t r = waitpid(child.pid, &status, block ? 0 : WNOHANG);
  if (r != child.pid) return false;
  child.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return true;
}

/// A discovery port base with @p count free ports on loopback.
int free_port_base(int count) {
  for (int attempt = 0; attempt < 50; ++attempt) {
    const int base = 20000 + static_cast<int>((static_cast<unsigned>(getpid()) * 7919U + attempt * 104729U) % 30000U);
    bool free = true;
    for (int i = 0; i < count && free; ++i) {
      try {
        net::TcpListener::listen("127.0.0.1", static_cast<std::uint16_t>(base + i));
      } catch (const net::NetError&) {
        free = false;
      }
    }
    if (free) return base;
  }
  throw std::runtime_error("no free block of loopback ports for the emulators");
}

std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Waits until @p child's log @p log holds @p marker (its "ready" line) and returns
/// the log; throws naming @p what and showing the log if the child ends or 20 s pass.
std::string wait_until_ready(Child& child, const std::filesystem::path& log, const std::string& marker, const std::string& what) {
  const auto deadline = Clock::now() + 20s;
  for (std::string text; (text = read_file(log)).find(marker) == std::string::npos;) {
    if (reap(child, false) || Clock::now() > deadline) {
      throw std::runtime_error(what + " did not start; see " + log.string() + ":\n" + text);
    }
    std::this_thread::sleep_for(20ms);
  }
  return read_file(log);
}

/// The recorder's figures: the JSON it printed last in its log @p log (`cinemesh record --json`),
/// with the samples of all topics added up; {"complete": false} when it printed none.
nlohmann::json recording_figures(const std::filesystem::path& log) {
  std::istringstream lines(read_file(log));
  nlohmann::json figures = {{"complete", false}};
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line.front() != '{') continue;
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_object() && j.contains("topics")) figures = j;
  }
  std::uint64_t received = 0, written = 0, dropped = 0, lost = 0, bytes = 0;
  for (const nlohmann::json& t : figures.value("topics", nlohmann::json::object())) {
    received += t.value("received", std::uint64_t{0});
    written += t.value("written", std::uint64_t{0});
    dropped += t.value("dropped", std::uint64_t{0});
    lost += t.value("lost", std::uint64_t{0});
    bytes += t.value("bytes", std::uint64_t{0});
  }
  figures["samples_received"] = received;
  figures["samples_written"] = written;
  figures["samples_dropped"] = dropped;
  figures["samples_lost"] = lost;
  figures["cdr_bytes"] = bytes;
  return figures;
}

void write_report(const std::filesystem::path& out, const nlohmann::json& m, const std::vector<Child>& children,
                  double wall_s) {
  std::ofstream r(out / "report.md");
  r << "# cinemesh run: " << m.value("scenario", "?") << ", " << m.value("drones", 0) << " drones ("
    << m.value("mode", "?") << ")\n\n";
  r << "![flown paths](topdown.png)\n\n";
  r << "| figure | value |\n|---|---|\n";
  const auto row = [&](const char* label, const std::string& value) { r << "| " << label << " | " << value << " |\n"; };
  const auto number = [&](const char* key, const char* unit) {
    return m.contains(key) && m[key].is_number() ? fmt::format("{:.2f}{}", m[key].get<double>(), unit) : std::string("-");
  };
  row("shoot filmed", number("filmed_s", " s"));
  row("simulated", number("duration_s", " s"));
  row("wall time", fmt::format("{:.1f} s", wall_s));
  row("collisions", std::to_string(m.value("collisions", nlohmann::json::array()).size()));
  row("closest drone pair (surfaces)", number("min_drone_drone_m", " m"));
  row("closest obstacle (surface)", number("min_drone_obstacle_m", " m"));
  row("actor in frame", number("actor_in_frame_pct", " %"));
  row("actor occluded", number("actor_occluded_pct", " %"));
  row("another drone in frame", number("inter_drone_visibility_pct", " %"));
  row("camera separation at the actor", number("mean_camera_separation_deg", " deg"));
  row("tracking error RMS", number("tracking_rms_m", " m"));
  row("the planners' actor", m.value("actor_source", "?") == "script" ? "her script (the oracle)" : "the cameras, fused");
  row("actor position error RMS (2+ cameras)", number("actor_position_rms_m", " m"));
  row("actor 2 s forecast error (mean)", number("forecast_2s_error_m", " m"));
  row("actor 2 s forecast error RMS", number("forecast_2s_rms_m", " m"));
  row("estimates on someone else (bystanders)",
      m.contains("actor_identity_switches") ? std::to_string(m["actor_identity_switches"].get<std::uint64_t>()) : "-");
  row("late lock-step ticks", std::to_string(m.value("late_ticks", 0)));
  row("flight speed", number("sim_speed", " x real time"));
  const auto latency = [&](const char* key) {
    if (!m.contains(key) || !m[key].is_object()) return std::string("-");
    return fmt::format("p50 {:.2f} ms, p99 {:.2f} ms", m[key].value("p50", 0.0), m[key].value("p99", 0.0));
  };
  row("plan age at the drones", latency("plan_age_ms"));
  if (const auto planning = m.value("planning", nlohmann::json()); planning.is_object()) {
    row("the master's plans", fmt::format("{} ({}), p50 {:.3f} ms, p99 {:.3f} ms to plan; mean cost {:.3f}",
                                          planning.value("plans", 0), planning.value("refine", false) ? "refined" : "greedy",
                                          planning["ms"].value("p50", 0.0), planning["ms"].value("p99", 0.0),
                                          planning.value("cost_mean", 0.0)));
  }
  row("actor observation to PCMD", latency("obs_to_pcmd_ms"));
  row("all landed", m.value("all_landed", false) ? "yes" : "no");
  row("DDS Security", m.value("dds_security", false) ? "on (authenticated, encrypted, access control)" : "off");
  if (const auto rec = m.value("recording", nlohmann::json::object()); !rec.empty()) {
    row("flight recording (flight.mcap)",
        rec.value("complete", false)
            ? fmt::format("{} samples, {:.1f} MB of CDR in {:.1f} MB; {} dropped, {} lost on the way",
                          rec.value("samples_written", 0), rec.value("cdr_bytes", 0) / 1e6, rec.value("file_bytes", 0) / 1e6,
                          rec.value("samples_dropped", 0), rec.value("samples_lost", 0))
            : "incomplete: " + rec.value("failure", std::string("see logs/record.log")));
  }
  write_mission_section(r, m.value("mission", nlohmann::json::object()));
  if (const auto faults = m.value("faults", nlohmann::json::array()); !faults.empty()) {
    r << "\n## Faults\n\n| fault | at | noticed after | what happened |\n|---|---|---|---|\n";
    for (const auto& f : faults) {
      const auto seconds = [&](const char* key) {
        return f.contains(key) && f[key].is_number() ? fmt::format("{:.2f} s", f[key].get<double>()) : std::string("-");
      };
      r << "| " << f.value("spec", "?") << " | " << seconds("at_s") << " | " << seconds("detected_after_s") << " | "
        << f.value("action", "") << " |\n";
    }
  }
  if (m.contains("shots") && m["shots"].is_number()) {
    r << "\n## The film\n\n";
    r << fmt::format("The director cut {} shots: the live camera showed the actor {:.1f} % of the time and another drone "
                     "{:.1f} %.\n\n",
                     m["shots"].get<int>(), m.value("live_actor_visible_pct", 0.0), m.value("live_other_drone_pct", 0.0));
    if (std::filesystem::exists(out / "shots.png")) {
      r << "![one frame per shot](shots.png)\n\n- [the live cut](live_cut.mp4)\n- [every camera, the live one framed "
           "red](cameras.mp4)\n- [the cuts](cuts.csv)\n";
    }
  }
  r << "\n## Cameras\n\n";
  for (int i = 0; i < m.value("drones", 0); ++i) r << "- [camera " << i << "](camera-" << i << ".mp4)\n";
  if (const auto video = m.value("video", nlohmann::json::array()); !video.empty()) {
    r << "\nEach Bebop's stream (H.264 over RTP) as its drone took it:\n\n| drone | packets (lost, late) | frames decoded "
         "(lost, overtaken) | kB/s | decode p50 | latency p50 / p99 |\n|---|---|---|---|---|---|\n";
    for (const auto& v : video) {
      if (!v.is_object()) continue;
      const auto ms = [&](const char* key, const char* at) {
        return v.contains(key) && v[key].is_object() ? fmt::format("{:.1f} ms", v[key].value(at, 0.0)) : std::string("-");
      };
      r << fmt::format("| {} | {} ({}, {}) | {} ({}, {}) | {} | {} | {} / {} |\n", v.value("drone", 0), v.value("packets", 0),
                       v.value("packets_lost", 0), v.value("packets_late", 0), v.value("frames_decoded", 0),
                       v.value("frames_lost", 0), v.value("frames_late", 0),
                       v.contains("bytes_per_s") && v["bytes_per_s"].is_number()
                           ? fmt::format("{:.0f}", v["bytes_per_s"].get<double>() / 1000.0)
                           : std::string("-"),
                       ms("decode_ms", "p50"), ms("latency_ms", "p50"), ms("latency_ms", "p99"));
    }
  }
  r << "\n## Processes\n\n| process | exit | log |\n|---|---|---|\n";
  for (const Child& c : children) r << "| " << c.name << " | " << c.exit_code << " | [log](logs/" << c.log << ") |\n";
}

/// The JSON object in @p file; null when the file is missing, cut short or not an object
/// (a node killed, or that failed, writes none or half of one: its log says why).
nlohmann::json read_json_object(const std::filesystem::path& file) {
  std::ifstream in(file);
  nlohmann::json object = in ? nlohmann::json::parse(in, nullptr, false) : nlohmann::json();
  return object.is_object() ? object : nlohmann::json();
}

/// Each drone's --report file, parsed (null for a drone that wrote none: its log says why),
/// its times on the bench's clock (a field rehearsal's nodes keep the mission clock, @p offset ahead).
std::vector<nlohmann::json> read_drone_reports(const std::filesystem::path& logs, int drones, double offset) {
  std::vector<nlohmann::json> reports;
  for (int i = 0; i < drones; ++i) {
    nlohmann::json report = read_json_object(logs / fmt::format("onboard-{}.json", i));
    for (const char* events : {"planners", "failsafe"}) {
      if (!report.is_object() || !report.contains(events) || !report[events].is_array()) continue;
      for (auto& event : report[events]) {
        if (event.contains("at_s") && event["at_s"].is_number()) event["at_s"] = event["at_s"].get<double>() - offset;
      }
    }
    reports.push_back(std::move(report));
  }
  return reports;
}

/// Adds the drones' latency figures (from their reports) to the bench's metrics.
void add_latency_figures(nlohmann::json& metrics, const std::vector<nlohmann::json>& reports) {
  std::vector<double> plan_age, obs_to_pcmd;
  for (const nlohmann::json& report : reports) {
    if (!report.is_object()) continue;
    for (double v : report.value("plan_age_ms", std::vector<double>{})) plan_age.push_back(v);
    for (double v : report.value("obs_to_pcmd_ms", std::vector<double>{})) obs_to_pcmd.push_back(v);
  }
  const auto summary = [](const std::vector<double>& samples) {
    if (samples.empty()) return nlohmann::json(nullptr);
    return nlohmann::json{{"p50", percentile(samples, 0.5)}, {"p99", percentile(samples, 0.99)}, {"samples", samples.size()}};
  };
  metrics["plan_age_ms"] = summary(plan_age);
  metrics["obs_to_pcmd_ms"] = summary(obs_to_pcmd);
}

/// metrics["planning"]: the master's plans (its --report): how many, the time each took
/// (wall clock, on this machine), their mean cost and refinement rounds; null without a
/// report, or with one that is not the master's (said on stderr: the flight's figures stay).
void add_planning_figures(nlohmann::json& metrics, const std::filesystem::path& master_report) {
  metrics["planning"] = nullptr;
  const nlohmann::json report = read_json_object(master_report);
  if (report.is_null()) return;
  try {
    const std::vector<double> ms = report.at("planning_ms").get<std::vector<double>>();
    const std::vector<double> costs = report.at("plan_cost").get<std::vector<double>>();
    const std::vector<double> rounds = report.at("refine_rounds").get<std::vector<double>>();
    if (ms.empty()) return;
    metrics["planning"] = {{"plans", ms.size()},
                           {"refine", report.at("refine").get<bool>()},
                           {"ms", {{"p50", percentile(ms, 0.5)}, {"p99", percentile(ms, 0.99)}, {"samples", ms.size()}}},
                           {"cost_mean", mean(costs)},
                           {"refine_rounds_mean", mean(rounds)}};
  } catch (const nlohmann::json::exception& e) {
    std::cerr << "run: " << master_report.string() << ": not the master's report (" << e.what() << "); no planning figures\n";
  }
}

/// metrics["video"]: each drone's camera stream as its onboard process took it (H.264
/// over RTP from its Bebop): packets and frames lost, late and decoded, bytes per second
/// of stream, decode time and the latency from the Bebop's hand-over to the decoded picture.
void add_video_figures(nlohmann::json& metrics, const std::vector<nlohmann::json>& reports) {
  nlohmann::json drones = nlohmann::json::array();
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const nlohmann::json& report = reports[i];
    if (!report.is_object() || !report.contains("video") || !report["video"].is_object()) {
      drones.push_back(nullptr);
      continue;
    }
    nlohmann::json video = report["video"];
    for (const char* samples : {"decode_ms", "latency_ms"}) {
      const std::vector<double> values = video.value(samples, std::vector<double>{});
      video[samples] = values.empty() ? nlohmann::json(nullptr)
                                      : nlohmann::json{{"p50", percentile(values, 0.5)}, {"p99", percentile(values, 0.99)},
                                                       {"samples", values.size()}};
    }
    const double seconds = video.value("stream_s", 0.0);
    video["bytes_per_s"] = seconds > 0.0 ? nlohmann::json(video.value("bytes", 0.0) / seconds) : nlohmann::json(nullptr);
    video["drone"] = i;
    drones.push_back(std::move(video));
  }
  metrics["video"] = drones;
}

/// What a fault record's actions say, one after the other.
std::string joined(const std::vector<std::string>& actions) {
  std::string text;
  for (const std::string& a : actions) text += (text.empty() ? "" : "; ") + a;
  return text;
}

/// metrics["rejected_messages"]: the samples the drones refused, by topic, summed.
void add_rejected_messages(nlohmann::json& metrics, const std::vector<nlohmann::json>& reports) {
  std::map<std::string, std::uint64_t> by_topic;
  for (const nlohmann::json& report : reports) {
    if (!report.is_object()) continue;
    const nlohmann::json rejected = report.value("rejected", nlohmann::json::object());
    for (const auto& [topic, count] : rejected.items()) {
      if (count.is_number_unsigned()) by_topic[topic] += count.get<std::uint64_t>();
    }
  }
  metrics["rejected_messages"] = by_topic;
}

/// A frozen telemetry's record: when the drone's failsafe called its link lost, and when
/// it flew normally again.
void add_freeze(nlohmann::json& record, const std::vector<nlohmann::json>& reports, const Fault& fault) {
  const double at = fault.at_s;
  record["at_s"] = at;
  std::string modes;
  const nlohmann::json& report = reports[static_cast<std::size_t>(fault.freeze->drone)];
  if (report.is_object()) {
    for (const auto& change : report.value("failsafe", nlohmann::json::array())) {
      const double after = change.value("at_s", 0.0) - at;
      if (after < -1e-9) continue;
      const std::string mode = change.value("mode", std::string("?"));
      if (record["detected_after_s"].is_null()) record["detected_after_s"] = after;
      if (mode == "nominal" && record["recovered_after_s"].is_null()) record["recovered_after_s"] = after;
      modes += (modes.empty() ? "" : ", ") + mode + fmt::format(" at +{:.2f} s", after);
    }
  }
  record["action"] = fmt::format("bench froze {}'s telemetry for {:.1f} s; failsafe: {}", fault.node,
                                 fault.freeze->duration, modes.empty() ? "no change" : modes);
}

/// A partition's record: when the bench or the drone noticed (the bench losing it, or
/// its failsafe), when the bench took it back, and what the drone's failsafe did.
void add_partition(nlohmann::json& record, const nlohmann::json& metrics, const std::vector<nlohmann::json>& reports,
                   const Fault& fault) {
  const double at = fault.applied_at_s;
  record["at_s"] = at;
  std::vector<std::string> actions{fmt::format("{}'s mesh link down for {:.1f} s", fault.node, fault.partition->duration)};
  const auto noticed = [&](double after) {
    if (record["detected_after_s"].is_null() || after < record["detected_after_s"].get<double>()) {
      record["detected_after_s"] = after;
    }
  };
  for (const auto& lost : metrics.value("lost_nodes", nlohmann::json::array())) {
    if (lost.value("node", "") != fault.node || lost.value("at_s", 0.0) + 1e-9 < at) continue;
    noticed(lost.value("at_s", 0.0) - at);
    actions.push_back(fmt::format("bench lost {} at +{:.2f} s", fault.node, lost.value("at_s", 0.0) - at));
    if (lost.contains("back_at_s") && lost["back_at_s"].is_number()) {
      const double back = lost["back_at_s"].get<double>() - at;
      record["recovered_after_s"] = back;
      actions.push_back(fmt::format("took it back at +{:.2f} s", back));
    }
    break;
  }
  const nlohmann::json& report = reports[static_cast<std::size_t>(fault.partition->drone)];
  std::string modes;
  if (report.is_object()) {
    for (const auto& change : report.value("failsafe", nlohmann::json::array())) {
      const double after = change.value("at_s", 0.0) - at;
      if (after < -1e-9) continue;
      noticed(after);
      modes += (modes.empty() ? "" : ", ") + change.value("mode", std::string("?")) + fmt::format(" at +{:.2f} s", after);
    }
  }
  if (!modes.empty()) actions.push_back(fault.node + "'s failsafe: " + modes);
  record["action"] = joined(actions);
}

/// A restarted drone's record: when the bench took it back and when it flew a plan again.
void add_rejoin(nlohmann::json& record, const nlohmann::json& metrics, const std::vector<nlohmann::json>& reports,
                const Fault& fault) {
  const double at = fault.at_s;
  record["at_s"] = at;
  std::vector<std::string> actions;
  for (const auto& lost : metrics.value("lost_nodes", nlohmann::json::array())) {
    if (lost.value("node", "") != fault.node || !lost.contains("back_at_s") || lost["back_at_s"].is_null()) continue;
    const double back = lost["back_at_s"].get<double>();
    if (back + 1e-9 < at) continue;
    record["detected_after_s"] = back - at;
    actions.push_back(fmt::format("bench took {} back at +{:.2f} s", fault.node, back - at));
    break;
  }
  // The restarted process's report: its first plan flown.
  const int drone = std::stoi(fault.node.substr(fault.node.find(' ') + 1));
  const nlohmann::json& report = reports[static_cast<std::size_t>(drone)];
  if (report.is_object()) {
    for (const auto& change : report.value("planners", nlohmann::json::array())) {
      if (change.value("at_s", 0.0) + 1e-9 < at) continue;
      record["recovered_after_s"] = change.value("at_s", 0.0) - at;
      actions.push_back(fmt::format("{} flies the team's plan again at +{:.2f} s", fault.node, change.value("at_s", 0.0) - at));
      break;
    }
  }
  record["action"] = actions.empty() ? "restarted; not taken back before the end" : joined(actions);
}

/// metrics["reported_planners"]: every planner the drones reported (another team's, a
/// second one at a strength of the team's), once each, with the drones that saw it and
/// when the first did.
void add_reported_planners(nlohmann::json& metrics, const std::vector<nlohmann::json>& reports) {
  std::map<std::string, nlohmann::json> by_participant;
  for (std::size_t i = 0; i < reports.size(); ++i) {
    if (!reports[i].is_object()) continue;
    for (const auto& r : reports[i].value("reported_planners", nlohmann::json::array())) {
      const std::string participant = r.value("participant", "");
      auto [entry, fresh] = by_participant.try_emplace(participant, r);
      nlohmann::json& merged = entry->second;
      if (fresh) {
        merged.erase("seen_wall");
        merged["first_seen_wall"] = r.value("seen_wall", 0.0);
        merged["seen_by"] = nlohmann::json::array();
      }
      merged["first_seen_wall"] = std::min(merged["first_seen_wall"].get<double>(), r.value("seen_wall", 0.0));
      merged["seen_by"].push_back(fmt::format("drone {}", i));
    }
  }
  nlohmann::json all = nlohmann::json::array();
  for (auto& [participant, r] : by_participant) all.push_back(std::move(r));
  metrics["reported_planners"] = all;
}

/// A rogue planner's record: how soon after its first sample (else its start) the drones reported it, and by whom.
void add_rogue(nlohmann::json& record, const nlohmann::json& metrics, const Fault& fault) {
  record["at_s"] = fault.applied_at_s;
  std::vector<std::string> actions;
  const std::string team_partition = dds::team_partition(metrics.value("team", std::string()));
  std::optional<double> first_sample;  // from its report, written when it ended
  const nlohmann::json report = read_json_object(fault.rogue_report);
  if (report.is_object() && report.value("first_mission_wall", nlohmann::json()).is_number()) {
    first_sample = report["first_mission_wall"].get<double>();
  }
  for (const auto& r : metrics.value("reported_planners", nlohmann::json::array())) {
    // This fault's planner: a second standby of its drone in the team, or one of another team.
    const bool ours = fault.rogue_standby ? r.value("partition", "") == team_partition &&
                                                r.value("claims", "") == fmt::format("standby-{}", *fault.rogue_standby)
                                          : r.value("partition", "") != team_partition;
    if (!ours) continue;
    // The target counts from its first sample (a drone cannot know of it before); its start
    // as well, for the whole time a planner started by hand goes unreported.
    const double seen = r.value("first_seen_wall", 0.0);
    const double after = first_sample ? std::max(0.0, seen - *first_sample) : seen - fault.started_wall;
    if (record["detected_after_s"].is_null() || after < record["detected_after_s"].get<double>()) record["detected_after_s"] = after;
    std::string seen_by;
    for (const auto& d : r.value("seen_by", nlohmann::json::array())) seen_by += (seen_by.empty() ? "" : ", ") + d.get<std::string>();
    std::string when = fmt::format("{:.2f} s after its start", seen - fault.started_wall);
    if (!first_sample) {
      when += " (it wrote no sample)";
    } else if (seen < *first_sample) {  // its writer's liveliness came before its first sample did
      when = "before its first sample, " + when;
    } else {
      when = fmt::format("{:.2f} s after its first sample, {}", after, when);
    }
    actions.push_back(fmt::format("reported by {} {}: a planner {} (claims {}); never flown", seen_by, when,
                                  r.value("why", ""), r.value("claims", "")));
  }
  record["action"] = actions.empty() ? "started; no drone reported a planner (a refused one never joined: see its log)"
                                     : joined(actions);
}

/// metrics["faults"]: each injected fault, when the bench's clock stopped on it, when
/// the drones' failsafes (or the bench) noticed, and what the drones did.
void add_fault_records(nlohmann::json& metrics, const std::vector<nlohmann::json>& reports,
                       const std::vector<Fault>& faults) {
  nlohmann::json records = nlohmann::json::array();
  for (const Fault& fault : faults) {
    nlohmann::json record{{"spec", fault.spec}, {"at_s", nullptr}, {"detected_after_s", nullptr},
                          {"recovered_after_s", nullptr}, {"action", fault.done ? "" : "not injected: the flight ended first"}};
    const std::string& node = fault.node;
    if (fault.packet_loss > 0.0) {
      record["at_s"] = 0.0;
      record["action"] = fmt::format("every process dropped {:.0f} % of its outgoing DDS packets, the whole flight",
                                     100.0 * fault.packet_loss);
      records.push_back(record);
      continue;
    }
    if (fault.freeze) {
      add_freeze(record, reports, fault);
      records.push_back(record);
      continue;
    }
    if (fault.spec.rfind("video-loss:", 0) == 0) {
      record["at_s"] = 0.0;
      std::uint64_t lost = 0, damaged = 0, decoded = 0;
      for (const nlohmann::json& report : reports) {
        const nlohmann::json video = report.is_object() ? report.value("video", nlohmann::json::object()) : nlohmann::json::object();
        lost += video.value("packets_lost", std::uint64_t{0});
        damaged += video.value("frames_lost", std::uint64_t{0});
        decoded += video.value("frames_decoded", std::uint64_t{0});
      }
      record["action"] = fmt::format("every Bebop dropped {} of its RTP packets, the whole flight: the drones missed {} "
                                     "packets, {} frames damaged, {} decoded whole",
                                     fault.spec.substr(11), lost, damaged, decoded);
      records.push_back(record);
      continue;
    }
    if (!fault.bench_args.empty()) {  // a preflight fault: what the mission made of it
      record["at_s"] = 0.0;
      const nlohmann::json phases = metrics.value("mission", nlohmann::json::object()).value("phases", nlohmann::json::array());
      const bool took_off = std::any_of(phases.begin(), phases.end(), [](const auto& p) { return p.value("phase", "") == "takeoff"; });
      record["action"] = took_off ? std::string("the team took off all the same")
                                  : (phases.empty() ? std::string("no mission") : phases.back().value("reason", ""));
      records.push_back(record);
      continue;
    }
    if (fault.partition) {
      if (fault.done) add_partition(record, metrics, reports, fault);
      records.push_back(record);
      continue;
    }
    if (fault.restart) {
      if (fault.done) add_rejoin(record, metrics, reports, fault);
      records.push_back(record);
      continue;
    }
    if (fault.rogue) {
      if (fault.done) add_rogue(record, metrics, fault);
      records.push_back(record);
      continue;
    }
    // In lock-step the clock stops with the killed node: the bench's loss is the fault's time.
    double at = fault.at_s;
    for (const auto& lost : metrics.value("lost_nodes", nlohmann::json::array())) {
      if (lost.value("node", "") == node && lost.value("at_s", 0.0) + 1e-9 >= fault.at_s) {
        at = lost.value("at_s", at);
        break;
      }
    }
    if (fault.done) record["at_s"] = at;
    std::vector<std::string> actions;
    if (fault.done) actions.push_back("bench went on without the " + node);
    std::optional<double> failover_after;
    for (std::size_t i = 0; i < reports.size() && fault.done; ++i) {
      const nlohmann::json& report = reports[i];
      if (!report.is_object()) continue;
      std::string modes;
      for (const auto& change : report.value("failsafe", nlohmann::json::array())) {
        if (change.value("at_s", 0.0) + 1e-9 < at) continue;
        const double after = change.value("at_s", 0.0) - at;
        if (record["detected_after_s"].is_null() || after < record["detected_after_s"].get<double>()) {
          record["detected_after_s"] = after;
        }
        modes += (modes.empty() ? "" : ", ") + change.value("mode", std::string("?")) +
                 fmt::format(" at +{:.1f} s", after);
      }
      if (!modes.empty()) actions.push_back(fmt::format("drone {}: {}", i, modes));
      // A failover: the first plan flown from a standby planner after the master's loss.
      if (node != "master") continue;
      for (const auto& change : report.value("planners", nlohmann::json::array())) {
        const int planner = change.value("planner", 0);
        if (planner == 0 || change.value("at_s", 0.0) + 1e-9 < at) continue;
        const double after = change.value("at_s", 0.0) - at;
        failover_after = std::max(failover_after.value_or(0.0), after);
        if (record["detected_after_s"].is_null() || after < record["detected_after_s"].get<double>()) {
          record["detected_after_s"] = after;
        }
        actions.push_back(fmt::format("drone {}: plans from standby-{} at +{:.2f} s", i, planner - 1, after));
        break;
      }
    }
    // Recovered once every drone flies a standby's plans (the slowest drone's time).
    if (failover_after) record["recovered_after_s"] = *failover_after;
    if (fault.done) {
      record["action"] = joined(actions);
    }
    records.push_back(record);
  }
  metrics["faults"] = records;
}

int run_distributed(const RunOptions& o) {
  const std::filesystem::path scenario_file = resolve_scenario(o.scenario);
  const Scenario scenario = load_scenario(scenario_file);  // fail here, clearly, before any process starts
  const int n = o.drones > 0 ? o.drones : scenario.drones.count;
  drone_start_positions(scenario, n);  // every drone's start checked too (ScenarioError: exit 2)
  std::vector<Fault> faults;
  for (const std::string& spec : o.faults) faults.push_back(parse_fault(spec, n));
  const std::vector<ScriptedCommand> script = o.commands.empty() ? std::vector<ScriptedCommand>{} : read_commands(o.commands, n);
  check_faults(faults, o.mesh);
  if (o.ground && o.mesh) {
    throw std::invalid_argument("--ground with --mesh: the console would serve inside the bench's network namespace, "
                                "out of a browser's reach; fly the mesh without it");
  }
  const std::filesystem::path out(o.out);
  prepare_output_folder(out, o.force);
  const std::filesystem::path logs = out / "logs";
  std::filesystem::create_directories(logs);
  // --mesh: the namespaces exist for the run and go with it (also when it fails).
  const std::unique_ptr<MeshNetwork> mesh = o.mesh ? std::make_unique<MeshNetwork>(n) : nullptr;
  const std::filesystem::path dds_config = std::filesystem::absolute(out / "cyclonedds.xml");
  std::ofstream(dds_config) << dds_config_text(mesh ? mesh->dds_config() : std::string(kLoopbackDdsConfig), faults);
  const std::filesystem::path bin = std::filesystem::read_symlink("/proc/self/exe").parent_path();
  // The master's and the drones' programs: beside this one, or a cross build's run under an emulator.
  const std::filesystem::path node_bin = o.nodes_from.empty() ? bin : std::filesystem::absolute(o.nodes_from);
  for (const char* program : {"cinemesh-master", "cinemesh-onboard"}) {
    if (!std::filesystem::exists(node_bin / program)) {
      throw std::runtime_error(fmt::format("--nodes-from {}: no {} there", node_bin.string(), program));
    }
  }
  std::vector<std::string> node_emulator;  // --nodes-emulator's words (it needs --nodes-from)
  std::istringstream emulator_words(o.nodes_emulator);
  for (std::string word; emulator_words >> word;) node_emulator.push_back(word);
  // Where each node runs: on this host, or in its namespace ("drone-I" holds drone I's onboard and standby).
  // @p runner (an emulator) goes before the program.
  const auto command = [&](const std::string& node, const std::filesystem::path& program, const std::vector<std::string>& args,
                           const std::vector<std::string>& runner = {}) {
    std::vector<std::string> argv = mesh ? mesh->exec_in(node) : std::vector<std::string>{};
    argv.insert(argv.end(), runner.begin(), runner.end());
    argv.push_back(program.string());
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  };
  // A master's or a drone's program: from --nodes-from, under --nodes-emulator if one is named.
  const auto node_command = [&](const std::string& node, const char* program, const std::vector<std::string>& args) {
    return command(node, node_bin / program, args, node_emulator);
  };
  const std::string bench_address = mesh ? mesh->address("bench") : "127.0.0.1";
  // Domains 1..200: two runs on one domain would take each other's plans.
  const int domain = static_cast<int>(dds::unused_domain(1, 200, static_cast<unsigned>(getpid())));
  const int port_base = free_port_base(n);
  // A team of its own: another run's planners, or one started by hand, on this domain never reach it.
  const std::string team = o.team.empty() ? fmt::format("run-{:08x}", std::random_device{}()) : o.team;
  std::vector<std::string> common{"--scenario", std::filesystem::absolute(scenario_file).string(), "--drones",
                                  std::to_string(n), "--domain", std::to_string(domain), "--dds-config", dds_config.string(),
                                  "--team", team};
  const int standbys = o.standbys < 0 ? n : std::min(o.standbys, n);
  // Secure: each node starts from its own bundle of the team's keys, as on a field
  // (the team's folder, with the CA's key, stays with the operator).
  const std::filesystem::path bundles = std::filesystem::absolute(out / "bundles");
  const auto keys_of = [&](const std::string& identity) {
    return o.secure ? std::vector<std::string>{"--keys", (bundles / identity).string()} : std::vector<std::string>{};
  };
  if (o.secure) {
    const std::filesystem::path keys = std::filesystem::absolute(o.keys.empty() ? out / "keys" : std::filesystem::path(o.keys));
    if (!std::filesystem::exists(keys / "ca.pem")) make_keys(keys, n, 1);
    std::ifstream permissions(keys / "permissions.xml");
    const std::string granted{std::istreambuf_iterator<char>(permissions), std::istreambuf_iterator<char>()};
    const auto grants_of = [&](const std::string& identity) {
      const std::size_t at = granted.find("<grant name=\"" + identity + "\">");
      return at == std::string::npos ? std::string() : granted.substr(at, granted.find("</grant>", at) - at);
    };
    if (!std::filesystem::exists(keys / "ground" / "identity.pem") || granted.find(dds::kEveryTeamPartition) == std::string::npos ||
        grants_of("master").find(dds::topic::kCut) == std::string::npos ||
        grants_of("bench").find(dds::topic::kTruth) == std::string::npos) {
      throw std::runtime_error("--keys " + keys.string() + " was made before teams had partitions of their own (or the "
                               "ground station an identity, the planners the director, or the bench its ground truth): "
                               "make new ones with `cinemesh keys init DIR --force`");
    }
    std::vector<std::string> identities{"bench", "master", "ground"};
    for (int i = 0; i < standbys; ++i) identities.push_back(fmt::format("standby-{}", i));
    for (int i = 0; i < n; ++i) identities.push_back(dds::drone_partition(i));
    for (const std::string& identity : identities) export_keys(keys, identity, bundles / identity, true);
  }
  std::cerr << fmt::format("run: {} with {} drones and {} standby planners, {} processes on DDS domain {} as team {} ({}{}), {} -> {}/\n",
                           scenario.name, n, standbys, n + 2 + standbys, domain, team,
                           mesh ? fmt::format("{} network namespaces around a router", n + 2) : "loopback only",
                           o.secure ? ", DDS Security" : "",
                           o.field ? "field rehearsal on the wall clock" : o.realtime ? "real time" : "lock-step", out.string());
  const auto start = Clock::now();
  // The flight recorder first: it is matched with every writer before the flight's first sample.
  std::optional<Child> recorder;
  if (!o.no_record) {
    std::vector<std::string> args{"record", "--out", (out / "flight.mcap").string(), "--json"};
    args.insert(args.end(), common.begin() + 4, common.begin() + 8);  // --domain, --dds-config
    for (const std::string& a : keys_of("ground")) args.push_back(a);
    recorder = spawn("record", command("bench", bin / "cinemesh", args), logs / "record.log");
    wait_until_ready(*recorder, logs / "record.log", "record: recording", "the flight recorder");
  }
  std::vector<Child> children;
  std::vector<std::string> bench_args = common;
  for (const std::string& a : keys_of("bench")) bench_args.push_back(a);
  for (const std::string& a : {std::string("--out"), out.string(), std::string("--port-base"), std::to_string(port_base)}) {
    bench_args.push_back(a);
  }
  if (mesh) bench_args.insert(bench_args.end(), {"--listen", bench_address});
  if (o.realtime) bench_args.emplace_back("--realtime");
  if (o.field) bench_args.emplace_back("--field");
  if (o.no_video) bench_args.emplace_back("--no-video");
  // With the ground station a person watches: lock-step at real time unless told otherwise.
  const double pace = o.pace >= 0.0 ? o.pace : (o.ground ? 1.0 : 0.0);
  if (pace > 0.0 && !o.realtime && !o.field) bench_args.insert(bench_args.end(), {"--pace", fmt::format("{}", pace)});
  // With faults a killed node is given up on sooner (3 ticks of 1 s, not of 5 s).
  if (std::any_of(faults.begin(), faults.end(), [](const Fault& f) { return !f.rogue; })) {
    bench_args.insert(bench_args.end(), {"--tick-timeout", "1"});
  } else if (!node_emulator.empty()) {
    // Nodes under an instruction-set emulator run tens of times slower: one full-frame
    // person search there took more than the 5 s a native node is given.
    bench_args.insert(bench_args.end(), {"--tick-timeout", "60"});
  }
  for (const Fault& f : faults) bench_args.insert(bench_args.end(), f.bench_args.begin(), f.bench_args.end());
  children.push_back(spawn("hil", command("bench", bin / "cinemesh-hil", bench_args), logs / "hil.log"));
  // The bench listens for the drones before they are started.
  wait_until_ready(children[0], logs / "hil.log", "bench ready", "the bench");
  // How each node was started, to start it again (restart-drone).
  std::map<std::string, std::vector<std::string>> launches;
  const auto start_node = [&](const std::string& name, const std::vector<std::string>& argv) {
    launches[name] = argv;
    children.push_back(spawn(name, argv, logs / (name + ".log")));
  };
  if (o.ground) {
    std::vector<std::string> args = common;
    args.insert(args.end(), {"--listen", o.ground_listen});
    for (const std::string& a : keys_of("ground")) args.push_back(a);
    children.push_back(spawn("ground", command("bench", bin / "cinemesh-ground", args), logs / "ground.log"));
    const std::string log = wait_until_ready(children.back(), logs / "ground.log", "console at ", "the ground station");
    const auto from = log.find("http://");
    std::cerr << "run: ground station at " << log.substr(from, log.find_first_of(" \n", from) - from) << "\n";
  }
  std::vector<std::string> planner_args = common;
  // The mission runs in the planners; a bench run flies it without an operator unless --commands plays one.
  // (A bench run always ends: a team that never takes off ends it after 30 s.)
  planner_args.insert(planner_args.end(), {"--actor", o.actor, "--mission", o.commands.empty() ? "automatic" : "operator",
                                           "--preflight-timeout", "30"});
  // The nodes keep the bench's simulated time, except in a field rehearsal (the wall clock, as on a field).
  if (!o.field) planner_args.emplace_back("--sim-time");
  if (o.duration > 0.0) planner_args.insert(planner_args.end(), {"--duration", fmt::format("{}", o.duration)});
  std::vector<std::string> master_args = planner_args;
  master_args.insert(master_args.end(), {"--report", (logs / "master.json").string()});
  for (const std::string& a : keys_of("master")) master_args.push_back(a);
  start_node("master", node_command("master", "cinemesh-master", master_args));
  // Each drone's companion computer also runs a standby planner.
  for (int i = 0; i < standbys; ++i) {
    std::vector<std::string> args = planner_args;
    args.insert(args.end(), {"--standby", std::to_string(i)});
    for (const std::string& a : keys_of(fmt::format("standby-{}", i))) args.push_back(a);
    start_node(fmt::format("standby-{}", i), node_command(dds::drone_partition(i), "cinemesh-master", args));
  }
  for (int i = 0; i < n; ++i) {
    std::vector<std::string> args = common;
    args.insert(args.end(), {"--drone", std::to_string(i), "--bebop", fmt::format("{}:{}", bench_address, port_base + i),
                             "--report", (logs / fmt::format("onboard-{}.json", i)).string()});
    for (const std::string& a : keys_of(dds::drone_partition(i))) args.push_back(a);
    if (!o.field) args.emplace_back("--sim-time");
    start_node(fmt::format("onboard-{}", i), node_command(dds::drone_partition(i), "cinemesh-onboard", args));
  }
  std::signal(SIGINT, [](int) { g_interrupted = g_interrupted + 1; });
  int forwarded = 0;
  std::optional<Child> land_all;  // the first Ctrl-C's `cinemesh mission land-all`
  // The scripted operator: each command sent with `cinemesh mission`, one after another, as an operator would.
  std::size_t next_command = 0;
  std::optional<Child> command_child;
  const auto mission_args = [&](std::vector<std::string> args) {
    args.insert(args.begin(), "mission");
    args.insert(args.end(), common.begin() + 4, common.end());  // --domain, --dds-config
    for (const std::string& a : keys_of("ground")) args.push_back(a);  // the operator's commands, as the console's
    return command("bench", bin / "cinemesh", args);
  };
  // A planner started by hand on the run's domain, as an attacker or a careless user would.
  const auto start_rogue = [&](Fault& fault) {
    std::vector<std::string> args;
    if (fault.rogue_standby) {  // an insider on drone I's computer: a second standby of that drone, of the team
      args = planner_args;
      args.insert(args.end(), {"--standby", std::to_string(*fault.rogue_standby)});
      for (const std::string& a : keys_of(fmt::format("standby-{}", *fault.rogue_standby))) args.push_back(a);
    } else {  // an outsider: a master of its own (the default team), with another scenario, on the wall clock
      const std::string other = scenario.name == "open-field" ? "suburban" : "open-field";
      args = {"--scenario", std::filesystem::absolute(resolve_scenario(other)).string(), "--drones", std::to_string(n),
              "--domain", std::to_string(domain), "--dds-config", dds_config.string(), "--actor", "script"};
      for (const std::string& a : keys_of(dds::drone_partition(0))) args.push_back(a);  // all a taken drone holds
    }
    const std::string name = fmt::format("rogue-{}", &fault - faults.data());
    fault.rogue_report = logs / (name + ".json");
    args.insert(args.end(), {"--report", fault.rogue_report.string()});
    fault.started_wall = msg::wall_seconds();
    children.push_back(spawn(name, command("bench", bin / "cinemesh-master", args), logs / (name + ".log")));
    children.back().killed = true;  // not the team's: however it ends is no failure of the flight
    fault.done = true;
    std::cerr << fmt::format("\nrun: fault {}: started {} ({})\n", fault.spec, name, (logs / (name + ".log")).string());
  };
  std::size_t shown = 0;
  double bench_time = -1.0;  // the bench's clock in its newest progress line
  while (!reap(children[0], false)) {
    if (g_interrupted > forwarded) {
      forwarded = g_interrupted;
      if (forwarded == 1) {  // the operator's land-all, as `cinemesh mission` sends it; the run ends when they are down
        std::cerr << "\nrun: interrupted: land-all sent to the mission (interrupt again to stop at once)\n";
        land_all = spawn("land-all", mission_args({"land-all", "--sender", "cinemesh-run"}), logs / "land-all.log");
      } else {
        kill(children[0].pid, SIGINT);  // the bench stops at once
      }
    }
    if (command_child && reap(*command_child, false)) {
      command_child.reset();
      ++next_command;
    }
    if (!command_child && next_command < script.size() &&
        (!script[next_command].at || bench_time + 1e-9 >= *script[next_command].at)) {
      const ScriptedCommand& c = script[next_command];
      std::vector<std::string> args{c.action};
      if (c.drone) args.push_back(std::to_string(*c.drone));
      args.insert(args.end(), {"--sender", "operator", "--timeout", c.at ? "10" : "120"});
      if (!c.at) args.emplace_back("--when-go");
      std::cerr << fmt::format("\nrun: t {:.1f} s: mission {}{}\n", std::max(bench_time, 0.0), c.action,
                               c.drone ? fmt::format(" {}", *c.drone) : (c.at ? "" : " (once preflight says go)"));
      command_child = spawn("mission", mission_args(args), logs / fmt::format("command-{}.log", next_command + 1));
    }
    // Show the bench's progress lines.
    const std::string log = read_file(logs / "hil.log");
    for (std::size_t at = log.find('\n', shown); at != std::string::npos; at = log.find('\n', shown)) {
      const std::string line = log.substr(shown, at - shown);
      if (line.rfind("t ", 0) == 0) std::cerr << "\r  " << line << "   " << std::flush;
      shown = at + 1;
      bench_time = std::max(bench_time, progress_time(line));
    }
    // Faults act on the bench's newest clock: one step of each per look at it.
    for (Fault& fault : faults) {
      if (fault.partition && fault.done && !fault.healed &&
          bench_time >= fault.applied_at_s + fault.partition->duration) {
        mesh->set_link(dds::drone_partition(fault.partition->drone), true);
        fault.healed = true;
        std::cerr << fmt::format("\nrun: fault {}: {}'s link up again at t {:.1f} s\n", fault.spec, fault.node, bench_time);
      }
      if (fault.done || bench_time < fault.at_s) continue;
      fault.applied_at_s = bench_time;
      if (fault.partition) {
        mesh->set_link(dds::drone_partition(fault.partition->drone), false);
        fault.done = true;
        std::cerr << fmt::format("\nrun: fault {}: {}'s link down at t {:.1f} s\n", fault.spec, fault.node, bench_time);
        continue;
      }
      if (fault.rogue) {
        start_rogue(fault);
        continue;
      }
      std::string touched;
      if (fault.restart) {
        for (const std::string& name : fault.processes) {
          const auto launch = launches.find(name);
          if (launch == launches.end()) continue;
          children.push_back(spawn(name, launch->second, logs / (name + "-restarted.log")));
          touched += (touched.empty() ? "" : " and ") + name;
        }
      } else {
        for (Child& c : children) {
          if (std::find(fault.processes.begin(), fault.processes.end(), c.name) == fault.processes.end()) continue;
          if (c.exit_code < 0) kill(c.pid, SIGKILL);
          c.killed = true;
          touched += (touched.empty() ? "" : " and ") + c.name;
        }
      }
      fault.done = true;
      std::cerr << fmt::format("\nrun: fault {}: {} {}\n", fault.spec, fault.restart ? "restarted" : "killed", touched);
    }
    // A node that died early leaves the bench waiting: say so.
    for (std::size_t i = 1; i < children.size(); ++i) {
      if (children[i].exit_code < 0 && reap(children[i], false) && children[i].exit_code != 0 && !children[i].killed) {
        std::cerr << fmt::format("\nrun: {} exited with {}; see {}\n", children[i].name, children[i].exit_code,
                                 (logs / children[i].log).string());
      }
    }
    // Faults to come: look at the clock often (the bench runs many times faster than real time).
    const bool pending = std::any_of(faults.begin(), faults.end(), [](const Fault& f) { return !f.done || (f.partition && !f.healed); });
    std::this_thread::sleep_for(pending ? 10ms : 100ms);
  }
  std::cerr << "\n";
  // The bench is done: the others end on its last clock; give them a moment, then stop them.
  const auto stop_deadline = Clock::now() + 5s;
  for (Child& c : children) {
    while (!reap(c, false) && Clock::now() < stop_deadline) std::this_thread::sleep_for(20ms);
    if (!reap(c, false)) {
      kill(c.pid, SIGTERM);
      reap(c, true);
    }
  }
  // The recorder last: it has everything the others wrote once they are gone.
  if (recorder) {
    kill(recorder->pid, SIGINT);
    const auto record_deadline = Clock::now() + 60s;
    while (!reap(*recorder, false) && Clock::now() < record_deadline) std::this_thread::sleep_for(20ms);
    if (!reap(*recorder, false)) {
      kill(recorder->pid, SIGKILL);
      reap(*recorder, true);
    }
    children.push_back(*recorder);
  }
  const double wall = milliseconds_since(start) / 1000.0;
  nlohmann::json metrics = read_json_object(out / "metrics.json");
  if (metrics.is_null()) throw std::runtime_error("the bench wrote no metrics; see " + (logs / "hil.log").string());
  const std::vector<nlohmann::json> reports = read_drone_reports(logs, n, metrics.value("stack_clock_offset_s", 0.0));
  add_latency_figures(metrics, reports);
  add_planning_figures(metrics, logs / "master.json");
  add_video_figures(metrics, reports);
  add_rejected_messages(metrics, reports);
  metrics["team"] = team;
  add_reported_planners(metrics, reports);
  add_fault_records(metrics, reports, faults);
  metrics["dds_security"] = o.secure;
  if (recorder) metrics["recording"] = recording_figures(logs / "record.log");
  std::ofstream(out / "metrics.json") << metrics.dump(2) << "\n";
  write_report(out, metrics, children, wall);
  bool processes_ok = true;
  for (const Child& c : children) {
    processes_ok = processes_ok && (c.exit_code == 0 || c.killed || (c.name == "hil" && c.exit_code == 130));
  }
  std::cout << fmt::format(
      "{}: {} drones, shoot {:.1f} s in {:.1f} s simulated, {:.1f} s wall; collisions {}; actor in frame {:.1f}%; "
      "all landed: {}; processes: {}\nwrote into {}/: {}\n",
      scenario.name, n, metrics.value("filmed_s", 0.0), metrics.value("duration_s", 0.0), wall,
      metrics["collisions"].size(), metrics.value("actor_in_frame_pct", 0.0), metrics.value("all_landed", false) ? "yes" : "no",
      processes_ok ? "all exited cleanly" : "some failed (see report.md)", out.string(),
      present_in(out, {"metrics.json", "report.md", "topdown.png", "paths.csv", "camera-0.mp4", "live_cut.mp4", "cameras.mp4",
                       "shots.png", "cuts.csv", "flight.mcap", "cyclonedds.xml", "logs/"}));
  if (!processes_ok) return 1;
  return metrics["collisions"].empty() && metrics.value("all_landed", false) ? 0 : 3;
}

}  // namespace

Runner add_run_command(CommandLine& app) {
  auto options = std::make_shared<RunOptions>();
  CommandLine* cmd = app.add_subcommand(
      "run", "The distributed flight: bench, master and one onboard process per drone over DDS (loopback only)");
  cmd->add_option("--scenario", options->scenario, "Scenario file, or the name of a shipped one")->capture_default_str();
  cmd->add_option("--drones", options->drones, "Number of drones (default: the scenario's)")->check(Check::range(1, 16));
  cmd->add_option("--out", options->out, "Output folder (refused when it holds files already, but with --force)")
      ->capture_default_str();
  cmd->add_flag("--force", options->force, "Write into an --out folder that holds files already (same names are replaced)");
  auto* realtime = cmd->add_flag("--realtime", options->realtime, "Free-running real time");
  auto* lockstep = cmd->add_flag("--lockstep", options->lockstep,
                                 "Lock-step: time advances when every node answered the tick (the default)")
                       ->excludes(realtime);
  cmd->add_flag("--field", options->field,
                "A field rehearsal: every node on the wall clock as on a field, the bench only the Bebops and the world; "
                "the mission commanded by --commands or automatic")
      ->excludes(realtime)
      ->excludes(lockstep);
  cmd->add_option("--duration", options->duration, "Seconds of the script to film (default: all of it)")
      ->check(Check::positive_number());
  cmd->add_flag("--no-video", options->no_video, "Do not write the camera videos");
  cmd->add_flag("--no-record", options->no_record,
                "Leave out the flight recorder (`cinemesh record`: every sample into OUT/flight.mcap)");
  cmd->add_option("--standbys", options->standbys,
                  "Standby planners, on drones 0..N-1, that take over when the master dies (default: one on every drone)")
      ->check(Check::range(0, 16));
  cmd->add_flag("--mesh", options->mesh,
                "Every node in a network namespace of its own, joined by veth links to a router namespace, DDS on those "
                "links only (needs root and iproute2; the namespaces are removed at the end)");
  auto* secure = cmd->add_flag("--secure", options->secure,
                               "DDS Security on every node: authenticated, encrypted, each node publishing only what its "
                               "permissions grant");
  cmd->add_option("--keys", options->keys, "Credentials for --secure (`cinemesh keys init DIR`; default: new ones in OUT/keys)")
      ->check(Check::existing_directory())
      ->needs(secure);
  cmd->add_option("--team", options->team, "Every node's team (default: a fresh one for this run, run-XXXXXXXX)")
      ->check(check_team_name);
  cmd->add_option("--actor", options->actor,
                  "Where the planners' actor comes from: the drones' cameras (detection, fused on the master) or her "
                  "script (the oracle, for comparison)")
      ->check(Check::one_of({"cameras", "script"}))
      ->capture_default_str();
  cmd->add_option("--fault", options->faults,
                  "Inject a fault (repeatable): kill-master@T, kill-drone:I@T, restart-drone:I@T (after a kill), "
                  "freeze-telemetry:I@T+D, partition:I@T+D (with --mesh), link-loss:P (DDS), video-loss:P (the Bebops' RTP), "
                  "low-battery:I[:P], no-fix:I; T and D on the bench's clock [s]");
  auto* nodes_from = cmd->add_option("--nodes-from", options->nodes_from,
                  "Run cinemesh-master and cinemesh-onboard from this folder (a cross build's bin/, with --nodes-emulator)")
      ->check(Check::existing_directory());
  cmd->add_option("--nodes-emulator", options->nodes_emulator,
                  "What runs those programs, e.g. \"qemu-aarch64 -L build/sysroot/arm64\" for an aarch64 build")
      ->needs(nodes_from);
  auto* ground = cmd->add_flag("--ground", options->ground,
                               "Start the ground station with the flight (cinemesh-ground: the web console) and print its "
                               "URL; lock-step then runs at real time (--pace 1) unless --pace says otherwise");
  cmd->add_option("--commands", options->commands,
                  "Fly the mission as an operator commands it: a file of `WHEN ACTION [DRONE]` lines (WHEN seconds on the "
                  "flight's clock, or go), each sent with `cinemesh mission` (default: an automatic mission)")
      ->check(Check::existing_file());
  cmd->add_option("--ground-listen", options->ground_listen, "Where the ground station serves its console (HOST:PORT; port 0: any free one)")
      ->needs(ground)
      ->capture_default_str();
  cmd->add_option("--pace", options->pace, "Lock-step no faster than this many times real time (0: as fast as it goes)")
      ->check(Check::range(0.0, 100.0))
      ->excludes(realtime);
  cmd->set_example("cinemesh run --scenario soccer --drones 3 --out out/soccer");
  return [options]() { return run_distributed(*options); };
}

}  // namespace cinemesh::cli
