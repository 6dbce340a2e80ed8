#include "cinemesh/common/actor_script.hpp"
#include "cinemesh/common/scenario.hpp"

#include <gtest/gtest.h>

#include "scratch.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace cinemesh {
namespace {

const std::string kValid = R"(name: test
world:
  bounds: {min: [-10, -10, 0], max: [10, 10, 8]}
  resolution: 0.5
obstacles:
  - {type: box, center: [3, 3, 1], size: [1, 1, 2]}
  - {type: tree, base: [-5, 2], trunk_height: 2, crown_radius: 1}
actor:
  start: [0, 0]
  path:
    - {to: [5, 0], speed: 1.0}
drones:
  count: 2
  start: [[-2, -2, 2], [-2, 2, 2]]
planner:
  lattice: {n_theta: 8}
  weights: {collision: 4}
)";

// @p text with its first @p from replaced by @p to.
std::string replaced_in(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return text;
  return text.replace(at, from.size(), to);
}

std::string replaced(const std::string& from, const std::string& to) { return replaced_in(kValid, from, to); }

TEST(Scenario, ParsesValuesAndAppliesDefaults) {
  const Scenario s = parse_scenario(kValid, "test.yaml");
  EXPECT_EQ(s.name, "test");
  EXPECT_DOUBLE_EQ(s.world.resolution, 0.5);
  ASSERT_EQ(s.obstacles.size(), 2U);
  EXPECT_EQ(s.obstacles[1].parts.size(), 2U);  // trunk and crown
  EXPECT_EQ(s.planner.lattice.n_theta, 8);
  EXPECT_EQ(s.planner.lattice.n_phi, 6);  // default
  EXPECT_DOUBLE_EQ(s.planner.weights.collision, 4.0);
  EXPECT_DOUBLE_EQ(s.planner.weights.diversity, 1.0);
  EXPECT_DOUBLE_EQ(s.duration, 5.0);  // the end of the script
  EXPECT_EQ(s.drones.count, 2);
  EXPECT_DOUBLE_EQ(s.director.min_shot_s, 3.0);  // the director's defaults
  EXPECT_DOUBLE_EQ(s.director.max_shot_s, 8.0);
  const Scenario cut = parse_scenario(kValid + "director: {min_shot_s: 2, max_shot_s: 5, decay_s: 3}\n", "test.yaml");
  EXPECT_DOUBLE_EQ(cut.director.min_shot_s, 2.0);
  EXPECT_DOUBLE_EQ(cut.director.max_shot_s, 5.0);
  EXPECT_DOUBLE_EQ(cut.director.decay_s, 3.0);
  EXPECT_DOUBLE_EQ(cut.director.recovery_s, 2.0);
  EXPECT_DOUBLE_EQ(s.director.new_type, 0.0) << "beyond the paper: off";
  const Scenario typed = parse_scenario(kValid + "director: {new_type: 1, new_type_window_s: 30}\n", "test.yaml");
  EXPECT_DOUBLE_EQ(typed.director.new_type, 1.0);
  EXPECT_DOUBLE_EQ(typed.director.new_type_window_s, 30.0);
  EXPECT_TRUE(s.planner.check_moves);
  EXPECT_DOUBLE_EQ(s.planner.dolly_weight, 0.0) << "beyond the paper: off";
  EXPECT_DOUBLE_EQ(s.planner.shot_change_weight, 0.0) << "beyond the paper: off";
  EXPECT_DOUBLE_EQ(s.planner.actor_height, s.actor.height) << "the shot types of the planner's cells are hers";
  const Scenario changing = parse_scenario(
      replaced("  weights: {collision: 4}\n",
               "  weights: {collision: 4}\n  shot_change_weight: 0.6\n  shot_change_time_s: 20\n  shot_change_min_drones: 2\n"),
      "test.yaml");
  EXPECT_DOUBLE_EQ(changing.planner.shot_change_weight, 0.6);
  EXPECT_DOUBLE_EQ(changing.planner.shot_change_time, 20.0);
  EXPECT_EQ(changing.planner.shot_change_min_drones, 2);
  EXPECT_EQ(s.planner.shot_change_min_drones, 3);
  EXPECT_DOUBLE_EQ(s.camera.frame_rate, 15.0);  // the bench's
  EXPECT_DOUBLE_EQ(parse_scenario(kValid + "camera: {frame_rate: 30}\n", "test.yaml").camera.frame_rate, 30.0);
}

