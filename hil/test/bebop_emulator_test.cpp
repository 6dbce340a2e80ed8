// The Bebop 2 emulator: its flight model on a simulated clock, and the whole
// emulator flown by the onboard BebopAutopilot over loopback.

#include "cinemesh/hil/bebop_emulator.hpp"
#include "cinemesh/onboard/bebop_autopilot.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <vector>

namespace cinemesh::hil {
namespace {

using namespace std::chrono_literals;
using arsdk::FlyingState;
constexpr double kDt = 0.005;

void fly(BebopFlightModel& model, double seconds, const arsdk::Pcmd* pcmd = nullptr) {
  for (double t = 0.0; t < seconds; t += kDt) {
    if (pcmd != nullptr) model.set_pcmd(*pcmd);  // the controller resends it
    model.step(kDt);
  }
}

BebopFlightModel hovering_drone(BebopModel params = {}) {
  BebopFlightModel model(params, Vec3(0, 0, 0), 0.0);
  EXPECT_TRUE(model.take_off());
  fly(model, 4.0);
  EXPECT_EQ(model.state().flying_state, FlyingState::Hovering);
  return model;
}

TEST(BebopFlightModel, TakeOffClimbsToAHoverAndIsIgnoredOnceAirborne) {
  BebopFlightModel model({}, Vec3(3, 4, 0), 0.0);
  EXPECT_FALSE(model.land()) << "landing on the ground is ignored";
  ASSERT_TRUE(model.take_off());
  EXPECT_EQ(model.state().flying_state, FlyingState::TakingOff);
  fly(model, 4.0);
  EXPECT_EQ(model.state().flying_state, FlyingState::Hovering);
  EXPECT_NEAR(model.state().position.z(), 1.0, 0.15);
  EXPECT_NEAR(model.state().position.x(), 3.0, 1e-9);
  EXPECT_FALSE(model.take_off());
}

TEST(BebopFlightModel, FullPitchReachesTheDragLimitedTopSpeedForward) {
  BebopModel params;
  BebopFlightModel model = hovering_drone(params);
  const arsdk::Pcmd forward{1, 0, 100, 0, 0, 0};
  fly(model, 25.0, &forward);
  const double top = 9.81 * std::tan(params.max_tilt) / params.drag;
  EXPECT_NEAR(model.state().velocity.x(), top, 0.05 * top);
  EXPECT_NEAR(model.state().velocity.y(), 0.0, 1e-6);
  EXPECT_EQ(model.state().flying_state, FlyingState::Flying);
  EXPECT_NEAR(model.state().forward_tilt, params.max_tilt, 1e-3) << "the tilt limit holds";
}

TEST(BebopFlightModel, WhenPcmdStopsItBrakesToAHover) {
  BebopFlightModel model = hovering_drone();
  const arsdk::Pcmd forward{1, 0, 100, 0, 0, 0};
  fly(model, 3.0, &forward);
  ASSERT_GT(model.state().velocity.norm(), 3.0);
  fly(model, 6.0);  // no more PCMD: the timeout, then the brake
  EXPECT_LT(model.state().velocity.norm(), 0.3);
  EXPECT_EQ(model.state().flying_state, FlyingState::Hovering);
}

TEST(BebopFlightModel, RollGazAndYawFollowTheirPercentages) {
  BebopModel params;
  BebopFlightModel model = hovering_drone(params);
  const arsdk::Pcmd right{1, 50, 0, 0, 0, 0};
  fly(model, 2.0, &right);
  EXPECT_LT(model.state().velocity.y(), -0.5) << "facing +x, right is -y";
  BebopFlightModel climber = hovering_drone(params);
  const arsdk::Pcmd up{0, 0, 0, 0, 100, 0};
  fly(climber, 2.0, &up);
  EXPECT_NEAR(climber.state().velocity.z(), params.max_vertical_speed, 0.01);
  BebopFlightModel turner = hovering_drone(params);
  const arsdk::Pcmd clockwise{0, 0, 0, 50, 0, 0};
  fly(turner, 1.0, &clockwise);
  EXPECT_NEAR(turner.state().yaw, -0.5 * params.max_rotation_speed, 0.02) << "clockwise lowers the ENU heading";
  EXPECT_LT(turner.state().velocity.head<2>().norm(), 0.05) << "flag 0: roll and pitch ignored";
}

TEST(BebopFlightModel, LandingAndEmergencyEndOnTheGround) {
  BebopFlightModel model = hovering_drone();
  ASSERT_TRUE(model.land());
  fly(model, 3.0);
  EXPECT_EQ(model.state().flying_state, FlyingState::Landed);
  EXPECT_DOUBLE_EQ(model.state().position.z(), 0.0);

  BebopFlightModel falling = hovering_drone();
  const arsdk::Pcmd up{0, 0, 0, 0, 100, 0};
  fly(falling, 3.0, &up);
  const double height = falling.state().position.z();
  falling.emergency();
  EXPECT_EQ(falling.state().flying_state, FlyingState::Emergency);
  fly(falling, std::sqrt(2.0 * height / 9.81) * 0.8);
  EXPECT_EQ(falling.state().flying_state, FlyingState::Emergency) << "still falling";
  fly(falling, 1.0);
  EXPECT_EQ(falling.state().flying_state, FlyingState::Landed);
}

TEST(BebopFlightModel, GimbalSlewsWithinItsRange) {
  BebopFlightModel model({}, Vec3::Zero(), 0.0);
  model.set_camera(-120.0, 90.0);
  fly(model, 0.1);
  EXPECT_NEAR(model.state().camera_tilt, -deg_to_rad(18.0), 1e-6) << "180 deg/s for 0.1 s";
  fly(model, 1.0);
  EXPECT_NEAR(rad_to_deg(model.state().camera_tilt), -83.0, 1e-6);
  EXPECT_NEAR(rad_to_deg(model.state().camera_pan), 35.0, 1e-6);
}

TEST(BebopFlightModel, AnEmptyBatteryLands) {
  BebopModel params;
  params.flight_time = 5.0;
  BebopFlightModel model = hovering_drone(params);
  fly(model, 6.0);
  EXPECT_EQ(model.state().flying_state, FlyingState::Landed);
  EXPECT_DOUBLE_EQ(model.state().battery, 0.0);
  EXPECT_FALSE(model.take_off());
}

// Steps the emulator in real time on its own thread, as the bench's clock would.
class RealTimeClock {
 public:
  explicit RealTimeClock(BebopEmulator& emulator)
      : thread_([this, &emulator] {
          double t = 0.0;
          const auto start = std::chrono::steady_clock::now();
          while (running_) {
            t += kDt;
            emulator.step(t, kDt);
            std::this_thread::sleep_until(start + std::chrono::duration<double>(t));
          }
        }) {}
  ~RealTimeClock() {
    running_ = false;
    thread_.join();
  }

