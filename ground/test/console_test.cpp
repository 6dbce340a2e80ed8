// The console's JSON: the world from the scenario, the newest samples, the key figures.

#include "cinemesh/ground/console.hpp"

#include <gtest/gtest.h>

namespace cinemesh::ground {
namespace {

Scenario suburban() { return load_scenario(std::filesystem::path(CINEMESH_SCENARIO_DIR) / "suburban.yaml"); }

TEST(Console, WorldHasTheScenariosObstaclesAndLaunchSpots) {
  const Scenario scenario = suburban();
  const Console console(scenario, 3);
  const nlohmann::json world = console.world();
  EXPECT_EQ(world["scenario"], "suburban");
  EXPECT_EQ(world["drones"], 3);
  EXPECT_EQ(world["launches"].size(), 3U);
  std::size_t parts = 0;
  for (const Obstacle& o : scenario.obstacles) parts += o.parts.size();
  EXPECT_EQ(world["obstacles"].size(), parts);
  for (const auto& o : world["obstacles"]) EXPECT_TRUE(o["shape"] == "box" || o["shape"] == "circle");
  EXPECT_EQ(world["lattice_follows_heading"], false) << "suburban plans on a world-aligned lattice";
}

TEST(Console, StateShowsTheNewestSamples) {
  Console console(suburban(), 2);
  msg::MissionState mission;
  mission.phase = MissionPhase::Shoot;
  mission.stamp = 12.5;
  mission.shoot_start = 8.5;
  mission.shoot_duration = 30.0;
  mission.orders = {DroneOrder::Fly, DroneOrder::Land};
  mission.commands = {{7, MissionCommandKind::Land, 1, "operator", true, "drone 1 ordered to land", 12.0}};
  console.on_mission(mission);
  console.on_state({0, 12.48, Vec3(1, 2, 3), Vec3(3, 4, 0), 0.5, 3, 77, 2});
  console.on_state({1, 12.48, Vec3(4, 6, 3), Vec3::Zero(), 0.0, 2, 80, 0});
  msg::Plan plan;
  plan.total_cost = 4.25;
  plan.settings_version = 3;
  plan.drones[1] = {Vec3(5, 5, 3), Vec3(6, 5, 3)};
  console.on_plan(plan);
  EXPECT_TRUE(console.on_cut({0, 550, 11.0, 1, 0.8, 5, 3, 0.6, false}));
  EXPECT_FALSE(console.on_cut({0, 550, 11.0, 1, 0.8, 5, 3, 0.6, false})) << "the same cut again";
  console.on_camera({1, 12.4, {0xFF, 0xD8, 0xFF, 0xD9}, {{4, 100, 50, 40, 120, true}, {9, 130, 60, 40, 120, false}}});
  const nlohmann::json state = console.state(0.0);
  EXPECT_EQ(state["phase"], "shoot");
  EXPECT_DOUBLE_EQ(state["script_time"].get<double>(), 4.0);
  EXPECT_EQ(state["mission"]["orders"][1], "land");
  EXPECT_EQ(state["mission"]["commands"][0]["outcome"], "drone 1 ordered to land");
  EXPECT_EQ(state["drones"][0]["flying_state"], "flying");
  EXPECT_EQ(state["drones"][0]["failsafe"], "hold");
  EXPECT_DOUBLE_EQ(state["drones"][0]["speed"].get<double>(), 5.0);
  EXPECT_EQ(state["drones"][1]["viewpoints"].size(), 2U);
  EXPECT_FALSE(state["drones"][0].contains("viewpoints"));
  EXPECT_EQ(state["drones"][1]["camera"]["frames"], 1);
  EXPECT_EQ(state["drones"][1]["camera"]["people"][1]["id"], 9);
  EXPECT_EQ(state["drones"][1]["camera"]["people"][0]["actor"], true);
  EXPECT_EQ(console.person_at(1, 125.0, 100.0), 4) << "in both boxes: the nearer centre";
  EXPECT_EQ(console.person_at(1, 165.0, 100.0), 9);
  EXPECT_EQ(console.person_at(1, 10.0, 10.0), std::nullopt) << "nobody there";
  EXPECT_EQ(console.person_at(0, 125.0, 100.0), std::nullopt) << "drone 0 sent no image";
  EXPECT_EQ(state["plan"]["settings_version"], 3);
  EXPECT_EQ(state["live"]["camera"], 1);
  EXPECT_DOUBLE_EQ(state["figures"]["closest_drones_m"].get<double>(), 5.0);
  ASSERT_NE(console.camera(1), nullptr);
  EXPECT_EQ(console.camera(1)->size(), 4U);
  EXPECT_EQ(console.camera(0), nullptr);
}

TEST(Console, KeepsTheNewestHundredLogEntries) {
  Console console(suburban(), 1);
  for (int i = 0; i < 150; ++i) console.log(i, "info", "entry " + std::to_string(i));
  const nlohmann::json log = console.state(0.0)["log"];
  ASSERT_EQ(log.size(), 100U);
  EXPECT_EQ(log[0]["text"], "entry 50");
}

}  // namespace
}  // namespace cinemesh::ground
