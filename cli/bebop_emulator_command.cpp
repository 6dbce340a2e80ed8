// `cinemesh bebop-emulator`: one emulated Bebop 2 (the HIL bench's flight model) in
// real time, for `cinemesh bebop` and the onboard node to fly without a drone.

#include "commands.hpp"

#include "cinemesh/hil/bebop_emulator.hpp"
#include "cinemesh/onboard/autopilot.hpp"

#include <fmt/format.h>

#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <thread>

namespace cinemesh::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct EmulatorOptions {
  std::string address = "127.0.0.1";
  std::uint16_t port = 44444;
  double seconds = 0.0;  // 0: until interrupted
  double status_every = 1.0;
};

volatile std::sig_atomic_t g_stop = 0;

int run_emulator(const EmulatorOptions& o) {
  hil::BebopLinkConfig link;
  link.address = o.address;
  link.discovery_port = o.port;
  hil::BebopEmulator emulator({}, Vec3::Zero(), 0.0, GeoOrigin{}, link);
  std::cout << "Bebop 2 emulator listening on " << o.address << ":" << emulator.discovery_port() << std::endl;
  std::signal(SIGINT, [](int) { g_stop = 1; });
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  constexpr double kDt = 0.005;
  const auto start = Clock::now();
  double t = 0.0;
  double next_status = o.status_every;
  while (g_stop == 0 && (o.seconds <= 0.0 || t < o.seconds)) {
    t += kDt;
    emulator.step(t, kDt);
    if (o.status_every > 0.0 && t >= next_status) {
      const hil::BebopState s = emulator.state();
      std::cout << fmt::format("t {:7.2f} s  {:<10} pos {:7.2f} {:7.2f} {:6.2f} m  battery {:.0f}%", t,
                               to_string(s.flying_state), s.position.x(), s.position.y(), s.position.z(), s.battery)
                << std::endl;
      next_status += o.status_every;
    }
    std::this_thread::sleep_until(start + std::chrono::duration<double>(t));
  }
  return 0;
}

}  // namespace

Runner add_bebop_emulator_command(CLI::App& app) {
  auto emulator = std::make_shared<EmulatorOptions>();
  CLI::App* emu = app.add_subcommand("bebop-emulator", "Run one emulated Bebop 2 in real time (HIL bench flight model)");
  emu->add_option("--address", emulator->address, "Address to listen on")->capture_default_str();
  emu->add_option("--port", emulator->port, "Discovery TCP port (0: any free port)")->capture_default_str();
  emu->add_option("--for", emulator->seconds, "Stop after this many seconds (default: until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  emu->add_option("--status-every", emulator->status_every, "Print the state this often [s] (0: never)")
      ->check(CLI::NonNegativeNumber);

  return [emulator]() { return run_emulator(*emulator); };
}

}  // namespace cinemesh::cli