TEST(Scenario, DroneDynamicsDefaultToTheBebopAndCanBeSet) {
  const auto defaults_file = testing::scratch_path("dynamics_default.yaml");
  std::ofstream(defaults_file) << kValid;
  const Scenario defaults = load_scenario(defaults_file);
  EXPECT_NEAR(rad_to_deg(defaults.drones.dynamics.max_tilt), 20.0, 1e-9);
  EXPECT_DOUBLE_EQ(defaults.drones.dynamics.max_vertical_speed, 1.5);
  const auto set_file = testing::scratch_path("dynamics_set.yaml");
  std::ofstream(set_file) << replaced("count: 2", "count: 2\n  dynamics: {max_tilt_deg: 12, max_vertical_speed: 1, drag: 0.5}");
  const Scenario set = load_scenario(set_file);
  EXPECT_NEAR(rad_to_deg(set.drones.dynamics.max_tilt), 12.0, 1e-9);
  EXPECT_DOUBLE_EQ(set.drones.dynamics.max_vertical_speed, 1.0);
  EXPECT_DOUBLE_EQ(set.drones.dynamics.drag, 0.5);
  EXPECT_NEAR(rad_to_deg(set.drones.dynamics.max_rotation_speed), 100.0, 1e-9) << "unset keys keep the default";
}

TEST(Scenario, ExtraDronesStartOnARingAroundTheActor) {
  const Scenario s = parse_scenario(kValid, "test.yaml");
  const auto starts = drone_start_positions(s, 5);
  ASSERT_EQ(starts.size(), 5U);
  EXPECT_EQ(starts[1], Vec3(-2, 2, 2));
  for (std::size_t i = 2; i < starts.size(); ++i) {
    EXPECT_NEAR((starts[i] - Vec3(0, 0, 3)).norm(), 6.0, 1e-9);
    for (std::size_t j = 0; j < i; ++j) EXPECT_GT((starts[i] - starts[j]).norm(), 1.0);
  }
}

struct BadCase {
  std::string from;
  std::string to;
  std::string expected;  // substring of the message: key and reason
};

void PrintTo(const BadCase& c, std::ostream* out) { *out << "expects \"" << c.expected << "\""; }

class InvalidScenario : public ::testing::TestWithParam<BadCase> {};

