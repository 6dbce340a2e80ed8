// The gate of every received DDS sample: good ones pass whole, bad ones are named.

#include "cinemesh/common/messages.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace cinemesh::msg {
namespace {

const Limits kLimits;
constexpr double kNow = 100.0;

TEST(Messages, APlanRoundTripsThroughItsCStruct) {
  Plan plan;
  plan.master = 1;
  plan.planner = 3;
  plan.counter = 7;
  plan.stamp = 99.9;
  plan.step_dt = 2.0;
  plan.total_cost = 3.5;
  plan.drones[0] = {Vec3(1, 2, 3), Vec3(4, 5, 6)};
  plan.drones[2] = {Vec3(-1, -2, 3)};
  plan.wall_stamp = 1.7e9;
  const PlanMessage message(plan);
  std::string why;
  const std::optional<Plan> back = accept(message.get(), kNow, kLimits, why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(back->counter, 7U);
  EXPECT_EQ(back->planner, 3);
  EXPECT_EQ(back->wall_stamp, 1.7e9);
  ASSERT_EQ(back->drones.size(), 2U);
  EXPECT_TRUE(back->drones.at(0)[1].isApprox(Vec3(4, 5, 6)));
  EXPECT_TRUE(back->drones.at(2)[0].isApprox(Vec3(-1, -2, 3)));
}

TEST(Messages, BadPlansAreRejectedWithTheReason) {
  Plan plan;
  plan.stamp = kNow;
  plan.drones[0] = {Vec3(1, 2, 3)};
  const auto reason = [&](const Plan& p) {
    const PlanMessage message(p);
    std::string why;
    EXPECT_FALSE(accept(message.get(), kNow, kLimits, why).has_value());
    return why;
  };
  Plan nan_point = plan;
  nan_point.drones[0][0].y() = std::nan("");
  EXPECT_EQ(reason(nan_point), "waypoints[0] is not finite");
  Plan far = plan;
  far.drones[0][0].x() = 1e7;
  EXPECT_EQ(reason(far), "waypoints[0] is out of range");
  Plan stale = plan;
  stale.stamp = kNow - 5.0;
  EXPECT_NE(reason(stale).find("stale stamp"), std::string::npos);
  Plan future = plan;
  future.stamp = kNow + 3.0;
  EXPECT_NE(reason(future).find("in the future"), std::string::npos);
  Plan bad_id = plan;
  bad_id.drones[40] = {Vec3(0, 0, 1)};
  EXPECT_EQ(reason(bad_id), "drones[].drone 40 is not in 0..15");
  Plan empty = plan;
  empty.drones.clear();
  EXPECT_EQ(reason(empty), "drones has 0 entries, expected 1..16");
  Plan zero_step = plan;
  zero_step.step_dt = 0.0;
  EXPECT_EQ(reason(zero_step), "step_dt must be in (0, 10] s");
  Plan bad_wall_clock = plan;
  bad_wall_clock.wall_stamp = INFINITY;
  EXPECT_EQ(reason(bad_wall_clock), "wall_stamp is not finite");
  Plan bad_planner = plan;
  bad_planner.planner = -2;
  EXPECT_EQ(reason(bad_planner), "planner -2 is neither the master (0) nor a drone's standby (1..16)");
  Plan no_waypoints = plan;
  no_waypoints.drones[0].clear();
  EXPECT_EQ(reason(no_waypoints), "waypoints has 0 entries, expected 1..32");
}

TEST(Messages, DroneStatesTrajectoriesAndForecasts) {
  DroneState state{3, kNow, Vec3(1, 2, 3), Vec3(0.5, 0, 0), 0.3, 2, 80};
  std::string why;
  const auto back = accept(to_message(state), kNow, kLimits, why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(back->drone, 3);
  EXPECT_TRUE(back->velocity.isApprox(Vec3(0.5, 0, 0)));
  state.flying_state = 12;
  EXPECT_FALSE(accept(to_message(state), kNow, kLimits, why));
  EXPECT_EQ(why, "flying_state 12 is not an ARSDK3 flying state");
  state.flying_state = 2;
  state.yaw = INFINITY;
  EXPECT_FALSE(accept(to_message(state), kNow, kLimits, why));
  EXPECT_EQ(why, "yaw is not finite");

  TimedPoints trajectory{1, 4, kNow, 0.5, 0.0, std::vector<Vec3>(21, Vec3(1, 1, 3))};
  EXPECT_TRUE(accept(TrajectoryMessage(trajectory).get(), kNow, kLimits, why)) << why;
  trajectory.dt = -0.5;
  EXPECT_FALSE(accept(TrajectoryMessage(trajectory).get(), kNow, kLimits, why));
  EXPECT_EQ(why, "dt must be in (0, 10] s");
  trajectory.dt = 0.5;
  trajectory.points.resize(65, Vec3::Zero());
  EXPECT_FALSE(accept(TrajectoryMessage(trajectory).get(), kNow, kLimits, why));
  EXPECT_EQ(why, "waypoints has 65 entries, expected 1..64");

  TimedPoints forecast{-1, 9, kNow, 0.5, 1.0, {Vec3(0, 0, 0.9), Vec3(0.7, 0, 0.9)}};
  const auto fused = accept(ForecastMessage(forecast).get(), kNow, kLimits, why);
  ASSERT_TRUE(fused) << why;
  EXPECT_DOUBLE_EQ(fused->heading, 1.0);
  EXPECT_EQ(fused->counter, 9U);
  forecast.id = -2;
  EXPECT_FALSE(accept(ForecastMessage(forecast).get(), kNow, kLimits, why));
  EXPECT_NE(why.find("source -2"), std::string::npos);
  forecast.id = -1;
  forecast.seen_by = 40;
  EXPECT_FALSE(accept(ForecastMessage(forecast).get(), kNow, kLimits, why));
  EXPECT_NE(why.find("seen_by 40"), std::string::npos) << why;
}

TEST(Messages, AFailsafeModeOutOfRangeIsRejected) {
  DroneState state{0, kNow, Vec3(1, 2, 3), Vec3::Zero(), 0.0, 2, 80, 4};
  std::string why;
  EXPECT_TRUE(accept(to_message(state), kNow, kLimits, why)) << why;
  state.failsafe = 5;
  EXPECT_FALSE(accept(to_message(state), kNow, kLimits, why));
  EXPECT_EQ(why, "failsafe 5 is not a failsafe mode (0..4)");
}

TEST(Messages, OperatorAndPlannerSettingsRoundTripAndBadNamesAreRejected) {
  OperatorSettings wanted{7, "director", {}, 1.0e9};
  wanted.settings.weights.visibility = 30.0;
  wanted.settings.pinned_camera = 2;
  std::string why;
  const auto back = accept(to_message(wanted), why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(back->counter, 7U);
  EXPECT_EQ(back->operator_name, "director");
  EXPECT_EQ(back->settings, wanted.settings);

  cinemesh_msg_OperatorSettings raw = to_message(wanted);
  raw.operator_name[3] = '\n';
  EXPECT_FALSE(accept(raw, why));
  EXPECT_EQ(why, "operator_name holds characters other than printable ASCII");
  std::fill(std::begin(raw.operator_name), std::end(raw.operator_name), 'x');
  EXPECT_FALSE(accept(raw, why));
  EXPECT_EQ(why, "operator_name is not terminated");
  raw = to_message(wanted);
  raw.weights.prior = NAN;
  EXPECT_FALSE(accept(raw, why));

  const PlannerSettings applied{1, 4, 7, "director", wanted.settings, kNow};
  const auto planner = accept(to_message(applied), why);
  ASSERT_TRUE(planner) << why;
  EXPECT_EQ(planner->planner, 1);
  EXPECT_EQ(planner->version, 4U);
  EXPECT_EQ(planner->settings, wanted.settings);
  const PlannerSettings too_long_name{0, 1, 0, std::string(40, 'a'), {}, kNow};
  EXPECT_EQ(accept(to_message(too_long_name), why)->changed_by.size(), 32U) << "names are cut to the IDL's bound";
}

TEST(Messages, ACameraImageMustBeAJpeg) {
  CameraImage image{1, kNow, {0xFF, 0xD8, 0xFF, 0xE0, 0x00}, {}};
  std::string why;
  const auto back = accept(CameraImageMessage(image).get(), kNow, kLimits, why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(back->jpeg, image.jpeg);
  image.jpeg = {'G', 'I', 'F', '8'};
  EXPECT_FALSE(accept(CameraImageMessage(image).get(), kNow, kLimits, why));
  EXPECT_EQ(why, "jpeg does not start with a JPEG start-of-image marker");
}

TEST(Messages, ACameraImageCarriesThePeopleInItsFrame) {
  CameraImage image{1, kNow, {0xFF, 0xD8, 0xFF, 0xE0, 0x00}, {{3, 10, 20, 30, 90, false}, {7, 200.5, 40, 35, 100, true}}};
  std::string why;
  const auto back = accept(CameraImageMessage(image).get(), kNow, kLimits, why);
  ASSERT_TRUE(back) << why;
  ASSERT_EQ(back->people.size(), 2U);
  EXPECT_EQ(back->people[1].id, 7);
  EXPECT_DOUBLE_EQ(back->people[1].x, 200.5);
  EXPECT_TRUE(back->people[1].actor);
  EXPECT_FALSE(back->people[0].actor);
  image.people[0].height = 0.0;
  EXPECT_FALSE(accept(CameraImageMessage(image).get(), kNow, kLimits, why));
  EXPECT_NE(why.find("people[0]"), std::string::npos) << why;
  image.people.assign(kMaxCameraPeople + 4, {1, 0, 0, 10, 20, false});
  const auto capped = accept(CameraImageMessage(image).get(), kNow, kLimits, why);
  ASSERT_TRUE(capped) << why;
  EXPECT_EQ(capped->people.size(), kMaxCameraPeople) << "cut to the IDL's bound";
}

TEST(Messages, AnOperatorsPickTravelsInTheMissionState) {
  MissionCommand select{9, MissionCommandKind::Select, 2, "ana", kNow, 5, 412.0, 230.5};
  std::string why;
  const auto command = accept(to_message(select), why);
  ASSERT_TRUE(command) << why;
  EXPECT_EQ(command->command, MissionCommandKind::Select);
  EXPECT_EQ(command->person, 5);
  EXPECT_DOUBLE_EQ(command->y, 230.5);
  MissionState state;
  state.selection = {3, 2, 5, 412.0, 230.5, 17.25};
  const auto back = accept(MissionStateMessage(state).get(), why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(back->selection, state.selection);
  state.selection.drone = -1;
  EXPECT_FALSE(accept(MissionStateMessage(state).get(), why));
  EXPECT_NE(why.find("selection.drone"), std::string::npos) << why;
  select.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(accept(to_message(select), why));
  EXPECT_NE(why.find("click"), std::string::npos) << why;
}

TEST(Messages, AStandbysMissionStateSaysTheMasterDecidedThePhaseItFollows) {
  MissionState state;
  state.planner = 1;           // drone 0's standby wrote it
  state.phase_decided_by = 0;  // the master put the mission in its phase
  state.phase_reason = "land-all from operator";
  std::string why;
  const auto back = accept(MissionStateMessage(state).get(), why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(back->planner, 1);
  EXPECT_EQ(back->phase_decided_by, 0);
  state.phase_decided_by = 40;
  EXPECT_FALSE(accept(MissionStateMessage(state).get(), why));
  EXPECT_NE(why.find("planner 40"), std::string::npos) << why;
  for (const int planner : {0, 1, 16}) EXPECT_EQ(planner_named(planner_name(planner)), planner) << planner_name(planner);
  for (const char* name : {"", "standby-", "standby-x", "standby-16", "standby--1", "masters", "standby-1 "}) {
    EXPECT_FALSE(planner_named(name)) << name;
  }
}

TEST(Messages, ActorObservationsAreCheckedBeforeFusion) {
  ActorObservation seen{2, kNow, kNow - 0.02, true, ActorRay{Vec3(1, 2, 3), Vec3(0, 2, 0), 0.2, 0.8}, 0.0};
  std::string why;
  const auto back = accept(to_message(seen), kNow, kLimits, why);
  ASSERT_TRUE(back) << why;
  EXPECT_TRUE(back->ray.direction.isApprox(Vec3(0, 1, 0))) << "made a unit vector";
  EXPECT_DOUBLE_EQ(back->ray.confidence, 0.8) << "the detection's confidence rides on the ray";
  EXPECT_DOUBLE_EQ(back->frame_stamp, kNow - 0.02);
  ActorObservation unseen{2, kNow, -1.0, false, ActorRay{Vec3::Zero(), Vec3::Zero(), 0.0, 0.0}, 0.0};
  EXPECT_TRUE(accept(to_message(unseen), kNow, kLimits, why)) << "no ray to check without a sighting: " << why;
  const auto rejected = [&](const ActorObservation& o) { return !accept(to_message(o), kNow, kLimits, why).has_value(); };
  ActorObservation bad = seen;
  bad.ray.direction = Vec3::Zero();
  EXPECT_TRUE(rejected(bad));
  EXPECT_EQ(why, "direction is not a direction (zero length)");
  bad = seen;
  bad.ray.confidence = 1.5;
  EXPECT_TRUE(rejected(bad));
  EXPECT_NE(why.find("confidence"), std::string::npos);
  bad = seen;
  bad.ray.angular_height = -0.1;
  EXPECT_TRUE(rejected(bad));
  EXPECT_NE(why.find("angular_height"), std::string::npos);
  bad = seen;
  bad.quality = 1.2;
  EXPECT_TRUE(rejected(bad));
  EXPECT_NE(why.find("quality"), std::string::npos);
  bad = seen;
  bad.shot_type = -2;
  EXPECT_TRUE(rejected(bad));
  EXPECT_NE(why.find("shot_type"), std::string::npos);
  bad = seen;
  bad.clear_ahead_s = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(rejected(bad)) << "none foreseen travels as a negative number, never as infinity";
  bad = seen;
  bad.frame_stamp = kNow + 1.0;
  EXPECT_TRUE(rejected(bad));
  EXPECT_EQ(why, "frame_stamp is after the stamp: a frame from the future");
  bad = seen;
  bad.drone = 16;
  EXPECT_TRUE(rejected(bad));
}

TEST(Messages, RejectionsAreCountedByTopicAndReason) {
  Rejections rejections;
  rejections.add("plan", "stale stamp");
  rejections.add("plan", "stale stamp");
  rejections.add("drone_state", "yaw is not finite");
  EXPECT_EQ(rejections.total(), 3U);
  EXPECT_EQ(rejections.counts().at("plan: stale stamp"), 2U);
  rejections.add("drone_state", "stamp 9.98 s in the future");
  rejections.add("drone_state", "stamp 1.5e-3 s in the future");
  EXPECT_EQ(rejections.counts().at("drone_state: stamp N s in the future"), 2U) << "one kind, whatever the numbers";
  EXPECT_EQ(rejections.examples().at("drone_state: stamp N s in the future"), "stamp 9.98 s in the future");
  EXPECT_EQ(rejections.by_topic().at("drone_state"), 3U);
  EXPECT_EQ(rejections.by_topic().at("plan"), 2U);
}

TEST(Messages, DirectorCutsAreCheckedBeforeTheyAreShown) {
  const DirectorCut cut{1, 42, kNow - 30.0, 2, 0.7, 5, 3, 0.55, true};
  std::string why;
  const auto back = accept(to_message(cut), kLimits, why);
  ASSERT_TRUE(back) << why << ": a cut of any age (a console that joins late is given it)";
  EXPECT_EQ(back->planner, 1);
  EXPECT_EQ(back->counter, 42U);
  EXPECT_EQ(back->camera, 2);
  EXPECT_EQ(back->reason, 3);
  EXPECT_DOUBLE_EQ(back->ended_score, 0.55);
  EXPECT_TRUE(back->ended_pinned);
  DirectorCut end = cut;
  end.camera = -1;
  EXPECT_TRUE(accept(to_message(end), kLimits, why)) << "the film's end: " << why;
  const auto refused = [&](const DirectorCut& c, const char* word) {
    const bool no = !accept(to_message(c), kLimits, why).has_value();
    return no && why.find(word) != std::string::npos;
  };
  DirectorCut bad = cut;
  bad.camera = 16;
  EXPECT_TRUE(refused(bad, "camera"));
  bad = cut;
  bad.reason = kLastCutReason + 1;
  EXPECT_TRUE(refused(bad, "reason"));
  bad = cut;
  bad.score = std::nan("");
  EXPECT_TRUE(refused(bad, "score"));
  bad = cut;
  bad.ended_score = -0.1;
  EXPECT_TRUE(refused(bad, "score"));
  bad = cut;
  bad.shot_type = kLastShotType + 1;
  EXPECT_TRUE(refused(bad, "shot_type"));
  bad = cut;
  bad.planner = 17;
  EXPECT_TRUE(refused(bad, "planner"));
  cinemesh_msg_DirectorCut other_film = to_message(cut);
  other_film.director = 3;
  EXPECT_FALSE(accept(other_film, kLimits, why));
  EXPECT_NE(why.find("director"), std::string::npos);
}

}  // namespace
}  // namespace cinemesh::msg
