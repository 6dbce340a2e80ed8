// BebopAutopilot (the onboard side) against a fake drone built on the HIL's
// BebopLinkServer, over loopback: handshake, acknowledged commands and resends,
// the PCMD cadence, telemetry decoding and malformed input.

#include "cinemesh/hil/bebop_link_server.hpp"
#include "cinemesh/onboard/bebop_autopilot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <condition_variable>
#include <functional>

namespace cinemesh {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

/// Waits until @p done() holds, up to @p timeout.
bool eventually(const std::function<bool()>& done, std::chrono::milliseconds timeout = 2000ms) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(2ms);
  }
  return done();
}

/// A fake Bebop: records every command, answers TakeOff and Landing with flying states.
class FakeDrone {
 public:
  FakeDrone()
      : server_(hil::BebopLinkConfig{}, [this](const arsdk::Frame& frame, Clock::time_point at) { on_command(frame, at); }) {}

  BebopConfig autopilot_config() const {
    BebopConfig config;
    config.drone = net::Endpoint{"127.0.0.1", server_.discovery_port()};
    config.session.ack_timeout = 40ms;
    config.connect_timeout = 1000ms;
    return config;
  }

  int count(arsdk::CommandId id) const {
    std::lock_guard lock(mutex_);
    return static_cast<int>(std::count(commands_.begin(), commands_.end(), id));
  }
  std::vector<std::pair<Clock::time_point, arsdk::Pcmd>> pcmds() const {
    std::lock_guard lock(mutex_);
    return pcmds_;
  }
  std::optional<arsdk::CameraOrientation> camera() const {
    std::lock_guard lock(mutex_);
    return camera_;
  }
  hil::BebopLinkServer& server() { return server_; }

 private:
  void on_command(const arsdk::Frame& frame, Clock::time_point at) {
    const auto id = arsdk::command_of(frame.payload);
    if (!id) return;
    {
      std::lock_guard lock(mutex_);
      commands_.push_back(*id);
      if (const auto pcmd = arsdk::decode_pcmd(frame.payload)) pcmds_.emplace_back(at, *pcmd);
      if (const auto camera = arsdk::decode_camera_orientation(frame.payload)) camera_ = *camera;
    }
    if (*id == arsdk::command::kTakeOff) {
      server_.send_event(arsdk::encode_flying_state(arsdk::FlyingState::TakingOff), true);
      server_.send_event(arsdk::encode_flying_state(arsdk::FlyingState::Hovering), true);
    } else if (*id == arsdk::command::kLanding) {
      server_.send_event(arsdk::encode_flying_state(arsdk::FlyingState::Landed), true);
    }
  }

  mutable std::mutex mutex_;
  std::vector<arsdk::CommandId> commands_;
  std::vector<std::pair<Clock::time_point, arsdk::Pcmd>> pcmds_;
  std::optional<arsdk::CameraOrientation> camera_;
  hil::BebopLinkServer server_;  // last: its threads stop before the fields above go
};

TEST(BebopLink, HandshakeTellsTheDroneOurPortAndAsksForAllStates) {
  FakeDrone drone;
  BebopAutopilot autopilot(drone.autopilot_config());
  autopilot.connect();
  EXPECT_TRUE(autopilot.link_status().connected);
  const auto controller = drone.server().controller();
  ASSERT_TRUE(controller.has_value());
  EXPECT_EQ(controller->address, "127.0.0.1");
  EXPECT_EQ(controller->port, autopilot.d2c_port());
  EXPECT_TRUE(eventually([&] { return drone.count(arsdk::command::kAllStates) == 1; }));
  EXPECT_EQ(drone.server().statistics().handshakes, 1U);
}

TEST(BebopLink, ConnectFailuresNameTheCause) {
  // Nothing listens on a port we just closed.
  std::uint16_t closed_port = 0;
  { closed_port = net::TcpListener::listen("127.0.0.1", 0).local_port(); }
  BebopConfig config;
  config.drone = net::Endpoint{"127.0.0.1", closed_port};
  config.connect_timeout = 500ms;
  BebopAutopilot nobody(config);
  try {
    nobody.connect();
    FAIL() << "connect to a closed port succeeded";
  } catch (const AutopilotError& e) {
    EXPECT_NE(std::string(e.what()).find("refused"), std::string::npos) << e.what();
  }

  // A drone that already has a controller answers a non-zero status.
  const net::TcpListener busy = net::TcpListener::listen("127.0.0.1", 0);
  std::thread answer([&] {
    if (auto stream = busy.accept(2000ms)) {
      stream->read_message(2000ms);
      stream->write_all(std::string("{\"status\":-1}") + '\0');
    }
  });
  config.drone.port = busy.local_port();
  BebopAutopilot refused(config);
  try {
    refused.connect();
    FAIL() << "a refusing drone was accepted";
  } catch (const AutopilotError& e) {
    EXPECT_NE(std::string(e.what()).find("status -1"), std::string::npos) << e.what();
  }
  answer.join();
}