TEST_P(InvalidScenario, FailsNamingFileKeyAndReason) {
  const BadCase& c = GetParam();
  const std::string text = c.from.empty() ? c.to : replaced(c.from, c.to);
  try {
    parse_scenario(text, "bad.yaml");
    FAIL() << "accepted: " << c.expected;
  } catch (const ScenarioError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("bad.yaml", 0), 0U) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Keys, InvalidScenario,
    ::testing::Values(
        BadCase{"name: test", "name: test\ntitle: x", "title: unknown key"},
        BadCase{"name: test\n", "", "name: required key is missing"},
        BadCase{"name: test", "name: test\ncamera: {frame_rate: 20}", "camera.frame_rate: expected 15 (the bench's) or a Bebop 2's 24, 25 or 30"},
        BadCase{"name: test", "name: test\ncamera: {frame_rate: 60}", "camera.frame_rate: expected a number in [15, 30]"},
        BadCase{"resolution: 0.5", "resolution: fine", "world.resolution: expected a number, got 'fine'"},
        BadCase{"resolution: 0.5", "resolution: 0.01", "world.resolution: expected a number in [0.05, 5]"},
        BadCase{"resolution: 0.5", "resolution: .nan", "world.resolution: expected a finite number"},
        BadCase{"resolution: 0.5", "resolution: 0.5\n  resolutoin: 1", "world.resolutoin: unknown key"},
        BadCase{"resolution: 0.5", "resolution: 0.5\n  resolution: 1", "bad.yaml:5:3: world.resolution: given twice, on line 4 and again here"},
        BadCase{"{collision: 4}", "{collision: 4, collision: 5}", "planner.weights.collision: given twice"},
        BadCase{"min: [-10, -10, 0]", "min: [-10, -10, 1]", "world.bounds.min: the world must include the ground"},
        BadCase{"max: [10, 10, 8]", "max: [10, -20, 8]", "world.bounds.max: each coordinate must exceed min's"},
        BadCase{"min: [-10, -10, 0]", "min: [-10, -10]", "world.bounds.min: expected a list of 3 numbers"},
        BadCase{"type: box", "type: pyramid", "obstacles[0].type: expected one of box, cylinder, tree, wall"},
        BadCase{"size: [1, 1, 2]", "size: [1, -1, 2]", "obstacles[0].size: every edge must be positive"},
        // Found by the fuzzer: a flow mapping that makes a list a key (yaml-cpp threw its own exception).
        BadCase{"size: [1, 1, 2]", "size: [1, 1, 2],[3, 4]", "obstacles[0]: expected a key name, got"},
        BadCase{"trunk_height: 2, ", "", "obstacles[1].trunk_height: required key is missing"},
        BadCase{"start: [0, 0]", "start: [50, 0]", "actor.start: point (50, 0, 0) lies outside world.bounds"},
        BadCase{"{to: [5, 0], speed: 1.0}", "{to: [5, 0], speed: 0}", "actor.path[0].speed: expected a number in"},
        BadCase{"  path:\n", "  erratic: {region: {min: [-1, -1], max: [1, 1]}}\n  path:\n",
                "actor.path: give exactly one of 'path' (scripted walk) or 'erratic'"},
        BadCase{"  path:\n    - {to: [5, 0], speed: 1.0}\n", "  erratic: {region: {min: [-1, -1], max: [1, 1]}}\n",
                "duration: required for an erratic actor"},
        BadCase{"count: 2", "count: 0", "drones.count: expected an integer in [1, 16]"},
        BadCase{"[[-2, -2, 2], [-2, 2, 2]]", "[[-2, -2], [-2, 2, 2]]", "drones.start[0]: expected a point [x, y, z]"},
        BadCase{"[[-2, -2, 2], [-2, 2, 2]]", "[[-2, -2, 2], [-2, 2, 20]]",
                "drones.start[1]: drone 1's start (-2, 2, 20) lies outside world.bounds"},
        BadCase{"count: 2", "count: 2\n  dynamics: {max_tilt_deg: 45}", "drones.dynamics.max_tilt_deg: expected a number in [5, 30]"},
        BadCase{"count: 2", "count: 2\n  dynamics: {max_speed: 3}", "drones.dynamics.max_speed: unknown key"},
        BadCase{"{n_theta: 8}", "{n_theta: 2}", "planner.lattice.n_theta: expected an integer in [3, 256]"},
        BadCase{"{n_theta: 8}", "{n_theta: 8.5}", "planner.lattice.n_theta: expected an integer, got '8.5'"},
        BadCase{"{n_theta: 8}", "{rho: [7, 2]}", "planner.lattice.rho: expected [low, high] within"},
        BadCase{"{collision: 4}", "{colision: 4}", "planner.weights.colision: unknown key"},
        BadCase{"{collision: 4}", "{collision: -1}", "planner.weights.collision: expected a number in [0, 1e+06]"},
        BadCase{"  weights: {collision: 4}\n", "  priors: [{type: dutch_angle}]\n",
                "planner.priors[0].type: expected one of no_overhead, action_line, preferred_distance, region"},
        BadCase{"  weights: {collision: 4}\n", "  priors: [{type: action_line, side: up}]\n",
                "planner.priors[0].side: expected one of left, right, got 'up'"},
        BadCase{"  weights: {collision: 4}\n", "  refine: maybe\n", "planner.refine: expected true or false"},
        BadCase{"  weights: {collision: 4}\n", "  check_moves: 1.5\n", "planner.check_moves: expected true or false"},
        BadCase{"  weights: {collision: 4}\n", "  dolly_period_s: 1\n", "planner.dolly_period_s: expected a number in [4, 3600]"},
        BadCase{"  weights: {collision: 4}\n", "  shot_change_time_s: 0\n", "planner.shot_change_time_s: expected a number in [1, 3600]"},
        BadCase{"  weights: {collision: 4}\n", "  shot_change_min_drones: 0\n", "planner.shot_change_min_drones: expected an integer in [1, 1000]"},
        BadCase{"  weights: {collision: 4}\n", "  weights: {collision: 4}\ndirector: {new_type: -1}\n",
                "director.new_type: expected a number in [0, 10]"},
        BadCase{"  lattice: {n_theta: 8}\n", "  lattice: {frame: actor}\n",
                "planner.lattice.frame: expected one of world, heading"},
        BadCase{"  weights: {collision: 4}\n", "  priors: [{type: action_line}]\n",
                "planner.priors: action_line and region priors are relative to the actor's heading: they need "
                "lattice.frame: heading"},
        BadCase{"  weights: {collision: 4}\n", "  weights: {collision: 4}\ndirector: {min_shot_s: 5, max_shot_s: 4}\n",
                "director.max_shot_s: must be at least min_shot_s"},
        BadCase{"  weights: {collision: 4}\n", "  weights: {collision: 4}\ndirector: {shot: 4}\n", "director.shot: unknown key"},
        BadCase{"  weights: {collision: 4}\n", "  weights: {collision: 4}\ndirector: {decay_s: 0}\n",
                "director.decay_s: expected a number in [0.1, 600]"},
        BadCase{"  weights: {collision: 4}\n", "  weights: {collision: 4}\n  min_altitude: 100\n",
                "planner.min_altitude: 100 m is at or above the world's ceiling (8 m): no drone could fly"},
        BadCase{"  start: [0, 0]\n", "  start: [3, 3]\n",
                "actor.start: her body (radius 0.3 m, 1.8 m tall) at (3, 3) is inside obstacle #0 (box)"},
        BadCase{"    - {to: [5, 0], speed: 1.0}\n", "    - {to: [5, 0], speed: 1.0}\n    - {to: [1, 6], speed: 1.0}\n",
                "actor.path[1]: her body (radius 0.3 m, 1.8 m tall) at ("},
        BadCase{"drones:", "bystanders:\n  - {start: [-8, 2], path: [{to: [-2, 2], speed: 1.2}]}\ndrones:",
                "bystanders[0].path[0]: her body (radius 0.3 m, 1.8 m tall) at ("},
        BadCase{"", "name: [unclosed", "(syntax)"},
        BadCase{"", "", "the file is empty"}),
    [](const ::testing::TestParamInfo<BadCase>& param) { return "case" + std::to_string(param.index); });

