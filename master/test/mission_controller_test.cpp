#include "cinemesh/master/mission_controller.hpp"

#include <gtest/gtest.h>

namespace cinemesh {
namespace {

constexpr int kLanded = 0, kHovering = 2, kEmergency = 5;

MissionConfig two_drones(bool automatic) {
  MissionConfig config;
  config.starts = {Vec3(0, 0, 3), Vec3(5, 0, 4)};
  config.shoot_duration = 10.0;
  config.automatic = automatic;
  return config;
}

/// Both drones on the ground below their starts, fixed, full, the actor seen.
MissionInputs on_the_ground(double t) {
  MissionInputs in;
  in.time = t;
  in.actor_seen = true;
  in.drones = {DroneReport{true, Vec3(0, 0, 0), kLanded, 90, true}, DroneReport{true, Vec3(5, 0, 0), kLanded, 90, true}};
  return in;
}

MissionInputs at_starts(double t, int flying_state = kHovering) {
  MissionInputs in = on_the_ground(t);
  in.drones[0].position = Vec3(0, 0, 3);
  in.drones[1].position = Vec3(5, 0, 4);
  for (DroneReport& d : in.drones) d.flying_state = flying_state;
  return in;
}

TEST(MissionController, AnAutomaticFlightGoesThroughEveryPhase) {
  MissionController mission(two_drones(true), "master");
  EXPECT_EQ(mission.phase(), MissionPhase::Preflight);
  EXPECT_FALSE(mission.update(on_the_ground(0.0))) << "go must hold half a second, then the next whole second";
  EXPECT_FALSE(mission.update(on_the_ground(0.98)));
  EXPECT_TRUE(mission.update(on_the_ground(1.0)));
  EXPECT_EQ(mission.phase(), MissionPhase::TakeOff);
  EXPECT_TRUE(mission.home(1).has_value());
  MissionInputs up = on_the_ground(2.0);
  for (DroneReport& d : up.drones) d.flying_state = kHovering;
  EXPECT_TRUE(mission.update(up));
  EXPECT_EQ(mission.phase(), MissionPhase::Climb);
  EXPECT_FALSE(mission.update(up));  // not at the starts yet
  EXPECT_TRUE(mission.update(at_starts(5.0)));
  EXPECT_EQ(mission.phase(), MissionPhase::Shoot);
  ASSERT_TRUE(mission.shoot_start().has_value());
  EXPECT_DOUBLE_EQ(*mission.shoot_start(), 5.0);
  EXPECT_FALSE(mission.update(at_starts(14.9)));
  EXPECT_TRUE(mission.update(at_starts(15.0)));
  EXPECT_EQ(mission.phase(), MissionPhase::Return);
  EXPECT_TRUE(mission.update(at_starts(20.0)));
  EXPECT_EQ(mission.phase(), MissionPhase::Land);
  EXPECT_TRUE(mission.update(on_the_ground(25.0)));
  EXPECT_EQ(mission.phase(), MissionPhase::Done);
  EXPECT_TRUE(mission.all_landed());
  ASSERT_EQ(mission.phases().size(), 7U);
  EXPECT_EQ(mission.phases()[3].phase, MissionPhase::Shoot);
  EXPECT_EQ(mission.phases()[3].decided_by, "master");
}

TEST(MissionController, TheReturnEndsOverTheTakeOffSpotsEvenALittleHigh) {
  MissionController mission(two_drones(true), "master");
  mission.update(on_the_ground(0.0));
  mission.update(on_the_ground(1.0));
  mission.update(at_starts(1.5));
  mission.update(at_starts(2.0));
  mission.update(at_starts(12.0));
  ASSERT_EQ(mission.phase(), MissionPhase::Return);
  MissionInputs high = at_starts(20.0);
  high.drones[1].position.z() += 1.2;  // a crown beside its spot keeps it up
  high.drones[0].position.x() += 0.8;  // not over its spot yet
  EXPECT_FALSE(mission.update(high));
  high.drones[0].position.x() -= 0.8;
  EXPECT_TRUE(mission.update(high));
  EXPECT_EQ(mission.phase(), MissionPhase::Land);
}

TEST(MissionController, WaitsForTheOperatorUnlessAutomatic) {
  MissionController mission(two_drones(false), "master");
  EXPECT_FALSE(mission.update(on_the_ground(0.0)));
  EXPECT_FALSE(mission.update(on_the_ground(100.0)));
  EXPECT_EQ(mission.phase(), MissionPhase::Preflight);
  EXPECT_TRUE(mission.command({1, MissionCommandKind::TakeOff, -1, "operator"}, on_the_ground(101.0)).accepted);
  EXPECT_EQ(mission.phase(), MissionPhase::TakeOff);
  mission.update(at_starts(103.0));
  EXPECT_EQ(mission.phase(), MissionPhase::Climb);
  EXPECT_FALSE(mission.update(at_starts(200.0)));  // at the starts, waiting for "shoot"
  const CommandRecord shoot = mission.command({2, MissionCommandKind::Shoot, -1, "operator"}, at_starts(201.0));
  EXPECT_TRUE(shoot.accepted) << shoot.outcome;
  EXPECT_EQ(mission.phase(), MissionPhase::Shoot);
  EXPECT_EQ(mission.phases().back().reason, "shoot from operator");
}

TEST(MissionController, AFlightThatNeverGetsGoEndsOnTheGround) {
  MissionConfig config = two_drones(true);
  config.preflight_timeout = 30.0;
  MissionController mission(config, "master");
  MissionInputs low = on_the_ground(0.0);
  low.drones[0].battery_percent = 10;
  EXPECT_FALSE(mission.update(low));
  low.time = 31.0;
  EXPECT_TRUE(mission.update(low));
  EXPECT_EQ(mission.phase(), MissionPhase::Done);
  EXPECT_NE(mission.phases().back().reason.find("nothing took off: battery: drone 0 at 10 %"), std::string::npos)
      << mission.phases().back().reason;
}

TEST(MissionController, TakeOffWithAFailingCheckIsRefusedNamingIt) {
  MissionController mission(two_drones(true), "master");
  MissionInputs low = on_the_ground(0.0);
  low.drones[1].battery_percent = 12;
  low.drones[0].position_fix = false;
  EXPECT_FALSE(mission.update(low));  // automatic, but no-go
  EXPECT_EQ(mission.phase(), MissionPhase::Preflight);
  const CommandRecord refused = mission.command({7, MissionCommandKind::TakeOff, -1, "operator"}, low);
  EXPECT_FALSE(refused.accepted);
  EXPECT_NE(refused.outcome.find("battery: drone 1 at 12 % (needs 30 %)"), std::string::npos) << refused.outcome;
  EXPECT_NE(refused.outcome.find("position fix: drone 0"), std::string::npos) << refused.outcome;
  EXPECT_EQ(mission.phase(), MissionPhase::Preflight);
  ASSERT_EQ(mission.commands().size(), 1U);
  EXPECT_EQ(mission.commands().front().command.id, 7U);
}

TEST(MissionController, PreflightNamesASilentDroneAndAnUnseenActor) {
  MissionController mission(two_drones(false), "master");
  MissionInputs in = on_the_ground(0.0);
  in.drones[1].reporting = false;
  in.actor_seen = false;
  const std::vector<PreflightCheck> checks = mission.preflight(in);
  EXPECT_FALSE(MissionController::go(checks));
  std::string failing;
  for (const PreflightCheck& c : checks) failing += c.ok ? "" : c.name + ": " + c.detail + "; ";
  EXPECT_NE(failing.find("drones reporting: drone 1"), std::string::npos) << failing;
  EXPECT_NE(failing.find("actor seen"), std::string::npos) << failing;
  EXPECT_NE(failing.find("home recorded: drone 0"), std::string::npos) << failing;  // not updated yet
}

TEST(MissionController, NonsenseCommandsAreRefusedAndChangeNothing) {
  MissionController mission(two_drones(false), "master");
  mission.update(on_the_ground(0.0));
  const auto refused = [&](const MissionCommand& c, const MissionInputs& in, const std::string& why) {
    const MissionPhase before = mission.phase();
    const std::vector<DroneOrder> orders = mission.orders();
    const CommandRecord r = mission.command(c, in);
    EXPECT_FALSE(r.accepted) << to_string(c.kind);
    EXPECT_NE(r.outcome.find(why), std::string::npos) << r.outcome;
    EXPECT_EQ(mission.phase(), before);
    EXPECT_EQ(mission.orders(), orders);
  };
  refused({1, MissionCommandKind::Shoot, -1, "op"}, on_the_ground(1.0), "shoot: the mission is in preflight");
  refused({2, MissionCommandKind::Hold, -1, "op"}, on_the_ground(1.0), "only a shoot can be held");
  refused({3, MissionCommandKind::LandAll, -1, "op"}, on_the_ground(1.0), "nothing is in the air");
  refused({4, MissionCommandKind::Land, 2, "op"}, on_the_ground(1.0), "drone 2 is not in the team (drones 0..1)");
  refused({5, MissionCommandKind::Emergency, -1, "op"}, on_the_ground(1.0), "drone -1 is not in the team");
  ASSERT_TRUE(mission.command({6, MissionCommandKind::TakeOff, -1, "op"}, on_the_ground(2.0)).accepted);
  refused({7, MissionCommandKind::TakeOff, -1, "op"}, on_the_ground(2.5), "the team took off already");
  mission.update(at_starts(3.0));
  EXPECT_EQ(mission.phase(), MissionPhase::Climb);
  // A shoot asked for on the way up is armed: it starts once the team is in place.
  const CommandRecord armed = mission.command({8, MissionCommandKind::Shoot, -1, "op"}, on_the_ground(3.5));
  EXPECT_TRUE(armed.accepted);
  EXPECT_NE(armed.outcome.find("shoot armed"), std::string::npos) << armed.outcome;
  EXPECT_EQ(mission.phase(), MissionPhase::Climb);
  refused({9, MissionCommandKind::Shoot, -1, "op"}, on_the_ground(3.6), "armed already");
  EXPECT_TRUE(mission.update(at_starts(4.0)));
  EXPECT_EQ(mission.phase(), MissionPhase::Shoot);
  EXPECT_EQ(mission.commands().size(), 9U);
}

TEST(MissionController, LandAllAndOneDronesOrders) {
  MissionController mission(two_drones(true), "master");
  mission.update(on_the_ground(0.0));
  mission.update(on_the_ground(1.0));
  mission.update(at_starts(1.5));
  mission.update(at_starts(2.0));
  ASSERT_EQ(mission.phase(), MissionPhase::Shoot);
  EXPECT_TRUE(mission.command({1, MissionCommandKind::Land, 1, "op"}, at_starts(3.0)).accepted);
  EXPECT_EQ(mission.orders()[1], DroneOrder::Land);
  EXPECT_EQ(mission.phase(), MissionPhase::Shoot);  // the others film on
  EXPECT_TRUE(mission.command({2, MissionCommandKind::Hold, -1, "op"}, at_starts(4.0)).accepted);
  EXPECT_EQ(mission.phase(), MissionPhase::Hold);
  EXPECT_TRUE(mission.command({3, MissionCommandKind::LandAll, -1, "op"}, at_starts(5.0)).accepted);
  EXPECT_EQ(mission.phase(), MissionPhase::Land);
  MissionInputs half = on_the_ground(6.0);
  half.drones[0].flying_state = kHovering;
  EXPECT_FALSE(mission.update(half));
  EXPECT_TRUE(mission.command({4, MissionCommandKind::Emergency, 0, "op"}, half).accepted);
  MissionInputs crashed = on_the_ground(7.0);
  crashed.drones[0].flying_state = kEmergency;
  EXPECT_TRUE(mission.update(crashed));
  EXPECT_EQ(mission.phase(), MissionPhase::Done);
  EXPECT_FALSE(mission.all_landed());
}

TEST(MissionController, AStandbyFollowsTheMasterThenGoesOnFromItsPhase) {
  MissionController standby(two_drones(true), "standby-0");
  standby.adopt({MissionPhase::Shoot, 4.0, 4.0, {DroneOrder::Fly, DroneOrder::Land}, "master", "shoot from operator", false,
                 {2, 1, 4, 300.0, 200.0, 3.5}},
                4.02);
  EXPECT_EQ(standby.phase(), MissionPhase::Shoot);
  EXPECT_EQ(standby.orders()[1], DroneOrder::Land);
  EXPECT_EQ(standby.selection().number, 2U) << "a standby taking over knows whom the operator picked";
  EXPECT_EQ(standby.phases().back().decided_by, "master") << "the master decided it, not the standby that follows";
  EXPECT_EQ(standby.phases().back().reason, "shoot from operator");
  EXPECT_FALSE(standby.update(at_starts(10.0)));  // the master is gone: the standby goes on
  EXPECT_TRUE(standby.update(at_starts(14.0)));
  EXPECT_EQ(standby.phase(), MissionPhase::Return);
  EXPECT_EQ(standby.phases().back().decided_by, "standby-0");
}

TEST(MissionController, AStandbyKeepsAShootTheOperatorArmed) {
  MissionController standby(two_drones(false), "standby-1");
  standby.adopt({MissionPhase::Climb, 2.0, std::nullopt, {DroneOrder::Fly, DroneOrder::Fly}, "master", "every drone in the air", true, {}}, 3.0);
  EXPECT_TRUE(standby.shoot_armed());
  EXPECT_TRUE(standby.update(at_starts(6.0))) << "the master died armed: the standby starts the shoot";
  EXPECT_EQ(standby.phase(), MissionPhase::Shoot);
}

}  // namespace
TEST(MissionController, TheOperatorPicksTheActorInADronesCameraInAnyPhaseButDone) {
  MissionController mission(two_drones(false), "master");
  const MissionCommand pick{1, MissionCommandKind::Select, 1, "op", 4, 420.0, 210.0};
  const CommandRecord first = mission.command(pick, on_the_ground(1.0));
  EXPECT_TRUE(first.accepted) << first.outcome;
  EXPECT_NE(first.outcome.find("drone 1's camera"), std::string::npos) << first.outcome;
  EXPECT_EQ(mission.selection(), (ActorSelection{1, 1, 4, 420.0, 210.0, 1.0}));
  EXPECT_EQ(mission.phase(), MissionPhase::Preflight) << "a pick changes no phase";
  EXPECT_EQ(mission.command({2, MissionCommandKind::Select, 1, "op", -1, 10.0, 20.0}, on_the_ground(2.0)).accepted, true);
  EXPECT_EQ(mission.selection().number, 2U);
  EXPECT_EQ(mission.selection().person, -1);
  const CommandRecord outside = mission.command({3, MissionCommandKind::Select, 1, "op", -1, -5.0, 20.0}, on_the_ground(3.0));
  EXPECT_FALSE(outside.accepted);
  EXPECT_NE(outside.outcome.find("outside the image"), std::string::npos) << outside.outcome;
  const CommandRecord nobody = mission.command({4, MissionCommandKind::Select, 5, "op", -1, 5.0, 20.0}, on_the_ground(3.0));
  EXPECT_FALSE(nobody.accepted);
  EXPECT_NE(nobody.outcome.find("not in the team"), std::string::npos) << nobody.outcome;
  EXPECT_EQ(mission.selection().number, 2U) << "a refused pick changes nothing";
}

}  // namespace cinemesh