TEST(BebopLink, CommandsBeforeConnectAreNotConnected) {
  BebopAutopilot autopilot(BebopConfig{});
  EXPECT_EQ(autopilot.take_off().get(), CommandOutcome::NotConnected);
  EXPECT_FALSE(autopilot.link_status().connected);
}

TEST(BebopLink, TakeOffIsAcknowledgedAndTheFlyingStateFollows) {
  FakeDrone drone;
  BebopAutopilot autopilot(drone.autopilot_config());
  autopilot.connect();
  std::future<CommandOutcome> outcome = autopilot.take_off();
  ASSERT_EQ(outcome.wait_for(2s), std::future_status::ready);
  EXPECT_EQ(outcome.get(), CommandOutcome::Acknowledged);
  EXPECT_TRUE(eventually([&] { return autopilot.telemetry().flying_state == arsdk::FlyingState::Hovering; }));
  EXPECT_EQ(autopilot.land().get(), CommandOutcome::Acknowledged);
  EXPECT_TRUE(eventually([&] { return autopilot.telemetry().flying_state == arsdk::FlyingState::Landed; }));
  EXPECT_EQ(drone.count(arsdk::command::kTakeOff), 1);
  EXPECT_EQ(drone.count(arsdk::command::kLanding), 1);
}

TEST(BebopLink, TakeOffIsResentAfterALostAckAndExecutedOnce) {
  FakeDrone drone;
  BebopAutopilot autopilot(drone.autopilot_config());
  autopilot.connect();
  ASSERT_TRUE(eventually([&] { return drone.count(arsdk::command::kAllStates) == 1; }));
  // Lose the drone's next acknowledgement on buffer 139 (acks of buffer 11): TakeOff's.
  std::atomic<int> dropped{0};
  drone.server().set_outgoing_filter([&](std::span<const std::uint8_t> datagram) {
    const arsdk::Decoded decoded = arsdk::decode(datagram);
    const bool ack_of_command = !decoded.frames.empty() && decoded.frames[0].type == arsdk::FrameType::Ack &&
                                decoded.frames[0].buffer == arsdk::buffer::ack_buffer_for(arsdk::buffer::kCommandAck);
    if (ack_of_command && dropped == 0) {
      ++dropped;
      return false;
    }
    return true;
  });
  std::future<CommandOutcome> outcome = autopilot.take_off();
  ASSERT_EQ(outcome.wait_for(2s), std::future_status::ready);
  EXPECT_EQ(outcome.get(), CommandOutcome::Acknowledged);
  EXPECT_EQ(dropped, 1);
  EXPECT_GE(autopilot.link_status().resends, 1U);
  EXPECT_EQ(drone.server().statistics().session.duplicate_frames, 1U) << "the drone saw the resend";
  EXPECT_EQ(drone.count(arsdk::command::kTakeOff), 1) << "but took off once";
}

TEST(BebopLink, CommandWithoutAnyAckIsReportedNotAcknowledged) {
  FakeDrone drone;
  BebopConfig config = drone.autopilot_config();
  config.session.ack_timeout = 20ms;
  config.session.max_retries = 2;
  BebopAutopilot autopilot(config);
  autopilot.connect();
  ASSERT_TRUE(eventually([&] { return drone.count(arsdk::command::kAllStates) == 1; }));
  drone.server().set_outgoing_filter([](std::span<const std::uint8_t>) { return false; });
  EXPECT_EQ(autopilot.emergency().get(), CommandOutcome::NotAcknowledged);
  EXPECT_EQ(autopilot.link_status().failed_commands, 1U);
}

TEST(BebopLink, PcmdIsResentEvery50Milliseconds) {
  FakeDrone drone;
  BebopAutopilot autopilot(drone.autopilot_config());
  autopilot.set_piloting(PilotingCommand{10, -20, 5, 30});
  autopilot.connect();
  std::this_thread::sleep_for(1000ms);
  const auto pcmds = drone.pcmds();
  // 20 per second; a loaded machine may delay some, never burst.
  EXPECT_GE(pcmds.size(), 15U);
  EXPECT_LE(pcmds.size(), 23U);
  std::vector<double> gaps_ms;
  for (std::size_t i = 1; i < pcmds.size(); ++i) {
    gaps_ms.push_back(std::chrono::duration<double, std::milli>(pcmds[i].first - pcmds[i - 1].first).count());
  }
  std::nth_element(gaps_ms.begin(), gaps_ms.begin() + static_cast<std::ptrdiff_t>(gaps_ms.size() / 2), gaps_ms.end());
  EXPECT_NEAR(gaps_ms[gaps_ms.size() / 2], 50.0, 8.0) << "median gap between PCMDs";
  const arsdk::Pcmd& last = pcmds.back().second;
  EXPECT_EQ(last.flag, 1);
  EXPECT_EQ(last.roll, 10);
  EXPECT_EQ(last.pitch, -20);
  EXPECT_EQ(last.yaw, 5);
  EXPECT_EQ(last.gaz, 30);
  EXPECT_NE(pcmds.front().second.timestamp_and_sequence >> 24, last.timestamp_and_sequence >> 24)
      << "the sequence byte advances";
}