TEST(Scenario, ErrorsCarryTheLine) {
  try {
    parse_scenario(replaced("resolution: 0.5", "resolution: fine"), "bad.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("bad.yaml:4:", 0), 0U) << e.what();
    EXPECT_EQ(e.key(), "world.resolution");
  }
}

TEST(Scenario, ABystanderIsCheckedLikeTheActor) {
  const std::string with_bystander = replaced("drones:", "bystanders:\n  - {start: [1, 1], path: [{to: [2, 2], speed: 1.2}]}\ndrones:");
  EXPECT_EQ(parse_scenario(with_bystander, "b.yaml").bystanders.size(), 1U);
  try {
    parse_scenario(replaced("drones:", "bystanders:\n  - {start: [1, 1], path: [{to: [2, 2], sped: 1.2}]}\ndrones:"), "b.yaml");
    FAIL() << "a misspelt key in a bystander's path";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("sped"), std::string::npos) << e.what();
  }
}

TEST(Scenario, MissingFileIsAClearError) {
  EXPECT_THROW(load_scenario("/nonexistent/scenario.yaml"), ScenarioError);
}

// What load_scenario says of @p path, or "" when it loads.
std::string load_error(const std::filesystem::path& path) {
  try {
    load_scenario(path);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, OnlyARegularFileOfBoundedSizeIsRead) {
  EXPECT_NE(load_error("/nonexistent/scenario.yaml").find("/nonexistent/scenario.yaml: (file): no such file"), std::string::npos);
  const auto dir = testing::scratch_path("scenario_files");
  std::filesystem::create_directories(dir);
  EXPECT_NE(load_error(dir).find("(file): a folder, not a scenario file"), std::string::npos) << load_error(dir);
  // A device would be read for ever (/dev/zero), or until memory runs out.
  EXPECT_NE(load_error("/dev/zero").find("/dev/zero: (file): not a regular file"), std::string::npos) << load_error("/dev/zero");
  const auto huge = dir / "huge.yaml";
  std::ofstream(huge) << kValid;
  std::filesystem::resize_file(huge, kMaxScenarioFileBytes + 1);  // sparse: nothing is written
  EXPECT_NE(load_error(huge).find("16777217 bytes, over the 16777216 a scenario file may have"), std::string::npos)
      << load_error(huge);
  std::filesystem::resize_file(huge, 0);
  std::ofstream(huge) << kValid;
  EXPECT_EQ(load_error(huge), "") << "the same file, whole";
}

TEST(Scenario, AMessageShowsTheStartOfALongValue) {
  const std::string value(5000, '9');
  try {
    parse_scenario(replaced("resolution: 0.5", "resolution: x" + value), "bad.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    const std::string message = e.what();
    EXPECT_LT(message.size(), 200U) << message;
    EXPECT_NE(message.find("got 'x" + value.substr(0, 59) + "...' (5001 characters)"), std::string::npos) << message;
  }
}

TEST(Scenario, EveryShippedScenarioLoadsAndHasItsFeatures) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(CINEMESH_SCENARIO_DIR)) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    const Scenario s = load_scenario(entry.path());
    EXPECT_EQ(s.name + ".yaml", entry.path().filename().string());
    EXPECT_GT(s.duration, 10.0) << s.name;
    EXPECT_GE(s.drones.count, 2) << s.name;
    const ActorScript script(s.actor, s.duration);
    for (double t = 0.0; t <= s.duration; t += 0.5) {
      EXPECT_TRUE(s.world.bounds.contains(script.state_at(t).position)) << s.name << " at " << t;
      for (const ActorSpec& b : s.bystanders) {
        EXPECT_TRUE(s.world.bounds.contains(ActorScript(b, s.duration).state_at(t).position)) << s.name << " bystander at " << t;
      }
    }
  }
  EXPECT_EQ(count, 7);
  EXPECT_EQ(load_scenario(std::string(CINEMESH_SCENARIO_DIR) + "/crossing.yaml").bystanders.size(), 2U);
  EXPECT_EQ(load_scenario(std::string(CINEMESH_SCENARIO_DIR) + "/crowd.yaml").bystanders.size(), 5U);
  EXPECT_TRUE(load_scenario(std::string(CINEMESH_SCENARIO_DIR) + "/suburban.yaml").bystanders.empty());
  EXPECT_EQ(load_scenario(std::string(CINEMESH_SCENARIO_DIR) + "/soccer.yaml").actor.mode, ActorSpec::Mode::Erratic);
  EXPECT_GE(load_scenario(std::string(CINEMESH_SCENARIO_DIR) + "/suburban.yaml").obstacles.size(), 41U);
}