 private:
  std::atomic<bool> running_{true};
  std::thread thread_;
};

TEST(BebopEmulator, TheOnboardAutopilotFliesItOverLoopback) {
  GeoOrigin origin;
  BebopEmulator emulator({}, Vec3(5.0, -2.0, 0.0), 0.0, origin);
  BebopConfig config;
  config.drone = net::Endpoint{"127.0.0.1", emulator.discovery_port()};
  config.origin = origin;
  BebopAutopilot autopilot(config);
  RealTimeClock clock(emulator);
  autopilot.connect();
  ASSERT_EQ(autopilot.take_off().get(), CommandOutcome::Acknowledged);
  autopilot.set_piloting(PilotingCommand{0, 0, 0, 50});
  std::this_thread::sleep_for(2500ms);
  const Telemetry telemetry = autopilot.telemetry();
  const BebopState truth = emulator.state();
  ASSERT_TRUE(telemetry.flying_state && telemetry.position && telemetry.altitude && telemetry.velocity);
  EXPECT_EQ(*telemetry.flying_state, FlyingState::Flying) << "climbing on gaz";
  EXPECT_GT(truth.position.z(), 1.2);
  EXPECT_NEAR(*telemetry.altitude, truth.position.z(), 0.4) << "altitude reported at 5 Hz";
  EXPECT_NEAR(telemetry.position->x(), 5.0, 0.05);
  EXPECT_NEAR(telemetry.position->y(), -2.0, 0.05);
  EXPECT_GT(emulator.statistics().pcmd_received, 30U);
  ASSERT_EQ(autopilot.land().get(), CommandOutcome::Acknowledged);
}

// A hand-made controller: the JSON handshake, then raw UDP.
struct RawController {
  net::UdpSocket socket = net::UdpSocket::bind("127.0.0.1", 0);
  net::Endpoint drone;
  explicit RawController(std::uint16_t discovery_port) {
    const net::TcpStream discovery = net::TcpStream::connect({"127.0.0.1", discovery_port}, 1000ms);
    discovery.write_all(nlohmann::json{{"d2c_port", socket.local_port()}, {"controller_type", "test"}}.dump() + '\0');
    const nlohmann::json answer = nlohmann::json::parse(discovery.read_message(1000ms));
    EXPECT_EQ(answer.at("status"), 0);
    drone = net::Endpoint{"127.0.0.1", answer.at("c2d_port").get<std::uint16_t>()};
  }
};

TEST(BebopEmulator, BadCommandsAreCountedAndIgnored) {
  BebopEmulator emulator({}, Vec3::Zero(), 0.0, GeoOrigin{});
  RawController controller(emulator.discovery_port());
  const net::UdpSocket& socket = controller.socket;
  const net::Endpoint& drone = controller.drone;
  std::vector<std::uint8_t> takeoff_with_junk = arsdk::encode_command(arsdk::command::kTakeOff);
  takeoff_with_junk.push_back(1);
  std::vector<std::uint8_t> short_pcmd = arsdk::encode_pcmd({});
  short_pcmd.pop_back();
  std::uint8_t sequence = 0;
  for (const auto& payload : {takeoff_with_junk, short_pcmd, std::vector<std::uint8_t>{1, 9, 9, 0}}) {
    socket.send_to(arsdk::encode({arsdk::FrameType::Data, arsdk::buffer::kCommandNoAck, sequence++, payload}), drone);
  }
  socket.send_to(std::vector<std::uint8_t>{4, 11, 0, 200, 0, 0, 0}, drone);  // size past the datagram
  // The bad datagram is sent last, so wait for it too: the commands can all be counted before it is read.
  const auto all_seen = [&] {
    return emulator.statistics().commands_received >= 3 && emulator.link().statistics().session.malformed_datagrams >= 1;
  };
  for (int i = 0; i < 400 && !all_seen(); ++i) std::this_thread::sleep_for(5ms);
  const BebopEmulatorStatistics statistics = emulator.statistics();
  EXPECT_EQ(statistics.commands_received, 3U);
  EXPECT_EQ(statistics.malformed_commands, 2U);
  EXPECT_EQ(statistics.unknown_commands, 1U);
  EXPECT_EQ(emulator.link().statistics().session.malformed_datagrams, 1U);
  EXPECT_EQ(emulator.state().flying_state, FlyingState::Landed) << "a malformed TakeOff does not take off";
}


TEST(BebopEmulator, DiscoveryServesAControllerWhileIdleConnectionsAreOpen) {
  BebopEmulator emulator({}, Vec3::Zero(), 0.0, GeoOrigin{});
  // Ten connections that never send their request: each was waited for 2 s in turn, so a
  // controller behind them (whose own timeout is 1 s) was never answered.
  std::vector<net::TcpStream> idle;
  idle.reserve(10);
  for (int i = 0; i < 10; ++i) idle.push_back(net::TcpStream::connect({"127.0.0.1", emulator.discovery_port()}, 1000ms));
  std::this_thread::sleep_for(50ms);  // all accepted before the controller comes
  const RawController controller(emulator.discovery_port());  // answers within 1000 ms, or throws
  EXPECT_NE(controller.drone.port, 0);
  EXPECT_EQ(emulator.link().statistics().handshakes, 1U);
}

TEST(BebopEmulator, AcksTakeOffWithTheGoldenFrameWithinATick) {
  BebopEmulator emulator({}, Vec3::Zero(), 0.0, GeoOrigin{});
  RawController controller(emulator.discovery_port());
  // TakeOff on buffer 11, sequence 0: the codec tests' golden frame.
  const std::vector<std::uint8_t> takeoff{0x04, 0x0B, 0x00, 0x0B, 0x00, 0x00, 0x00, 0x01, 0x00, 0x01, 0x00};
  const auto sent = std::chrono::steady_clock::now();
  controller.socket.send_to(takeoff, controller.drone);
  // Its ack: type 1 on buffer 128 + 11 = 139, the ack buffer's own sequence 0, payload the acked sequence.
  const std::vector<std::uint8_t> golden_ack{0x01, 0x8B, 0x00, 0x08, 0x00, 0x00, 0x00, 0x00};
  std::optional<net::Datagram> reply;
  for (int i = 0; i < 20 && !reply; ++i) {
    reply = controller.socket.receive(100ms);
    if (reply && reply->bytes != golden_ack) reply.reset();  // events (flying state) may come first
  }
  ASSERT_TRUE(reply.has_value()) << "no ack";
  EXPECT_LT(std::chrono::steady_clock::now() - sent, 50ms) << "acked within a tick of the link (10 ms) on loopback";
  emulator.link().drain();  // the ack goes out before the command runs: let the handler finish
  emulator.step(0.005, 0.005);
  EXPECT_EQ(emulator.state().flying_state, FlyingState::TakingOff);
}

TEST(BebopEmulator, FaultHooksFreezeTelemetryAndDropFrames) {
  BebopEmulator emulator({}, Vec3::Zero(), 0.0, GeoOrigin{});
  RawController controller(emulator.discovery_port());
  const auto drain = [&] {
    int datagrams = 0;
    while (controller.socket.receive(30ms)) ++datagrams;
    return datagrams;
  };
  for (int i = 1; i <= 200; ++i) emulator.step(i * 0.005, 0.005);  // 1 s: 5 attitude rounds, a GPS fix
  EXPECT_GE(drain(), 15);
  emulator.freeze_telemetry(true);
  for (int i = 201; i <= 400; ++i) emulator.step(i * 0.005, 0.005);
  EXPECT_EQ(drain(), 0) << "frozen";
  emulator.freeze_telemetry(false);
  emulator.link().set_outgoing_filter(BebopLinkServer::drop_fraction(0.5, 7));
  for (int i = 401; i <= 2400; ++i) emulator.step(i * 0.005, 0.005);  // 10 s: about 160 datagrams
  const int received = drain();
  const auto dropped = emulator.link().statistics().dropped_outgoing;
  EXPECT_NEAR(static_cast<double>(dropped) / static_cast<double>(dropped + static_cast<std::uint64_t>(received)), 0.5, 0.12);
}

}  // namespace
}  // namespace cinemesh::hil
