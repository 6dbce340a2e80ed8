// The onboard failsafe's escalation on a scripted timeline, and the command guard.

#include "cinemesh/onboard/failsafe.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace cinemesh {
namespace {

TEST(Failsafe, EscalatesFromTheLastShotToHoldToLandAndRecovers) {
  Failsafe failsafe;  // plan loss 1 s, land after 15 s, telemetry loss 1 s
  FailsafeInputs in;
  in.shot_end = 10.0;  // the last plan's waypoints run 10 s
  for (in.now = 0.0; in.now < 20.0; in.now += 0.02) {
    in.last_telemetry = in.now;
    if (in.now < 0.5) {
      in.last_plan = in.now;  // plans until 0.5 s, then none
    }
    const FailsafeMode mode = failsafe.update(in);
    if (in.now < 1.45) {
      EXPECT_EQ(mode, FailsafeMode::Nominal) << in.now;
    } else if (in.now > 1.55 && in.now < 9.95) {
      EXPECT_EQ(mode, FailsafeMode::LastShot) << in.now;
    } else if (in.now > 10.05 && in.now < 15.45) {
      EXPECT_EQ(mode, FailsafeMode::Hold) << in.now;
    } else if (in.now > 15.55) {
      EXPECT_EQ(mode, FailsafeMode::Land) << in.now;
    }
  }
  ASSERT_EQ(failsafe.transitions().size(), 3U);
  EXPECT_EQ(failsafe.transitions()[0].to, FailsafeMode::LastShot);
  EXPECT_NEAR(failsafe.transitions()[0].at, 1.5, 0.03);
  EXPECT_NE(failsafe.transitions()[0].reason.find("flying the last shot"), std::string::npos);
  EXPECT_EQ(failsafe.transitions()[1].to, FailsafeMode::Hold);
  EXPECT_NEAR(failsafe.transitions()[1].at, 10.0, 0.03);
  EXPECT_EQ(failsafe.transitions()[2].to, FailsafeMode::Land);
  EXPECT_NEAR(failsafe.transitions()[2].at, 15.5, 0.03);
  // Landing is final: a plan arriving now changes nothing.
  in.last_plan = in.now;
  EXPECT_EQ(failsafe.update(in), FailsafeMode::Land);
}

TEST(Failsafe, APlanBackInTimeReturnsToNominal) {
  Failsafe failsafe;
  FailsafeInputs in{3.0, 0.0, 10.0, 3.0};
  EXPECT_EQ(failsafe.update(in), FailsafeMode::LastShot);
  in.last_plan = in.now = 3.2;
  in.last_telemetry = 3.2;
  EXPECT_EQ(failsafe.update(in), FailsafeMode::Nominal);
  EXPECT_EQ(failsafe.transitions().back().reason, "plans are fresh again");
}

TEST(Failsafe, SilentTelemetryIsALostLinkUntilItAnswers) {
  FailsafeConfig config;
  config.telemetry_loss_s = 0.5;
  Failsafe failsafe(config);
  FailsafeInputs in{2.0, 2.0, 10.0, 1.4};
  EXPECT_EQ(failsafe.update(in), FailsafeMode::LinkLost);
  EXPECT_NE(failsafe.transitions().back().reason.find("no telemetry for 0.6 s (limit 0.5 s)"), std::string::npos);
  in.last_telemetry = 2.0;
  EXPECT_EQ(failsafe.update(in), FailsafeMode::Nominal);
  EXPECT_EQ(failsafe.transitions().back().reason, "telemetry is back");
  EXPECT_STREQ(to_string(FailsafeMode::LinkLost), "link-lost");
}

CommandLimits test_limits() {
  CommandLimits limits;
  limits.geofence = AlignedBox{Vec3(-10, -10, 1), Vec3(10, 10, 8)};
  limits.max_speed = 4.0;
  limits.max_tilt_percent = 80;
  return limits;
}

TEST(CommandGuard, InsideTheEnvelopeCommandsPassUnchanged) {
  GuardCounts counts;
  DroneEstimate state;
  state.position = Vec3(0, 0, 3);
  state.yaw = 0.7;
  const PilotingCommand wanted{30, -45, 20, -60};
  EXPECT_EQ(guard_command(wanted, state, test_limits(), counts), wanted);
  EXPECT_TRUE(counts.empty());
}

TEST(CommandGuard, CutsWhatLeavesTheFenceFloorOrCeiling) {
  GuardCounts counts;
  DroneEstimate state;
  state.position = Vec3(9.5, 0, 3);  // 0.5 m from the +x face
  state.yaw = 0.0;                   // facing +x: pitch forward pushes out
  PilotingCommand out = guard_command({20, 50, 0, 0}, state, test_limits(), counts);
  EXPECT_EQ(out.pitch, 0);
  EXPECT_EQ(out.roll, 20) << "sideways (along the face) is kept";
  EXPECT_EQ(counts["towards the geofence"], 1U);
  out = guard_command({0, -50, 0, 0}, state, test_limits(), counts);
  EXPECT_EQ(out.pitch, -50) << "back inside is allowed";
  // Facing +y, rolling right pushes towards +x.
  state.yaw = std::numbers::pi / 2;
  out = guard_command({40, 10, 0, 0}, state, test_limits(), counts);
  EXPECT_EQ(out.roll, 0);
  EXPECT_EQ(out.pitch, 10);
  state.position = Vec3(0, 0, 0.8);
  EXPECT_EQ(guard_command({0, 0, 0, -30}, state, test_limits(), counts).gaz, 0);
  EXPECT_EQ(guard_command({0, 0, 0, 30}, state, test_limits(), counts).gaz, 30);
  EXPECT_EQ(counts["below the floor"], 1U);
  state.position = Vec3(0, 0, 8.2);
  EXPECT_EQ(guard_command({0, 0, 0, 30}, state, test_limits(), counts).gaz, 0);
  EXPECT_EQ(counts["above the ceiling"], 1U);
}

TEST(CommandGuard, OverTheSpeedLimitOnlySlowingDownIsLeft) {
  GuardCounts counts;
  DroneEstimate state;
  state.position = Vec3(0, 0, 3);
  state.velocity = Vec3(5, 0, 0);  // over 4 m/s, towards +x
  state.yaw = 0.0;
  PilotingCommand out = guard_command({30, 60, 0, 0}, state, test_limits(), counts);
  EXPECT_EQ(out.pitch, 0) << "no more push along the velocity";
  EXPECT_EQ(out.roll, 30);
  EXPECT_EQ(counts["over the speed limit"], 1U);
  out = guard_command({0, -60, 0, 0}, state, test_limits(), counts);
  EXPECT_EQ(out.pitch, -60) << "braking is allowed";
}

TEST(CommandGuard, ClampsTiltAndHoversOnANonFiniteEstimate) {
  GuardCounts counts;
  DroneEstimate state;
  state.position = Vec3(0, 0, 3);
  PilotingCommand out = guard_command({100, -100, 50, 10}, state, test_limits(), counts);
  EXPECT_EQ(out.roll, 80);
  EXPECT_EQ(out.pitch, -80);
  EXPECT_EQ(out.yaw, 50);
  EXPECT_EQ(counts["tilt clamped"], 1U);
  state.velocity.x() = std::nan("");
  EXPECT_EQ(guard_command({10, 10, 10, 10}, state, test_limits(), counts), PilotingCommand{});
  EXPECT_EQ(counts["estimate not finite: hover"], 1U);
}

}  // namespace
}  // namespace cinemesh