// Drones' starts: each refusal names the entry (drones.start[i], at its line), the drone, the
// point and what is in the way. kValid's list is on line 14.

// kValid with @p starts as its drones.start list.
std::string with_starts(const std::string& starts) { return replaced("[[-2, -2, 2], [-2, 2, 2]]", starts); }

// What parse_scenario refuses @p text with ("" when it loads).
std::string refusal(const std::string& text) {
  try {
    parse_scenario(text, "bad.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

bool names(const std::string& message, const std::string& part) { return message.find(part) != std::string::npos; }

TEST(ScenarioStart, AStartInsideOrAgainstABoxIsRefused) {
  const std::string inside = refusal(with_starts("[[-2, -2, 2], [3, 3, 1.5]]"));
  EXPECT_EQ(inside.rfind("bad.yaml:14:", 0), 0U) << inside;
  EXPECT_TRUE(names(inside, "drones.start[1]: drone 1's start (3, 3, 1.5) is inside obstacle #0 (box)")) << inside;
  const std::string against = refusal(with_starts("[[-2, -2, 2], [3, 3, 2.1]]"));  // 0.1 m over its top
  EXPECT_TRUE(names(against, "drones.start[1]: drone 1's start (3, 3, 2.1) is 0.1 m from obstacle #0 (box), "
                             "within a drone's body radius (0.25 m)"))
      << against;
}

TEST(ScenarioStart, AStartInATreeCrownIsRefused) {
  const std::string message = refusal(with_starts("[[-5, 2.5, 2.5], [-2, 2, 2]]"));
  EXPECT_EQ(message.rfind("bad.yaml:14:", 0), 0U) << message;
  EXPECT_TRUE(names(message, "drones.start[0]: drone 0's start (-5, 2.5, 2.5) is inside obstacle #1 (tree)"))
      << message;
}

TEST(ScenarioStart, ATakeOffSpotInsideABoxIsRefused) {
  // Clear over the box, but the drone is spawned on the ground under its start.
  const std::string message = refusal(with_starts("[[-2, -2, 2], [3, 3, 4]]"));
  EXPECT_TRUE(names(message, "drones.start[1]: drone 1's take-off spot (3, 3, 0), under its start (3, 3, 4), is "
                             "inside obstacle #0 (box)"))
      << message;
}

TEST(ScenarioStart, AClimbThroughARaisedBoxIsRefused) {
  // A roof 2.5..3.5 m up: clear on the ground and at the start above it, not on the way up.
  std::string text = replaced("actor:", "  - {type: box, center: [-6, -6, 3], size: [2, 2, 1]}\nactor:");
  text = replaced_in(text, "[[-2, -2, 2], [-2, 2, 2]]", "[[-2, -2, 2], [-6, -6, 5]]");
  const std::string through = refusal(text);
  EXPECT_TRUE(names(through, "drones.start[1]: drone 1's climb from its take-off spot (-6, -6, 0) to its start "
                             "(-6, -6, 5) passes through obstacle #2 (box)"))
      << through;
  // Beside the roof's edge, within a body radius of it.
  text = replaced_in(text, "[-6, -6, 5]", "[-4.9, -6, 5]");
  const std::string beside = refusal(text);
  EXPECT_TRUE(names(beside, "drone 1's climb from its take-off spot (-4.9, -6, 0) to its start (-4.9, -6, 5) "
                            "passes 0.1 m from obstacle #2 (box)"))
      << beside;
  text = replaced_in(text, "[-4.9, -6, 5]", "[-4.5, -6, 5]");  // 0.5 m clear: it may
  EXPECT_EQ(refusal(text), "");
}

TEST(ScenarioStart, AStartBelowTheMinimumAltitudeIsRefused) {
  const std::string low = refusal(with_starts("[[-2, -2, 2], [-2, 2, 1]]"));  // the default 1.5 m
  EXPECT_TRUE(names(low, "drones.start[1]: drone 1's start (-2, 2, 1) is below planner.min_altitude (1.5 m)")) << low;
  // The planner's section comes after the drones' in the file, and still counts.
  const std::string raised =
      refusal(replaced("  weights: {collision: 4}\n", "  weights: {collision: 4}\n  min_altitude: 2.5\n"));
  EXPECT_TRUE(names(raised, "drones.start[0]: drone 0's start (-2, -2, 2) is below planner.min_altitude (2.5 m)"))
      << raised;
}

TEST(ScenarioStart, AStartBelowTheGroundOrOutsideTheWorldIsRefused) {
  std::string text = replaced("min: [-10, -10, 0]", "min: [-10, -10, -3]");  // a world reaching underground
  text = replaced_in(text, "[[-2, -2, 2], [-2, 2, 2]]", "[[-2, -2, 2], [-2, 2, -1]]");
  const std::string underground = refusal(text);
  EXPECT_TRUE(names(underground, "drones.start[1]: drone 1's start (-2, 2, -1) is below the ground (z < 0)"))
      << underground;
  const std::string outside = refusal(with_starts("[[12, -2, 2], [-2, 2, 2]]"));
  EXPECT_TRUE(names(outside, "drones.start[0]: drone 0's start (12, -2, 2) lies outside world.bounds")) << outside;
}

TEST(ScenarioStart, AStartOnTheActorIsRefusedAtAnyHeight) {
  const std::string message = refusal(with_starts("[[-2, -2, 2], [0.5, -0.5, 6]]"));
  EXPECT_TRUE(names(message, "drones.start[1]: drone 1's start (0.5, -0.5, 6) is on the actor: 0.707107 m across "
                             "from her start (0, 0), closer than her radius + 1 m (1.3 m)"))
      << message;
}

TEST(ScenarioStart, StartsCloserThanTwoMetresAreRefused) {
  const std::string message = refusal(with_starts("[[-2, -2, 2], [-2, -0.5, 2]]"));
  EXPECT_TRUE(names(message, "drones.start[1]: drone 1's start (-2, -0.5, 2) is 1.5 m from drone 0's start "
                             "(-2, -2, 2), closer than 2 m"))
      << message;
  EXPECT_EQ(refusal(with_starts("[[-2, -2, 2], [-2, 0, 2]]")), "") << "2 m apart is enough";
}

TEST(ScenarioStart, AnUnlistedDroneWithNoRoomIsRefusedNamingWhatIsInTheWay) {
  // A roof over the whole world at the height further drones take: nowhere to put drone 2.
  const std::string roofed = replaced("actor:", "  - {type: box, center: [0, 0, 3], size: [30, 30, 1]}\nactor:");
  const Scenario s = parse_scenario(roofed, "roofed.yaml");
  EXPECT_EQ(drone_start_positions(s, 2).size(), 2U);
  try {
    drone_start_positions(s, 3);
    FAIL() << "placed drone 2 under the roof";
  } catch (const ScenarioError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("roofed.yaml: drones.start: drone 2 is not listed and no place on the rings", 0), 0U)
        << message;
    EXPECT_TRUE(names(message, "drone 2's start (")) << message;
    EXPECT_TRUE(names(message, ", 3) is inside obstacle #2 (box)")) << message;
  }
}

TEST(ScenarioStart, FurtherDronesStartAboveTheMinimumAltitude) {
  const std::string text =
      replaced_in(with_starts("[[-2, -2, 4.5], [-2, 2, 4.5]]"), "  weights:", "  min_altitude: 4\n  weights:");
  const std::vector<Vec3> starts = drone_start_positions(parse_scenario(text, "high.yaml"), 4);
  ASSERT_EQ(starts.size(), 4U);
  EXPECT_DOUBLE_EQ(starts[2].z(), 4.0);
  EXPECT_DOUBLE_EQ(starts[3].z(), 4.0);
}

// Every start a team of @p count flies from obeys the rules, checked here on their own terms:
// the obstacles' parts sampled along each climb every 5 cm or less.
void expect_safe_starts(const Scenario& s, int count) {
  const std::vector<Vec3> starts = drone_start_positions(s, count);
  ASSERT_EQ(starts.size(), static_cast<std::size_t>(count)) << s.name;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const Vec3& p = starts[i];
    const std::string where = s.name + " with " + std::to_string(count) + ", drone " + std::to_string(i);
    EXPECT_TRUE(s.world.bounds.contains(p)) << where;
    EXPECT_GE(p.z(), s.planner.min_altitude) << where;
    EXPECT_GE((p.head<2>() - s.actor.start).norm(), s.actor.radius + 1.0) << where;
    for (std::size_t j = 0; j < i; ++j) EXPECT_GE((p - starts[j]).norm(), 2.0) << where << " and " << j;
    const int samples = static_cast<int>(std::ceil(p.z() / 0.05));
    for (int k = 0; k <= samples; ++k) {
      const Vec3 q(p.x(), p.y(), samples > 0 ? p.z() * k / samples : p.z());
      for (const Obstacle& obstacle : s.obstacles) {
        for (const ConvexPart& part : obstacle.parts) {
          ASSERT_GE((closest_point(part, q) - q).norm(), 0.25) << where << " at height " << q.z();
        }
      }
    }
  }
}

TEST(ScenarioStart, EveryShippedScenarioStartsTwoThreeFiveAndSixteenDronesSafely) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(CINEMESH_SCENARIO_DIR)) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    const Scenario s = load_scenario(entry.path());
    for (const int drones : {2, 3, 5, 16}) expect_safe_starts(s, drones);
  }
  EXPECT_EQ(count, 7);
}

