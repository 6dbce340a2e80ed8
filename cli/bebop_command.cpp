// `cinemesh bebop ADDRESS[:PORT] ACTION`: fly a Bebop 2 by hand (the pre-flight check
// of a real drone, or a look at the HIL emulator).

#include "commands.hpp"

#include "cinemesh/onboard/bebop_autopilot.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <iostream>
#include <thread>

namespace cinemesh::cli {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct BebopOptions {
  std::string address;
  std::string action;
  std::vector<int> values;
  double seconds = 1.0;
  double timeout = 10.0;
  bool json = false;
};

nlohmann::json telemetry_json(const Telemetry& t, const LinkStatus& link) {
  nlohmann::json j;
  const auto vec = [](const std::optional<Vec3>& v) { return v ? nlohmann::json{v->x(), v->y(), v->z()} : nlohmann::json(); };
  j["flying_state"] = t.flying_state ? to_string(*t.flying_state) : nullptr;
  j["position_enu"] = vec(t.position);
  j["velocity_enu"] = vec(t.velocity);
  j["attitude_rpy"] = vec(t.attitude);
  j["altitude"] = t.altitude ? nlohmann::json(*t.altitude) : nlohmann::json();
  j["battery_percent"] = t.battery_percent ? nlohmann::json(*t.battery_percent) : nlohmann::json();
  j["link"] = {{"connected", link.connected},
               {"round_trip_ms", link.round_trip ? nlohmann::json(link.round_trip->count() / 1000.0) : nlohmann::json()},
               {"frames_received", link.frames_received},
               {"malformed_datagrams", link.malformed_datagrams},
               {"malformed_commands", link.malformed_commands},
               {"unknown_commands", link.unknown_commands},
               {"pcmd_sent", link.pcmd_sent},
               {"resends", link.resends},
               {"failed_commands", link.failed_commands}};
  return j;
}

std::string describe(const Telemetry& t) {
  std::string text = fmt::format("{:<10}", t.flying_state ? to_string(*t.flying_state) : "?");
  if (t.position) text += fmt::format("  pos {:7.2f} {:7.2f} {:6.2f} m", t.position->x(), t.position->y(), t.position->z());
  if (t.velocity) text += fmt::format("  vel {:6.2f} {:6.2f} {:6.2f} m/s", t.velocity->x(), t.velocity->y(), t.velocity->z());
  if (t.attitude) text += fmt::format("  yaw {:6.1f} deg", rad_to_deg(t.attitude->z()));
  if (t.battery_percent) text += fmt::format("  battery {}%", *t.battery_percent);
  return text;
}

bool wait_for_state(const Autopilot& autopilot, arsdk::FlyingState wanted, double timeout, bool quiet) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout);
  std::optional<arsdk::FlyingState> last;
  while (Clock::now() < deadline) {
    const Telemetry t = autopilot.telemetry();
    if (t.flying_state != last && t.flying_state && !quiet) std::cout << "  " << describe(t) << std::endl;
    last = t.flying_state;
    if (t.flying_state == wanted) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

std::int8_t percent(int value) { return static_cast<std::int8_t>(value); }

int run_bebop(const BebopOptions& o) {
  if (o.action == "pcmd") {
    if (o.values.size() != 4) throw std::runtime_error("pcmd needs four values: ROLL PITCH YAW GAZ, each in -100..100");
    for (const int v : o.values) {
      if (v < -100 || v > 100) throw std::runtime_error(fmt::format("pcmd value {} is outside -100..100", v));
    }
  } else if (!o.values.empty()) {
    throw std::runtime_error(fmt::format("'{}' takes no values", o.action));
  }
  BebopAutopilot autopilot(bebop_config_for(o.address));
  autopilot.connect();
  // The drone answers AllStates within a few frames: wait for its flying state.
  const auto deadline = Clock::now() + 2s;
  while (!autopilot.telemetry().flying_state && Clock::now() < deadline) std::this_thread::sleep_for(10ms);
  if (!o.json) std::cout << "connected to " << o.address << ": " << describe(autopilot.telemetry()) << std::endl;

  const auto acknowledged = [&](std::future<CommandOutcome> outcome, const char* what) {
    const CommandOutcome result = outcome.get();
    if (result != CommandOutcome::Acknowledged) {
      std::cerr << "cinemesh: " << what << ": " << to_string(result) << "\n";
      return false;
    }
    return true;
  };
  if (o.action == "status") {
    std::this_thread::sleep_for(300ms);  // let a round of telemetry and a ping arrive
    if (o.json) std::cout << telemetry_json(autopilot.telemetry(), autopilot.link_status()).dump(2) << std::endl;
    else std::cout << describe(autopilot.telemetry()) << std::endl;
    return 0;
  }
  if (o.action == "takeoff") {
    if (!acknowledged(autopilot.take_off(), "take-off")) return 1;
    if (!wait_for_state(autopilot, arsdk::FlyingState::Hovering, o.timeout, o.json)) {
      std::cerr << "cinemesh: the drone did not reach a hover within " << o.timeout << " s\n";
      return 1;
    }
  } else if (o.action == "land") {
    if (!acknowledged(autopilot.land(), "landing")) return 1;
    if (!wait_for_state(autopilot, arsdk::FlyingState::Landed, o.timeout, o.json)) {
      std::cerr << "cinemesh: the drone did not land within " << o.timeout << " s\n";
      return 1;
    }
  } else if (o.action == "emergency") {
    if (!acknowledged(autopilot.emergency(), "emergency")) return 1;
  } else if (o.action == "pcmd") {
    autopilot.set_piloting({percent(o.values[0]), percent(o.values[1]), percent(o.values[2]), percent(o.values[3])});
    const auto end = Clock::now() + std::chrono::duration<double>(o.seconds);
    auto next_print = Clock::now();
    while (Clock::now() < end) {
      if (Clock::now() >= next_print && !o.json) {
        std::cout << "  " << describe(autopilot.telemetry()) << std::endl;
        next_print += 500ms;
      }
      std::this_thread::sleep_for(10ms);
    }
    autopilot.set_piloting({});  // hover
  }
  std::this_thread::sleep_for(250ms);  // one more round of the Bebop's 5 Hz telemetry
  if (o.json) std::cout << telemetry_json(autopilot.telemetry(), autopilot.link_status()).dump(2) << std::endl;
  else std::cout << describe(autopilot.telemetry()) << std::endl;
  return 0;
}

}  // namespace

Runner add_bebop_command(CLI::App& app) {
  auto options = std::make_shared<BebopOptions>();
  CLI::App* cmd = app.add_subcommand("bebop", "Fly a Parrot Bebop 2 (or its emulator) by hand over ARSDK3");
  cmd->add_option("address", options->address, "The drone: IPv4[:PORT] (a Bebop's own network: 192.168.42.1, port 44444)")
      ->required();
  cmd->add_option("action", options->action, "takeoff | land | emergency | status | pcmd")
      ->required()
      ->check(CLI::IsMember({"takeoff", "land", "emergency", "status", "pcmd"}));
  cmd->add_option("values", options->values, "For pcmd: ROLL PITCH YAW GAZ in percent (-100..100)");
  cmd->add_option("--for", options->seconds, "For pcmd: how long to send it before hovering [s]")
      ->check(CLI::Range(0.0, 60.0));
  cmd->add_option("--timeout", options->timeout, "How long takeoff and land wait for the flying state [s]")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--json", options->json, "Print the final telemetry and link counters as JSON");

  return [options]() { return run_bebop(*options); };
}

}  // namespace cinemesh::cli
