// The bench as judge, on airframes held where the test puts them, and the
// in-process flight's lock-step determinism.

#include "cinemesh/hil/bench.hpp"
#include "cinemesh/hil/in_process_flight.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <stdexcept>
#include <utility>

namespace cinemesh::hil {
namespace {

/// An airframe that stays where the test puts it.
class HeldAirframe final : public Airframe {
 public:
  HeldAirframe(BebopState state, int* crashes) : state_(std::move(state)), crashes_(crashes) {}
  void step(double, double) override {}
  BebopState state() const override { return state_; }
  void crash() override {
    state_.flying_state = arsdk::FlyingState::Emergency;
    ++*crashes_;
  }

 private:
  BebopState state_;
  int* crashes_;  // the test's counter: the bench owns the airframe
};

BebopState hovering_at(const Vec3& p, double yaw, double tilt = 0.0) {
  BebopState s;
  s.flying_state = arsdk::FlyingState::Hovering;
  s.position = p;
  s.yaw = yaw;
  s.camera_tilt = tilt;
  return s;
}

Scenario scenario_with(std::vector<Obstacle> obstacles) {
  Scenario scenario;
  scenario.name = "test";
  scenario.duration = 10.0;
  scenario.actor.start = Vec2(0, 0);
  scenario.obstacles = std::move(obstacles);
  return scenario;
}

BenchMetrics judge(const Scenario& scenario, std::vector<BebopState> states, double seconds,
                   std::vector<int>* crashes = nullptr) {
  static std::vector<int> ignored;
  std::vector<int>& counters = crashes != nullptr ? *crashes : ignored;
  counters.assign(states.size(), 0);
  std::vector<std::unique_ptr<Airframe>> airframes;
  for (std::size_t i = 0; i < states.size(); ++i) airframes.push_back(std::make_unique<HeldAirframe>(states[i], &counters[i]));
  BenchConfig config;
  config.render = false;
  Bench bench(scenario, std::move(airframes), config);
  bench.start_shoot();
  while (bench.time() < seconds) bench.step();
  return bench.metrics();
}

TEST(Bench, CamerasFacingTheActorFromTwoSidesAt90Degrees) {
  const Scenario scenario = scenario_with({});
  // Actor centre at (0, 0, 0.9); one camera 6 m east looking west, one 6 m north looking south.
  const BenchMetrics m = judge(scenario, {hovering_at(Vec3(6, 0, 0.9), deg_to_rad(180)), hovering_at(Vec3(0, 6, 0.9), deg_to_rad(-90))}, 2.0);
  EXPECT_DOUBLE_EQ(m.actor_in_frame_pct, 100.0);
  EXPECT_DOUBLE_EQ(m.actor_occluded_pct, 0.0);
  EXPECT_NEAR(m.mean_camera_separation_deg, 90.0, 1e-6);
  EXPECT_NEAR(m.min_drone_drone_m, std::sqrt(72.0) - 0.5, 1e-9);
  EXPECT_TRUE(m.collisions.empty());
  // The other drone is 45 degrees off each camera's axis, outside its 40 degree half field.
  EXPECT_DOUBLE_EQ(m.inter_drone_visibility_pct, 0.0);
}

TEST(Bench, ACameraBehindAWallSeesTheActorOccluded) {
  const Scenario scenario = scenario_with({Obstacle{"wall", {OrientedBox{Vec3(3, 0, 2), Vec3(0.1, 3, 2), 0.0}}, 1.0}});
  const BenchMetrics m = judge(scenario, {hovering_at(Vec3(6, 0, 1.5), deg_to_rad(180))}, 1.0);
  EXPECT_DOUBLE_EQ(m.actor_in_frame_pct, 100.0) << "in the image's field, behind the wall";
  EXPECT_DOUBLE_EQ(m.actor_occluded_pct, 100.0);
  EXPECT_NEAR(m.min_drone_obstacle_m, 6.0 - 3.1 - 0.25, 1e-9);
}

TEST(Bench, AnotherDroneInFrameAndLookingAwayFromTheActor) {
  const Scenario scenario = scenario_with({});
  // Camera 0 looks at the actor with drone 1 between them; drone 1 looks away.
  const BenchMetrics m = judge(scenario, {hovering_at(Vec3(8, 0, 0.9), deg_to_rad(180)), hovering_at(Vec3(4, 0.5, 1.2), deg_to_rad(90))}, 1.0);
  EXPECT_DOUBLE_EQ(m.drone_in_frame_pct[0], 100.0);
  EXPECT_DOUBLE_EQ(m.drone_in_frame_pct[1], 0.0);
  EXPECT_DOUBLE_EQ(m.inter_drone_visibility_pct, 50.0) << "camera 0 sees drone 1 in every frame, camera 1 nothing";
}

TEST(Bench, AfterAPickTheCamerasAreJudgedOnWhomTheOperatorPicked) {
  Scenario scenario = scenario_with({});
  ActorSpec bystander;
  bystander.start = Vec2(0, 20);
  scenario.bystanders.push_back(bystander);
  // One camera 6 m east of the actor looking west at her: the bystander, 20 m north of
  // her, is out of its frame.
  std::vector<std::unique_ptr<Airframe>> airframes;
  int crashes = 0;
  airframes.push_back(std::make_unique<HeldAirframe>(hovering_at(Vec3(6, 0, 0.9), deg_to_rad(180)), &crashes));
  BenchConfig config;
  config.render = false;
  Bench bench(scenario, std::move(airframes), config);
  bench.start_shoot();
  while (bench.time() < 1.0) bench.step();
  EXPECT_TRUE(bench.frame_truth()[0].actor_visible) << "the actor, judged at the start";
  EXPECT_THROW(bench.judge_person(2), std::out_of_range) << "there is one bystander";
  bench.judge_person(1);
  EXPECT_TRUE(bench.judged_position().isApprox(bench.bystanders()[0]));
  while (bench.time() < 2.0) bench.step();
  EXPECT_FALSE(bench.frame_truth()[0].actor_visible) << "the picked bystander is out of the frame";
  // About half the frames: the first second's, not the next (a frame falls either side).
  EXPECT_NEAR(bench.metrics().actor_in_frame_pct, 50.0, 3.5);
}

TEST(Bench, CollisionsAreRecordedOnceAndCrashTheDrone) {
  const Scenario scenario = scenario_with({Obstacle{"box", {OrientedBox{Vec3(5, 0, 1), Vec3(1, 1, 1), 0.0}}, 1.0}});
  std::vector<int> crashes;
  const BenchMetrics m = judge(scenario, {hovering_at(Vec3(6.1, 0, 1), 0.0), hovering_at(Vec3(-3, 0, 1), 0.0), hovering_at(Vec3(-3, 0.3, 1), 0.0)},
                               1.0, &crashes);
  ASSERT_EQ(m.collisions.size(), 3U) << "box, and the two drones with each other";
  EXPECT_EQ(m.collisions[0].drone, 0);
  EXPECT_EQ(m.collisions[0].with, "box #0");
  EXPECT_EQ(m.collisions[1].with, "drone 2");
  EXPECT_EQ(m.collisions[2].with, "drone 1");
  EXPECT_EQ(crashes[0], 1) << "once, not every step";
  EXPECT_LT(m.min_drone_obstacle_m, 0.0);
  EXPECT_LT(m.min_drone_drone_m, 0.0);
  const nlohmann::json j = to_json(m);
  for (const char* key : {"duration_s", "actor_in_frame_pct", "actor_occluded_pct", "inter_drone_visibility_pct", "collisions",
                          "min_drone_drone_m", "min_drone_obstacle_m", "mean_camera_separation_deg", "tracking_rms_m", "sim_speed"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["collisions"][0]["with"], "box #0");
}

TEST(InProcessFlight, LockStepRunsAreIdentical) {
  const Scenario scenario = load_scenario(std::filesystem::path(CINEMESH_SCENARIO_DIR) / "open-field.yaml");
  FlightOptions options;
  options.drones = 2;
  options.duration = 4.0;
  options.bench.render = false;  // the judge works from geometry; rendering is tested on its own
  const FlightReport first = fly_in_process(scenario, options, {});
  const FlightReport second = fly_in_process(scenario, options, {});
  nlohmann::json a = to_json(first.metrics);
  nlohmann::json b = to_json(second.metrics);
  a.erase("sim_speed");
  b.erase("sim_speed");
  EXPECT_EQ(a, b);
  EXPECT_TRUE(first.all_landed);
  EXPECT_EQ(first.plans, second.plans);
  EXPECT_GE(first.plans, 19U) << "5 Hz over 4 s";
  EXPECT_NEAR(first.metrics.filmed_s, 4.0, 0.021) << "the shoot ends on the first tick past 4 s";
}

}  // namespace
}  // namespace cinemesh::hil