TEST(ScenarioWorld, ACeilingAndAGpsOriginAreReadAndCheckedAgainstTheWorld) {
  const std::string world = "name: w\nworld:\n  bounds: {min: [-10, -10, 0], max: [10, 10, 12]}\n";
  const std::string rest = "actor:\n  start: [0, 0]\n  path:\n    - {to: [5, 0], speed: 1}\n";
  const Scenario s = parse_scenario(world + "  ceiling: 8\n  origin: {latitude: 47.37, longitude: 8.54, altitude: 408}\n" + rest, "w.yaml");
  EXPECT_DOUBLE_EQ(s.world.ceiling, 8.0);
  EXPECT_DOUBLE_EQ(s.world.origin.latitude, 47.37);
  EXPECT_DOUBLE_EQ(s.world.origin.longitude, 8.54);
  EXPECT_DOUBLE_EQ(s.world.origin.altitude, 408.0);
  EXPECT_DOUBLE_EQ(parse_scenario(world + rest, "w.yaml").world.ceiling, 12.0) << "default: the bounds' top";
  for (const std::string& bad : {std::string("  ceiling: 20\n"), std::string("  origin: {latitude: 95, longitude: 0}\n"),
                                 std::string("  origin: {lat: 47, longitude: 8}\n")}) {
    EXPECT_THROW(parse_scenario(world + bad + rest, "w.yaml"), ScenarioError) << bad;
  }
}

}  // namespace
}  // namespace cinemesh