TEST(BebopLink, CameraOrientationIsClampedToTheGimbalRange) {
  FakeDrone drone;
  BebopAutopilot autopilot(drone.autopilot_config());
  autopilot.connect();
  autopilot.set_camera_orientation(-120.0, 50.0);
  ASSERT_TRUE(eventually([&] { return drone.camera().has_value(); }));
  EXPECT_EQ(drone.camera()->tilt, -83);
  EXPECT_EQ(drone.camera()->pan, 35);
  autopilot.set_camera_orientation(std::nan(""), 0.0);  // ignored: the last valid one stays
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(drone.camera()->tilt, -83);
}

TEST(BebopLink, TelemetryIsDecodedIntoTheShootFrame) {
  FakeDrone drone;
  BebopConfig config = drone.autopilot_config();
  BebopAutopilot autopilot(config);
  autopilot.connect();
  const Vec3 gps = local_to_gps(config.origin, Vec3(10.0, 20.0, 0.0));
  drone.server().send_event(arsdk::encode_altitude(2.5), false);
  drone.server().send_event(arsdk::encode_position({gps.x(), gps.y(), 35.0}), false);
  drone.server().send_event(arsdk::encode_vector3(arsdk::command::kSpeedChanged, {1.0F, 2.0F, 3.0F}), false);
  drone.server().send_event(arsdk::encode_vector3(arsdk::command::kAttitudeChanged, {0.1F, -0.2F, 0.0F}), false);
  drone.server().send_event(arsdk::encode_battery(87), true);
  ASSERT_TRUE(eventually([&] { return autopilot.telemetry().battery_percent.has_value(); }));
  const Telemetry t = autopilot.telemetry();
  ASSERT_TRUE(t.position && t.velocity && t.attitude && t.altitude);
  EXPECT_NEAR(t.position->x(), 10.0, 0.01);
  EXPECT_NEAR(t.position->y(), 20.0, 0.01);
  EXPECT_DOUBLE_EQ(t.position->z(), 2.5) << "height from AltitudeChanged, not GPS";
  EXPECT_TRUE(t.velocity->isApprox(Vec3(2.0, 1.0, -3.0))) << "NED (north 1, east 2, down 3) is ENU (2, 1, -3)";
  EXPECT_NEAR(t.attitude->x(), 0.1, 1e-6);
  EXPECT_NEAR(t.attitude->y(), -0.2, 1e-6);
  EXPECT_NEAR(t.attitude->z(), std::numbers::pi / 2.0, 1e-6) << "facing north";
  EXPECT_EQ(*t.battery_percent, 87);
}

TEST(BebopLink, MalformedAndUnknownFramesAreCountedAndDropped) {
  FakeDrone drone;
  BebopAutopilot autopilot(drone.autopilot_config());
  autopilot.connect();
  ASSERT_TRUE(eventually([&] { return drone.count(arsdk::command::kAllStates) == 1; }));
  drone.server().send_raw({1, 2, 3});                                   // truncated header
  drone.server().send_raw({9, 127, 0, 8, 0, 0, 0, 0});                  // unknown frame type
  drone.server().send_raw({2, 127, 0, 0xFF, 0xFF, 0xFF, 0x7F});         // size runs past the datagram
  std::vector<std::uint8_t> short_altitude = arsdk::encode_altitude(1.0);
  short_altitude.pop_back();
  drone.server().send_event(short_altitude, false);                     // a known command, bad arguments
  drone.server().send_event({1, 4, 0xEE, 0x00, 7}, false);              // a command cinemesh does not know
  drone.server().send_event(arsdk::encode_vector3(arsdk::command::kSpeedChanged, {NAN, 0.0F, 0.0F}), false);
  drone.server().send_event(arsdk::encode_altitude(4.0), false);        // and the link still works
  ASSERT_TRUE(eventually([&] { return autopilot.telemetry().altitude == 4.0; }));
  const LinkStatus status = autopilot.link_status();
  EXPECT_EQ(status.malformed_datagrams, 3U);
  EXPECT_EQ(status.malformed_commands, 2U) << "the short altitude and the NaN speed";
  EXPECT_EQ(status.unknown_commands, 1U);
  EXPECT_FALSE(status.last_error.empty());
  EXPECT_FALSE(autopilot.telemetry().velocity.has_value()) << "NaN speed never reaches telemetry";
  EXPECT_TRUE(status.connected);
  const std::size_t before = drone.pcmds().size();
  EXPECT_TRUE(eventually([&] { return drone.pcmds().size() > before + 2; })) << "PCMD keeps flowing";
}

TEST(BebopLink, PingsMeasureTheRoundTrip) {
  FakeDrone drone;
  BebopConfig config = drone.autopilot_config();
  config.ping_period = 100ms;
  BebopAutopilot autopilot(config);
  autopilot.connect();
  ASSERT_TRUE(eventually([&] { return autopilot.link_status().round_trip.has_value(); }));
  EXPECT_LT(*autopilot.link_status().round_trip, 100ms);
  EXPECT_GE(drone.server().statistics().session.pings_answered, 1U);
}

}  // namespace
}  // namespace cinemesh
