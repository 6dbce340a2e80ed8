// `cinemesh bebop-emulator`: one emulated Bebop 2 (the HIL bench's flight model) in
// real time, for `cinemesh bebop` and the onboard node to fly without a drone. Its camera
// sees a scenario's world (the actor walking her script) and streams it as a Bebop 2
// does, H.264 over RTP, to any controller that asks with VideoEnable.

#include "commands.hpp"

#include "cinemesh/common/actor_script.hpp"
#include "cinemesh/common/scenario.hpp"
#include "cinemesh/hil/bebop_emulator.hpp"
#include "cinemesh/hil/camera_renderer.hpp"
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
  std::string scenario = "open-field";
};

volatile std::sig_atomic_t g_stop = 0;

int run_emulator(const EmulatorOptions& o) {
  hil::BebopLinkConfig link;
  link.address = o.address;
  link.discovery_port = o.port;
  const Scenario scenario = load_scenario(resolve_scenario(o.scenario));
  const ActorScript actor(scenario.actor, scenario.duration);
  // The first drone's start of the scenario, facing the actor.
  const Vec3 hover = drone_start_positions(scenario, 1).front();
  const double yaw = std::atan2(scenario.actor.start.y() - hover.y(), scenario.actor.start.x() - hover.x());
  hil::H264EncoderConfig video;
  video.frame_rate = scenario.camera.frame_rate;
  hil::BebopEmulator emulator(hil::bebop_model_for(scenario.drones.dynamics), hover, yaw, scenario.world.origin, link, video);
  const hil::CameraRenderer renderer(CameraModel{}, scenario.obstacles);
  cv::Mat frame;
  double next_frame = 0.0;
  std::cout << "Bebop 2 emulator listening on " << o.address << ":" << emulator.discovery_port() << " (camera: "
            << scenario.name << ", " << scenario.camera.frame_rate << " fps)" << std::endl;
  std::signal(SIGINT, [](int) { g_stop = 1; });
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  constexpr double kDt = 0.005;
  const auto start = Clock::now();
  double t = 0.0;
  double next_status = o.status_every;
  while (g_stop == 0 && (o.seconds <= 0.0 || t < o.seconds)) {
    t += kDt;
    emulator.step(t, kDt);
    if (t + 1e-9 >= next_frame) {
      next_frame += 1.0 / scenario.camera.frame_rate;
      const hil::BebopState s = emulator.state();
      hil::DynamicScene scene;
      scene.actor = hil::person_pose(actor.state_at(t), scenario.actor.height, t, 0);
      renderer.render(CameraPose{s.position, s.yaw, s.camera_tilt, s.camera_pan}, scene, frame);
      emulator.camera_frame(frame);  // streamed only while a controller asks for it
    }
    if (o.status_every > 0.0 && t >= next_status) {
      const hil::BebopState s = emulator.state();
      std::cout << fmt::format("t {:7.2f} s  {:<10} pos {:7.2f} {:7.2f} {:6.2f} m  battery {:.0f}%  video {} frames", t,
                               to_string(s.flying_state), s.position.x(), s.position.y(), s.position.z(), s.battery,
                               emulator.statistics().video_frames_sent)
                << std::endl;
      next_status += o.status_every;
    }
    std::this_thread::sleep_until(start + std::chrono::duration<double>(t));
  }
  return 0;
}

}  // namespace

Runner add_bebop_emulator_command(CommandLine& app) {
  auto emulator = std::make_shared<EmulatorOptions>();
  CommandLine* emu = app.add_subcommand("bebop-emulator", "Run one emulated Bebop 2 in real time (HIL bench flight model)");
  emu->add_option("--address", emulator->address, "Address to listen on")->capture_default_str();
  emu->add_option("--port", emulator->port, "Discovery TCP port (0: any free port)")->capture_default_str();
  emu->add_option("--for", emulator->seconds, "Stop after this many seconds (default: until Ctrl-C)")
      ->check(Check::non_negative_number());
  emu->add_option("--status-every", emulator->status_every, "Print the state this often [s] (0: never)")
      ->check(Check::non_negative_number());
  emu->add_option("--scenario", emulator->scenario,
                  "The world its camera sees (a shipped scenario's name or a file); it stands at the first drone's start")
      ->capture_default_str();
  emu->set_example("cinemesh bebop-emulator --port 44444 --scenario forest --for 60 --status-every 1");

  return [emulator]() { return run_emulator(*emulator); };
}

}  // namespace cinemesh::cli
