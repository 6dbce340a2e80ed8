// `cinemesh bebop ADDRESS[:PORT] ACTION`: fly a Bebop 2 by hand (the pre-flight check
// of a real drone, or a look at the HIL emulator), or check its video stream.

#include "commands.hpp"

#include "cinemesh/common/statistics.hpp"
#include "cinemesh/onboard/bebop_autopilot.hpp"
#include "cinemesh/onboard/camera_feed.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <fstream>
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
  bool seconds_given = false;
  double timeout = 10.0;
  bool json = false;
  std::uint16_t stream_port = 0;  // video: our RTP port (RTCP on the next); 0: any free one, or 55004 with --sdp
  std::string sdp;                // video: hand the stream to a player through this SDP file
};

/// Parrot's SDP for a Bebop 2's stream ("stream v2"): what ffplay, ffprobe or VLC play it with.
std::string bebop_sdp(const std::string& drone_address, std::uint16_t stream_port) {
  return fmt::format("v=0\no=- 0 0 IN IP4 {0}\ns=Bebop 2 (cinemesh)\nc=IN IP4 {0}\nt=0 0\n"
                     "m=video {1} RTP/AVP 96\na=rtpmap:96 H264/90000\n",
                     drone_address, stream_port);
}

/// `video`: asks the drone for its stream and either decodes it here, printing what came
/// each second, or leaves it to a player on the ports of an SDP file. Exit 1 if no picture came.
int run_video(const BebopOptions& o) {
  BebopConfig config = bebop_config_for(o.address);
  const double seconds = o.seconds_given ? o.seconds : 5.0;
  config.receive_video = o.sdp.empty();
  // With --sdp a player binds the ports it reads from the file: ARSDK's by default.
  const std::uint16_t stream_port = o.stream_port != 0 ? o.stream_port : (o.sdp.empty() ? 0 : rtp::kStreamPort);
  if (stream_port == 65535) throw std::runtime_error("--stream-port 65535 leaves no port for RTCP");
  if (stream_port != 0) {
    config.video_stream_port = stream_port;
    config.video_control_port = static_cast<std::uint16_t>(stream_port + 1);
  }
  BebopAutopilot autopilot(config);
  autopilot.connect();
  if (!o.sdp.empty()) {
    std::ofstream file(o.sdp);
    file << bebop_sdp(config.drone.address, config.video_stream_port);
    file.close();  // whole on disk before a player is told it is there
    if (!file) throw std::runtime_error("cannot write the SDP file " + o.sdp);
    std::cout << fmt::format("SDP in {}: play it with ffplay -protocol_whitelist file,rtp,udp -i {}", o.sdp, o.sdp)
              << std::endl;
  }
  if (autopilot.enable_video(true).get() != CommandOutcome::Acknowledged) {
    std::cerr << "cinemesh: the drone did not acknowledge VideoEnable\n";
    return 1;
  }
  CameraFeed feed;
  std::optional<cv::Size> size;
  const auto sender_clock = [&autopilot](std::uint32_t ts) { return autopilot.video_sender_wall_seconds(ts); };
  const auto start = Clock::now();
  auto next_print = start + 1s;
  std::uint64_t printed_pictures = 0;
  while (Clock::now() - start < std::chrono::duration<double>(seconds)) {
    const std::vector<rtp::AccessUnit> units = autopilot.take_video();
    if (const auto picture = feed.take(units, sender_clock)) size = picture->size();
    if (Clock::now() >= next_print) {
      next_print += 1s;
      if (!o.json && o.sdp.empty()) {
        const VideoStatistics v = autopilot.video_statistics();
        std::cout << fmt::format("  {:4.0f} s  {} packets ({} lost)  {} pictures ({}/s){}",
                                 std::chrono::duration<double>(Clock::now() - start).count(), v.stream.packets,
                                 v.stream.lost, feed.statistics().pictures, feed.statistics().pictures - printed_pictures,
                                 size ? fmt::format("  {} x {}", size->width, size->height) : std::string())
                  << std::endl;
        printed_pictures = feed.statistics().pictures;
      }
    }
    std::this_thread::sleep_for(5ms);
  }
  autopilot.enable_video(false).wait_for(1s);
  if (!o.sdp.empty()) return 0;  // the player has the stream: nothing came here
  const VideoStatistics v = autopilot.video_statistics();
  const CameraFeedStatistics& f = feed.statistics();
  const auto median = [](const std::vector<double>& samples) {
    return samples.empty() ? nlohmann::json() : nlohmann::json(percentile(samples, 0.5));
  };
  const nlohmann::json summary{{"packets", v.stream.packets},          {"bytes", v.stream.bytes},
                               {"packets_lost", v.stream.lost},        {"packets_late", v.stream.late},
                               {"malformed", v.stream.malformed},      {"pictures", f.pictures},
                               {"damaged_pictures", f.damaged_pictures},
                               {"width", size ? nlohmann::json(size->width) : nlohmann::json()},
                               {"height", size ? nlohmann::json(size->height) : nlohmann::json()},
                               {"decode_ms_median", median(f.decode_ms)}, {"latency_ms_median", median(f.latency_ms)}};
  if (o.json) {
    std::cout << summary.dump(2) << std::endl;
  } else {
    std::cout << fmt::format("video: {} pictures{} in {:.0f} s, {} packets ({} lost), decode {} ms, latency {} ms (median)",
                             f.pictures, size ? fmt::format(" of {} x {}", size->width, size->height) : std::string(), seconds,
                             v.stream.packets, v.stream.lost, summary["decode_ms_median"].dump(),
                             summary["latency_ms_median"].dump())
              << std::endl;
  }
  if (f.pictures == 0) {
    std::cerr << "cinemesh: no picture came from the drone's stream\n";
    return 1;
  }
  return 0;
}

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
  if (o.action == "video") {
    if (!o.values.empty()) throw std::runtime_error("'video' takes no values");
    return run_video(o);
  }
  if (!o.sdp.empty() || o.stream_port != 0) throw std::runtime_error("--sdp and --stream-port are for 'video'");
  if (o.action == "pcmd") {
    if (o.seconds > 60.0) throw std::runtime_error("pcmd --for: at most 60 s of one piloting command");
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

Runner add_bebop_command(CommandLine& app) {
  auto options = std::make_shared<BebopOptions>();
  CommandLine* cmd = app.add_subcommand("bebop", "Fly a Parrot Bebop 2 (or its emulator) by hand over ARSDK3, or check its video");
  cmd->add_option("address", options->address, "The drone: IPv4[:PORT] (a Bebop's own network: 192.168.42.1, port 44444)")
      ->required();
  cmd->add_option("action", options->action, "takeoff | land | emergency | status | pcmd | video")
      ->required()
      ->check(Check::one_of({"takeoff", "land", "emergency", "status", "pcmd", "video"}));
  cmd->add_option("values", options->values, "For pcmd: ROLL PITCH YAW GAZ in percent (-100..100)");
  cmd->add_option("--for", options->seconds,
                  "For pcmd: how long to send it before hovering; for video: how long to take the stream (default 5) [s]")
      ->check(Check::range(0.0, 3600.0))
      ->each([options](const std::string&) { options->seconds_given = true; });
  cmd->add_option("--stream-port", options->stream_port,
                  "For video: our RTP port, RTCP on the next (default: any free one; with --sdp, 55004 as ARSDK's apps)")
      ->check(Check::range(1, 65535));
  cmd->add_option("--sdp", options->sdp,
                  "For video: write Parrot's SDP here and leave the stream to a player (ffplay, ffprobe, VLC) on its ports");
  cmd->add_option("--timeout", options->timeout, "How long takeoff and land wait for the flying state [s]")
      ->check(Check::positive_number());
  cmd->add_flag("--json", options->json, "Print the final telemetry and link counters as JSON");
  cmd->set_example("cinemesh bebop 192.168.42.1:44444 status --json");

  return [options]() { return run_bebop(*options); };
}

}  // namespace cinemesh::cli
