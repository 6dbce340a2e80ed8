// The distributed flight as a whole: every shipped scenario with 2, 3 and 5 drones
// against the product's targets, faults, secure mode, and the flight over a real
// (virtual) mesh network of namespaces (`cinemesh run --mesh`).

#include "command_runner.hpp"
#include "flight_compare.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace {

using cinemesh::testing::flight_difference;
using cinemesh::testing::scratch_path;
using cinemesh::testing::run;
using cinemesh::testing::run_command;
using cinemesh::testing::without_wall_clock_figures;

nlohmann::json read_metrics(const std::filesystem::path& dir) {
  std::ifstream in(dir / "metrics.json");
  if (!in) return {};
  return nlohmann::json::parse(in, nullptr, false);
}

/// What a failed flight leaves to read: the launcher's summary, the bench's verdict and
/// every node's warnings and errors (CI keeps nothing but this output).
std::string flight_story(const cinemesh::testing::CommandResult& r, const std::filesystem::path& dir) {
  std::string story = "exit " + std::to_string(r.exit_code) + "\n" + r.out;
  const nlohmann::json m = read_metrics(dir);
  if (m.is_object()) {
    for (const char* key : {"all_landed", "collisions", "lost_nodes", "faults", "late_ticks"}) {
      if (m.contains(key)) story += std::string(key) + ": " + m[key].dump() + "\n";
    }
  }
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "logs", ec)) {
    if (entry.path().extension() != ".log") continue;
    std::ifstream log(entry.path());
    std::vector<std::string> notable;
    for (std::string line; std::getline(log, line);) {
      if (line.find("[warning]") != std::string::npos || line.find("[error]") != std::string::npos) notable.push_back(line);
    }
    story += "--- " + entry.path().filename().string() + ": " + std::to_string(notable.size()) + " warnings and errors\n";
    for (std::size_t i = notable.size() > 25 ? notable.size() - 25 : 0; i < notable.size(); ++i) story += notable[i] + "\n";
  }
  return story;
}

/// Drops what depends on the wall clock, and what only `cinemesh run` adds: the rest
/// of a lock-step flight is exact.
nlohmann::json flight_figures(nlohmann::json m) {
  // Wall-clock figures, and what only the launcher adds from the drones' reports.
  for (const char* key : {"faults", "rejected_messages", "dds_security", "reported_planners"}) m.erase(key);
  return without_wall_clock_figures(std::move(m));
}

// ---- the scenario suite -------------------------------------------------------

using SuiteCase = std::tuple<std::string, int>;

class FlightSuite : public ::testing::TestWithParam<SuiteCase> {};

TEST_P(FlightSuite, MeetsTheTargets) {
  const auto& [scenario, drones] = GetParam();
  const auto dir = scratch_path("suite_" + scenario + "_" + std::to_string(drones));
  // The planners fly on the cameras, but for the erratic footballer: a constant-velocity
  // forecast of her sends the drones into each other's frames (TEST(Perception, ...) below),
  // so the planner's targets are held on her script there.
  const bool on_cameras = scenario != "soccer";
  const auto r = run("run --no-video --scenario " + scenario + " --drones " + std::to_string(drones) +
                     (on_cameras ? "" : " --actor script") + " --out " + dir.string());
  const nlohmann::json m = read_metrics(dir);
  ASSERT_TRUE(m.is_object()) << r.err << r.out;
  SCOPED_TRACE(m.dump(1));
  EXPECT_EQ(m["mode"], "lockstep");
  EXPECT_EQ(m["late_ticks"], 0);
  EXPECT_TRUE(m["all_landed"].get<bool>());
  EXPECT_TRUE(m["collisions"].empty());
  EXPECT_GE(m["min_drone_drone_m"].get<double>(), 1.0);
  if (m["min_drone_obstacle_m"].is_number()) {  // null: a world without obstacles
    EXPECT_GE(m["min_drone_obstacle_m"].get<double>(), m["safety_margin_m"].get<double>());
  }
  EXPECT_GE(m["actor_in_frame_pct"].get<double>(), 95.0);
  EXPECT_LE(m["actor_occluded_pct"].get<double>(), 5.0);
  EXPECT_LE(m["inter_drone_visibility_pct"].get<double>(), 5.0);
  if (drones == 3) {
    EXPECT_GE(m["mean_camera_separation_deg"].get<double>(), 60.0);
  }
  // The director's live camera: the actor in it, another drone not (issue 6's targets).
  EXPECT_GE(m["live_actor_visible_pct"].get<double>(), 98.0);
  EXPECT_LE(m["live_other_drone_pct"].get<double>(), 2.0);
  EXPECT_GE(m["shots"].get<int>(), 1);
  EXPECT_EQ(m["cuts_received"], m["shots"].get<int>() + 1) << "the film took every cut of the director, the end too";
  EXPECT_EQ(m["shots_off_length"], 0) << "every shot 3-8 s but the forced ones";
  // A film with a rhythm (issue 25): shots held while they are good, not a metronome.
  EXPECT_GE(m["shot_length_cv"].get<double>(), 0.25) << "shot lengths " << m["shot_lengths_s"];
  if (drones == 3) {
    // The drones move on to shot types the team has not shown lately (the scenarios'
    // shot-change term; soccer's from her dashes).
    EXPECT_GE(m["shot_types_per_minute"].get<double>(), 4.0) << "shot types " << m["shot_types"];
  }
  int reasons = 0;
  for (const auto& [reason, count] : m["cut_reasons"].items()) reasons += count.get<int>();
  EXPECT_EQ(reasons, m["shots"].get<int>()) << "every shot ended for a reason";
  if (on_cameras) {
    EXPECT_EQ(m["actor_source"], "cameras");
    EXPECT_LE(m["actor_position_rms_m"].get<double>(), 0.3) << "while two or more cameras see her";
    EXPECT_LE(m["forecast_2s_error_m"].get<double>(), 0.6) << "the mean miss 2 s ahead";
    // Its RMS is the forecasts made just before her turns and stops (docs/targets.md):
    // guarded, not a target.
    EXPECT_LE(m["forecast_2s_rms_m"].get<double>(), 1.2);
    EXPECT_GT(m["forecasts_judged"].get<int>(), 50);
    // Bystanders (crossing, crowd) never taken for her: by the fusion, nor by a camera.
    EXPECT_EQ(m["actor_identity_switches"], 0) << "estimates that followed a bystander";
    if (scenario == "crossing" || scenario == "crowd") {
      for (const auto& camera : m["per_camera"]) {
        EXPECT_GE(camera["detection_precision"].get<double>(), 0.95) << "sightings on her, camera " << camera["drone"];
        EXPECT_GE(camera["detection_recall"].get<double>(), 0.9) << "camera " << camera["drone"];
      }
    }
  } else {
    EXPECT_EQ(m["actor_source"], "script");
  }
  EXPECT_EQ(r.exit_code, 0) << flight_story(r, dir);
}

TEST(Perception, TheFootballerOnTheCamerasIsFilmedWithoutTheOtherDrones) {
  // Soccer on the cameras: fused from three drones' frames she is found within a few
  // decimetres, but her next dash cannot be foreseen (2 s ahead: metres). Her forecast's
  // spread widens the planner's visibility image (soccer.yaml), so that the drones keep
  // out of each other's frames wherever she turns out to be (issue 25's targets).
  const auto dir = scratch_path("perception_soccer");
  const auto r = run("run --no-video --scenario soccer --drones 3 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << flight_story(r, dir);
  const nlohmann::json m = read_metrics(dir);
  SCOPED_TRACE(m.dump(1));
  EXPECT_EQ(m["actor_source"], "cameras");
  EXPECT_TRUE(m["collisions"].empty());
  EXPECT_GE(m["min_drone_drone_m"].get<double>(), 1.0);
  EXPECT_LE(m["inter_drone_visibility_pct"].get<double>(), 5.0);
  EXPECT_GE(m["mean_camera_separation_deg"].get<double>(), 60.0);
  EXPECT_GE(m["actor_in_frame_pct"].get<double>(), 95.0);
  EXPECT_GE(m["live_actor_visible_pct"].get<double>(), 98.0);
  EXPECT_LE(m["live_other_drone_pct"].get<double>(), 2.0);
  EXPECT_GE(m["shot_types_per_minute"].get<double>(), 4.0) << "shot types " << m["shot_types"];
  EXPECT_LE(m["actor_position_rms_m"].get<double>(), 0.75);
  EXPECT_EQ(m["actor_identity_switches"], 0);
  EXPECT_GT(m["forecast_2s_error_m"].get<double>(), 1.0) << "if this passes, her dashes became foreseeable: tighten it";
}

INSTANTIATE_TEST_SUITE_P(Scenarios, FlightSuite,
                         ::testing::Combine(::testing::Values("open-field", "narrow-gap", "suburban", "forest", "soccer",
                                                              "crossing", "crowd"),
                                            ::testing::Values(2, 3, 5)),
                         [](const ::testing::TestParamInfo<SuiteCase>& param_info) {
                           std::string name = std::get<0>(param_info.param) + "_" + std::to_string(std::get<1>(param_info.param));
                           for (char& c : name) c = c == '-' ? '_' : c;
                           return name;
                         });

// ---- faults -------------------------------------------------------------------

TEST(Faults, AStandbyPlannerTakesOverFromAKilledMaster) {
  const auto dir = scratch_path("fault_failover");
  const auto r = run("run --no-video --scenario open-field --drones 3 --duration 22 --fault kill-master@15 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << flight_story(r, dir);
  const nlohmann::json m = read_metrics(dir);
  EXPECT_TRUE(m["collisions"].empty());
  EXPECT_TRUE(m["all_landed"].get<bool>());
  EXPECT_GE(m["actor_in_frame_pct"].get<double>(), 95.0);
  EXPECT_GE(m["min_drone_drone_m"].get<double>(), 1.0);
  ASSERT_EQ(m["faults"].size(), 1U);
  const nlohmann::json& fault = m["faults"][0];
  ASSERT_FALSE(fault["recovered_after_s"].is_null()) << fault.dump();
  EXPECT_LE(fault["recovered_after_s"].get<double>(), 1.5) << fault.dump();
  const std::string action = fault["action"];
  for (int drone = 0; drone < 3; ++drone) {
    EXPECT_NE(action.find("drone " + std::to_string(drone) + ": plans from standby-"), std::string::npos) << action;
  }
  EXPECT_EQ(action.find("hold"), std::string::npos) << "the shoot goes on: no failsafe\n" << action;
  // The mission goes on from a standby's controller: the return, the landing and the end are its decisions.
  std::vector<std::string> after_kill;
  for (const auto& phase : m["mission"]["phases"]) {
    if (phase["at_s"].get<double>() <= 15.0) continue;
    after_kill.push_back(phase["phase"].get<std::string>());
    EXPECT_EQ(phase["decided_by"].get<std::string>().rfind("standby-", 0), 0U) << phase.dump();
  }
  EXPECT_EQ(after_kill, (std::vector<std::string>{"return", "land", "done"})) << m["mission"].dump();
}

TEST(Faults, AKilledDroneIsFlownAroundThenRejoinsWhenRestarted) {
  const auto dir = scratch_path("fault_restart");
  const auto r = run("run --no-video --scenario open-field --drones 3 --duration 30 --fault kill-drone:1@12 --fault restart-drone:1@20 --out " +
                     dir.string());
  ASSERT_EQ(r.exit_code, 0) << flight_story(r, dir);
  EXPECT_NE(r.err.find("fault restart-drone:1@20: restarted onboard-1 and standby-1"), std::string::npos) << r.err;
  const nlohmann::json m = read_metrics(dir);
  EXPECT_TRUE(m["collisions"].empty());
  EXPECT_TRUE(m["all_landed"].get<bool>()) << "the restarted drone lands with the others";
  EXPECT_GE(m["min_drone_drone_m"].get<double>(), 1.0);
  ASSERT_EQ(m["lost_nodes"].size(), 1U);
  EXPECT_EQ(m["lost_nodes"][0]["node"], "drone 1");
  ASSERT_TRUE(m["lost_nodes"][0].contains("back_at_s")) << m["lost_nodes"].dump();
  EXPECT_GT(m["lost_nodes"][0]["back_at_s"].get<double>(), 20.0);
  ASSERT_EQ(m["faults"].size(), 2U);
  const nlohmann::json& restart = m["faults"][1];
  EXPECT_EQ(restart["spec"], "restart-drone:1@20");
  ASSERT_FALSE(restart["recovered_after_s"].is_null()) << restart.dump();
  EXPECT_NE(restart["action"].get<std::string>().find("flies the team's plan again"), std::string::npos) << restart.dump();
}

TEST(Faults, TwentyPercentPacketLossForTheWholeFlight) {
  const auto dir = scratch_path("fault_loss");
  const auto r =
      run("run --no-video --scenario open-field --drones 3 --duration 10 --fault link-loss:0.2 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << flight_story(r, dir);
  std::ifstream config(dir / "cyclonedds.xml");
  const std::string xml((std::istreambuf_iterator<char>(config)), std::istreambuf_iterator<char>());
  EXPECT_NE(xml.find("<XmitLossiness>200</XmitLossiness>"), std::string::npos) << xml;
  const nlohmann::json m = read_metrics(dir);
  EXPECT_TRUE(m["collisions"].empty());
  EXPECT_TRUE(m["all_landed"].get<bool>());
  EXPECT_GE(m["actor_in_frame_pct"].get<double>(), 90.0);
  ASSERT_EQ(m["faults"].size(), 1U);
  EXPECT_NE(m["faults"][0]["action"].get<std::string>().find("dropped 20 %"), std::string::npos) << m["faults"].dump();
}

TEST(Faults, TenPercentVideoLossCostsTheActorEstimateUnderATenthOfAMetre) {
  // The same flight with every Bebop's RTP video losing 10 % of its packets, and without
  // (2 drones and 15 s of shoot: over 400 frames a drone, enough to lose some whole).
  const std::string flight = "run --no-video --scenario suburban --drones 2 --duration 15 --out ";
  const auto clean_dir = scratch_path("video_clean"), lossy_dir = scratch_path("video_loss");
  const auto clean = run(flight + clean_dir.string());
  ASSERT_EQ(clean.exit_code, 0) << flight_story(clean, clean_dir);
  const auto lossy = run(flight + lossy_dir.string() + " --fault video-loss:0.1");
  ASSERT_EQ(lossy.exit_code, 0) << flight_story(lossy, lossy_dir);
  const nlohmann::json a = read_metrics(clean_dir), b = read_metrics(lossy_dir);
  EXPECT_TRUE(b["collisions"].empty());
  EXPECT_TRUE(b["all_landed"].get<bool>());
  EXPECT_LT(std::abs(b["actor_position_rms_m"].get<double>() - a["actor_position_rms_m"].get<double>()), 0.1)
      << a["actor_position_rms_m"] << " m without loss";
  std::uint64_t lost = 0, damaged = 0, decoded = 0;
  for (const auto& drone : b["video"]) {
    lost += drone["packets_lost"].get<std::uint64_t>();
    damaged += drone["frames_lost"].get<std::uint64_t>();
    decoded += drone["frames_decoded"].get<std::uint64_t>();
  }
  EXPECT_GT(lost, 0U);
  EXPECT_GT(damaged, 0U);
  EXPECT_GT(decoded, 0U) << "the frames whose packets all came are looked at";
  for (const auto& drone : a["video"]) EXPECT_EQ(drone["packets_lost"], 0) << "loopback loses nothing";
  ASSERT_EQ(b["faults"].size(), 1U);
  EXPECT_NE(b["faults"][0]["action"].get<std::string>().find("RTP packets"), std::string::npos) << b["faults"].dump();
}

TEST(Faults, FrozenTelemetryIsALostLinkUntilItFlowsAgain) {
  const auto dir = scratch_path("fault_freeze");
  const auto r = run("run --no-video --scenario open-field --drones 2 --duration 20 --fault freeze-telemetry:1@10+3 --out " +
                     dir.string());
  ASSERT_EQ(r.exit_code, 0) << flight_story(r, dir);
  const nlohmann::json m = read_metrics(dir);
  EXPECT_TRUE(m["collisions"].empty());
  EXPECT_TRUE(m["all_landed"].get<bool>());
  ASSERT_EQ(m["faults"].size(), 1U);
  const nlohmann::json& fault = m["faults"][0];
  EXPECT_DOUBLE_EQ(fault["at_s"].get<double>(), 10.0);
  // The failsafe calls the link lost after 1 s of silence and flies normally once it is back.
  EXPECT_NEAR(fault["detected_after_s"].get<double>(), 1.0, 0.1) << fault.dump();
  EXPECT_NEAR(fault["recovered_after_s"].get<double>(), 3.0, 0.2) << fault.dump();
  EXPECT_NE(fault["action"].get<std::string>().find("link-lost"), std::string::npos) << fault.dump();
}

TEST(Faults, WithoutStandbysAKilledMasterLeavesTheDronesToTheirFailsafes) {
  const auto dir = scratch_path("fault_master");
  const auto r =
      run("run --no-video --scenario open-field --drones 2 --standbys 0 --fault kill-master@15 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << flight_story(r, dir);
  EXPECT_NE(r.err.find("fault kill-master@15: killed master"), std::string::npos) << r.err;
  const nlohmann::json m = read_metrics(dir);
  EXPECT_TRUE(m["collisions"].empty());
  EXPECT_TRUE(m["all_landed"].get<bool>());
  ASSERT_EQ(m["faults"].size(), 1U);
  const nlohmann::json& fault = m["faults"][0];
  EXPECT_EQ(fault["spec"], "kill-master@15");
  EXPECT_GE(fault["at_s"].get<double>(), 15.0);
  // Plans are due 5 times a second; the failsafe calls them lost after 1 s.
  EXPECT_LE(fault["detected_after_s"].get<double>(), 1.5);
  const std::string action = fault["action"];
  for (const char* step : {"bench went on without the master", "drone 0: last-shot", "hold", "land", "drone 1: last-shot"}) {
    EXPECT_NE(action.find(step), std::string::npos) << step << " in " << action;
  }
  ASSERT_EQ(m["lost_nodes"].size(), 1U);
  EXPECT_EQ(m["lost_nodes"][0]["node"], "master");
  std::ifstream report(dir / "report.md");
  const std::string text((std::istreambuf_iterator<char>(report)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("| kill-master@15 |"), std::string::npos) << text;
}

// ---- the mission, commanded --------------------------------------------------

/// The highest any drone flew at @p time (paths.csv: t, the actor's x y z, then each drone's).
double highest_drone_at(const std::filesystem::path& paths_csv, double time) {
  std::ifstream in(paths_csv);
  std::string line;
  std::getline(in, line);  // the header
  double highest = 0.0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) v.push_back(std::stod(cell));
    if (v.empty() || v[0] < time) continue;
    for (std::size_t z = 6; z < v.size(); z += 3) highest = std::max(highest, v[z]);
    break;
  }
  return highest;
}

TEST(Mission, AnOperatorCommandsTheShootAndLandAllLandsEveryDroneWhereItIs) {
  const auto dir = scratch_path("mission_land_all");
  const std::filesystem::path commands = dir.parent_path() / "mission_land_all.commands";
  std::ofstream(commands) << "# take off at go, shoot once the team is up, land all mid-shoot\n"
                             "go takeoff\ngo shoot\n14 land-all\n";
  // A field rehearsal: on the wall clock, the commands sent as an operator would, with `cinemesh mission`.
  const auto r = run("run --no-video --field --scenario suburban --drones 3 --commands " + commands.string() + " --out " +
                     dir.string());
  ASSERT_EQ(r.exit_code, 0) << flight_story(r, dir);
  const nlohmann::json m = read_metrics(dir);
  EXPECT_TRUE(m["collisions"].empty());
  EXPECT_TRUE(m["all_landed"].get<bool>());
  EXPECT_TRUE(m["operator_land_all"].get<bool>());
  EXPECT_GE(m["min_drone_drone_m"].get<double>(), 1.0);
  const nlohmann::json& mission = m["mission"];
  ASSERT_EQ(mission["commands"].size(), 3U) << mission.dump();
  for (const auto& c : mission["commands"]) {
    EXPECT_TRUE(c["accepted"].get<bool>()) << c.dump();
    EXPECT_EQ(c["sender"], "operator");
  }
  std::map<std::string, nlohmann::json> phase;
  for (const auto& p : mission["phases"]) phase[p["phase"].get<std::string>()] = p;
  for (const char* name : {"takeoff", "climb", "shoot", "land", "done"}) ASSERT_TRUE(phase.count(name)) << name << mission.dump();
  EXPECT_EQ(phase.count("return"), 0U) << "land-all lands where they are";
  EXPECT_EQ(phase["takeoff"]["reason"], "takeoff from operator");
  EXPECT_EQ(phase["land"]["reason"], "land-all from operator");
  EXPECT_GE(phase["land"]["at_s"].get<double>(), 14.0);
  // Landed within the height they had / the Bebop's descent rate (0.6 m/s) + 4 s: the
  // touchdown, the Bebop's landed state and the mission's tick take up to 3 s, and a
  // wall-clock flight on a loaded 2-core CI machine was seen 0.2 s past that.
  const double land_at = phase["land"]["at_s"].get<double>();
  const double landing_s = phase["done"]["at_s"].get<double>() - land_at;
  EXPECT_LE(landing_s, highest_drone_at(dir / "paths.csv", land_at) / 0.6 + 4.0) << mission.dump();
}

TEST(Mission, ALowBatteryOrNoFixKeepsEveryDroneOnTheGroundNamingTheCheck) {
  for (const auto& [fault, named] : std::vector<std::pair<std::string, std::string>>{
           {"low-battery:1:12", "battery: drone 1 at 12 % (needs 30 %)"}, {"no-fix:0", "position fix: drone 0"}}) {
    const auto dir = scratch_path("mission_no_go");
    const std::filesystem::path commands = dir.parent_path() / "mission_no_go.commands";
    std::ofstream(commands) << "1 takeoff\n";
    const auto r = run("run --no-video --scenario open-field --drones 2 --fault " + fault + " --commands " + commands.string() +
                       " --out " + dir.string());
    const nlohmann::json m = read_metrics(dir);
    ASSERT_EQ(m["mission"]["commands"].size(), 1U) << flight_story(r, dir);
    const nlohmann::json& takeoff = m["mission"]["commands"][0];
    EXPECT_FALSE(takeoff["accepted"].get<bool>()) << takeoff.dump();
    EXPECT_NE(takeoff["outcome"].get<std::string>().find(named), std::string::npos) << takeoff.dump();
    for (const auto& p : m["mission"]["phases"]) EXPECT_NE(p["phase"], "takeoff") << m["mission"].dump();
    EXPECT_DOUBLE_EQ(m["filmed_s"].get<double>(), 0.0);
    EXPECT_TRUE(m["collisions"].empty());
  }
}

// ---- field rehearsals: every node on the wall clock, the bench only hardware and world ----

std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The mission's phases in order, each after the one before (metrics.json's mission.phases).
std::vector<std::string> phase_names(const nlohmann::json& mission) {
  std::vector<std::string> names;
  double before = -1.0;
  for (const auto& p : mission["phases"]) {
    names.push_back(p["phase"].get<std::string>());
    EXPECT_GE(p["at_s"].get<double>(), before) << mission.dump();
    before = p["at_s"].get<double>();
  }
  return names;
}

TEST(Field, ARehearsalFliesTheWholeShootOnTheWallClock) {
  const auto dir = scratch_path("field_suburban");
  const auto r = run("run --no-video --field --scenario suburban --drones 3 --duration 12 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << flight_story(r, dir);
  const nlohmann::json m = read_metrics(dir);
  EXPECT_EQ(m["mode"], "field");
  EXPECT_TRUE(m["collisions"].empty());
  EXPECT_TRUE(m["all_landed"].get<bool>());
  EXPECT_GE(m["min_drone_drone_m"].get<double>(), 1.0);
  EXPECT_GE(m["actor_in_frame_pct"].get<double>(), 95.0);
  EXPECT_EQ(phase_names(m["mission"]), (std::vector<std::string>{"takeoff", "climb", "shoot", "return", "land", "done"}));
  for (const auto& p : m["mission"]["phases"]) EXPECT_EQ(p["decided_by"], "master") << p.dump();
  // Go (the automatic take-off) to every drone in the air: the climb's start.
  const auto& phases = m["mission"]["phases"];
  EXPECT_LE(phases[1]["at_s"].get<double>() - phases[0]["at_s"].get<double>(), 10.0) << phases.dump();
  EXPECT_GT(m["plan_age_ms"]["samples"].get<int>(), 0);
  EXPECT_NE(read_file(dir / "logs" / "hil.log").find("mission shoot (decided by master"), std::string::npos);
}

TEST(Field, AKilledMastersMissionGoesOnFromAStandby) {
  const auto dir = scratch_path("field_failover");
  const auto r = run("run --no-video --field --scenario open-field --drones 2 --duration 14 --fault kill-master@10 --out " +
                     dir.string());
  ASSERT_EQ(r.exit_code, 0) << flight_story(r, dir);
  const nlohmann::json m = read_metrics(dir);
  EXPECT_TRUE(m["collisions"].empty());
  EXPECT_TRUE(m["all_landed"].get<bool>());
  EXPECT_EQ(phase_names(m["mission"]), (std::vector<std::string>{"takeoff", "climb", "shoot", "return", "land", "done"}));
  std::map<std::string, std::string> decided;
  for (const auto& p : m["mission"]["phases"]) decided[p["phase"].get<std::string>()] = p["decided_by"].get<std::string>();
  EXPECT_EQ(decided["shoot"], "master");
  for (const char* after : {"return", "land", "done"}) EXPECT_EQ(decided[after].rfind("standby-", 0), 0U) << after;
  // The standby's mission in charge within seconds of the kill (the target, 1.5 s, is in the notes: wall-clock figures).
  // Who wrote the mission the bench took (a standby's mirror may come first, before the master's first sample).
  const auto& planners = m["mission"]["planners"];
  ASSERT_EQ(m["faults"].size(), 1U);
  const double killed_at = m["faults"][0]["at_s"].get<double>();
  std::string before_kill, after_kill;
  double took_over_at = 0.0;
  for (const auto& p : planners) {
    if (p["at_s"].get<double>() <= killed_at) {
      before_kill = p["planner"].get<std::string>();
    } else if (after_kill.empty()) {
      after_kill = p["planner"].get<std::string>();
      took_over_at = p["at_s"].get<double>();
    }
  }
  EXPECT_EQ(before_kill, "master") << planners.dump();
  EXPECT_EQ(after_kill.rfind("standby-", 0), 0U) << planners.dump();
  EXPECT_LE(took_over_at - killed_at, 3.0) << planners.dump() << m["faults"].dump();
}

// ---- security -----------------------------------------------------------------

TEST(Secure, ASecureFlightFliesExactlyAsTheOpenOne) {
  const auto open_dir = scratch_path("secure_open"), secure_dir = scratch_path("secure_flight");
  const std::string flight = "run --no-video --scenario open-field --drones 2 --duration 8 --out ";
  const auto open = run(flight + open_dir.string());
  const auto secure = run(flight + secure_dir.string() + " --secure");
  ASSERT_EQ(open.exit_code, 0) << open.err;
  ASSERT_EQ(secure.exit_code, 0) << secure.err;
  EXPECT_NE(secure.err.find("DDS Security"), std::string::npos) << secure.err;
  const nlohmann::json m = read_metrics(secure_dir);
  EXPECT_EQ(m["dds_security"], true);
  EXPECT_TRUE(m["rejected_messages"].empty()) << m["rejected_messages"].dump();
  // The recorder reads every topic of the secure team with the ground station's identity.
  const nlohmann::json& recording = m["recording"];
  EXPECT_TRUE(recording["complete"].get<bool>()) << recording.dump();
  EXPECT_NEAR(recording["samples_written"].get<double>(), read_metrics(open_dir)["recording"]["samples_written"].get<double>(),
              0.01 * recording["samples_written"].get<double>())
      << "as much as in the open";
  EXPECT_EQ(recording["samples_dropped"], 0);
  EXPECT_TRUE(std::filesystem::exists(secure_dir / "keys" / "permissions.p7s"));
  // Each node flew from its own bundle: its identity's key and no other.
  for (const char* identity : {"bench", "master", "ground", "standby-0", "standby-1", "drone-0", "drone-1"}) {
    const std::filesystem::path bundle = secure_dir / "bundles" / identity;
    EXPECT_TRUE(std::filesystem::exists(bundle / identity / "identity.key")) << bundle;
    EXPECT_FALSE(std::filesystem::exists(bundle / "ca.key")) << bundle;
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(bundle), std::filesystem::directory_iterator()), 4) << bundle;
  }
  // Lock-step: encryption and access control change nothing of what is flown. Within
  // 2 %: on a loaded machine a camera frame can reach its drone a tick late, and the
  // master then fuses that frame set from one camera (measured: the closest drone pair
  // 5.42 m against 5.35 m, three of these flights at once on two cores).
  EXPECT_EQ(flight_difference(flight_figures(m), flight_figures(read_metrics(open_dir)), 0.02), "");

  // Issue 24: planners started by hand on the run's domain during each flight: a master
  // of another team (open: the default team, another scenario; secure: from drone 0's
  // bundle, all a taken drone holds) and a second standby of drone 0 in the team (secure:
  // from standby-0's bundle). Each flight flies as it did without them.
  const std::string rogues = " --fault rogue-planner@2 --fault rogue-standby:0@3";
  const auto open_rogue_dir = scratch_path("secure_open_rogue"), secure_rogue_dir = scratch_path("secure_flight_rogue");
  const auto open_rogue = run(flight + open_rogue_dir.string() + rogues);
  const auto secure_rogue = run(flight + secure_rogue_dir.string() + " --secure" + rogues);
  ASSERT_EQ(open_rogue.exit_code, 0) << open_rogue.err;
  ASSERT_EQ(secure_rogue.exit_code, 0) << secure_rogue.err;
  const nlohmann::json open_rogue_m = read_metrics(open_rogue_dir), secure_rogue_m = read_metrics(secure_rogue_dir);
  EXPECT_EQ(flight_difference(flight_figures(open_rogue_m), flight_figures(read_metrics(open_dir)), 0.02), "");
  EXPECT_EQ(flight_difference(flight_figures(secure_rogue_m), flight_figures(m), 0.02), "");
  const auto claims = [](const nlohmann::json& metrics) {
    std::map<std::string, std::string> by_claim;  // claims -> why
    for (const auto& r : metrics["reported_planners"]) {
      EXPECT_EQ(r["seen_by"].size(), 2U) << "every drone reports it: " << r.dump();
      by_claim[r["claims"].get<std::string>()] = r["why"].get<std::string>();
    }
    return by_claim;
  };
  const std::map<std::string, std::string> open_claims = claims(open_rogue_m), secure_claims = claims(secure_rogue_m);
  ASSERT_EQ(open_claims.size(), 2U) << open_rogue_m["reported_planners"].dump();
  EXPECT_NE(open_claims.at("master").find("not of this team"), std::string::npos) << open_claims.at("master");
  EXPECT_NE(open_claims.at("standby-0").find("a second standby-0"), std::string::npos) << open_claims.at("standby-0");
  ASSERT_EQ(secure_claims.size(), 1U) << "drone 0's bundle is no master's: that one never joined\n"
                                      << secure_rogue_m["reported_planners"].dump();
  EXPECT_NE(secure_claims.at("standby-0").find("a second standby-0"), std::string::npos);
  const std::string refused = read_file(secure_rogue_dir / "logs" / "rogue-0.log");
  EXPECT_NE(refused.find("holds the private keys of 1 other identities (drone-0)"), std::string::npos) << refused;
  // Reported within 2 s of its first sample (the target). From its start would also count
  // its launch, handshake and wait for the bench's clock: 2.18 s on CI's loaded machine.
  for (const nlohmann::json* metrics : {&open_rogue_m, &secure_rogue_m}) {
    for (const auto& f : (*metrics)["faults"]) {
      if (f["spec"] == "rogue-planner@2" && metrics == &secure_rogue_m) continue;
      ASSERT_TRUE(f["detected_after_s"].is_number()) << f.dump();
      EXPECT_LE(f["detected_after_s"].get<double>(), 2.0) << f.dump();
      EXPECT_NE(f["action"].get<std::string>().find("first sample"), std::string::npos) << "its report came in: " << f.dump();
    }
  }
  EXPECT_NE(read_file(open_rogue_dir / "logs" / "master.log").find("not of this team"), std::string::npos);
  EXPECT_NE(read_file(secure_rogue_dir / "logs" / "master.log").find("a second standby-0"), std::string::npos);
}

// ---- the mesh -----------------------------------------------------------------

/// Why this machine cannot make network namespaces, or empty when it can.
std::string why_no_namespaces() {
  if (::geteuid() != 0) return "needs root";
  const std::string probe = "cmprobe" + std::to_string(::getpid());
  const auto made = run_command("ip netns add " + probe);
  if (made.exit_code != 0) return "ip netns add failed: " + made.err;
  run_command("ip netns del " + probe);
  return {};
}

TEST(Mesh, NamespacesOverVethFlyTheLoopbackFlight) {
  if (const std::string why = why_no_namespaces(); !why.empty()) GTEST_SKIP() << why;
  const std::string flight = "run --no-video --scenario narrow-gap --drones 2 --duration 3 --out ";
  const auto loopback_dir = scratch_path("mesh_loopback"), mesh_dir = scratch_path("mesh");
  const auto loopback = run(flight + loopback_dir.string());
  ASSERT_EQ(loopback.exit_code, 0) << loopback.err;
  const auto mesh = run(flight + mesh_dir.string() + " --mesh");
  ASSERT_EQ(mesh.exit_code, 0) << mesh.err;
  EXPECT_NE(mesh.err.find("4 network namespaces around a router"), std::string::npos) << mesh.err;
  std::ifstream config(mesh_dir / "cyclonedds.xml");
  const std::string xml((std::istreambuf_iterator<char>(config)), std::istreambuf_iterator<char>());
  EXPECT_NE(xml.find("<NetworkInterface name=\"mesh0\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find("<Peer address=\"10.77.11.2\"/>"), std::string::npos) << "drone 1's address among the peers";
  EXPECT_EQ(flight_difference(flight_figures(read_metrics(mesh_dir)), flight_figures(read_metrics(loopback_dir))), "")
      << "four namespaces, DDS over veth and the router: the same lock-step flight as on loopback";
  EXPECT_EQ(run_command("ip netns list | grep -c '^cm[0-9]*-' || true").out, "0\n") << "namespaces left behind";

  const auto refused = run("run --no-video --scenario narrow-gap --drones 2 --fault partition:1@5+2 --out " +
                           scratch_path("mesh_refused").string());
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("it needs --mesh"), std::string::npos) << refused.err;
}

TEST(Mesh, AFieldRehearsalOverTheMeshFliesOnTheWallClock) {
  if (const std::string why = why_no_namespaces(); !why.empty()) GTEST_SKIP() << why;
  const auto dir = scratch_path("mesh_field");
  const auto r = run("run --no-video --mesh --field --scenario forest --drones 2 --duration 8 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("field rehearsal on the wall clock"), std::string::npos) << r.err;
  const nlohmann::json m = read_metrics(dir);
  EXPECT_EQ(m["mode"], "field");
  EXPECT_TRUE(m["collisions"].empty());
  EXPECT_TRUE(m["all_landed"].get<bool>());
  EXPECT_GE(m["min_drone_drone_m"].get<double>(), 1.0);
  std::vector<std::string> phases;
  for (const auto& p : m["mission"]["phases"]) {
    phases.push_back(p["phase"].get<std::string>());
    EXPECT_FALSE(p["reason"].get<std::string>().find("cut short") != std::string::npos) << p.dump();
  }
  EXPECT_EQ(phases, (std::vector<std::string>{"takeoff", "climb", "shoot", "return", "land", "done"}));
}

TEST(Mesh, APartitionedDroneIsFlownAroundThenRejoins) {
  if (const std::string why = why_no_namespaces(); !why.empty()) GTEST_SKIP() << why;
  // Drone 1's link to the router down for 2 s of the bench's clock mid-shoot: the bench
  // gives up on it, the drone's failsafe takes over, and both take it back once the link is up.
  const auto dir = scratch_path("mesh_partition");
  const auto r = run("run --no-video --mesh --scenario narrow-gap --drones 2 --duration 6 --fault partition:1@5+2 --out " +
                     dir.string());
  ASSERT_EQ(r.exit_code, 0) << flight_story(r, dir);
  EXPECT_NE(r.err.find("drone 1's link down"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("drone 1's link up again"), std::string::npos) << r.err;
  const nlohmann::json m = read_metrics(dir);
  EXPECT_TRUE(m["collisions"].empty());
  EXPECT_TRUE(m["all_landed"].get<bool>());
  EXPECT_GE(m["min_drone_drone_m"].get<double>(), 1.0);
  ASSERT_EQ(m["faults"].size(), 1U);
  const nlohmann::json& fault = m["faults"][0];
  EXPECT_EQ(fault["spec"], "partition:1@5+2");
  ASSERT_TRUE(fault["detected_after_s"].is_number()) << fault.dump();
  ASSERT_TRUE(fault["recovered_after_s"].is_number()) << "the bench took drone 1 back\n" << fault.dump();
  EXPECT_GE(fault["recovered_after_s"].get<double>(), 2.0) << fault.dump();
  EXPECT_LE(fault["recovered_after_s"].get<double>(), 4.0) << fault.dump();
  EXPECT_NE(fault["action"].get<std::string>().find("drone 1's failsafe"), std::string::npos) << fault.dump();
  EXPECT_EQ(run_command("ip netns list | grep -c '^cm[0-9]*-' || true").out, "0\n") << "namespaces left behind";
}

// ---- the cross build -----------------------------------------------------------

TEST(Cross, TheCompanionComputersBuildFliesTheNativeFlight) {
  // The master and onboard nodes of a cross build (scripts/cross-build aarch64), run
  // under qemu-user, fly the bench: the same lock-step flight as the native nodes.
  const char* nodes = std::getenv("CINEMESH_CROSS_NODES");
  const char* emulator = std::getenv("CINEMESH_CROSS_EMULATOR");
  if (nodes == nullptr || emulator == nullptr) {
    GTEST_SKIP() << "CINEMESH_CROSS_NODES (a cross build's bin/) and CINEMESH_CROSS_EMULATOR (e.g. "
                    "\"qemu-aarch64 -L build/sysroot/arm64\") name the nodes to fly; scripts/test aarch64-nodes sets them";
  }
  ASSERT_TRUE(std::filesystem::exists(std::filesystem::path(nodes) / "cinemesh-onboard")) << nodes;
  const auto native_dir = scratch_path("cross_native"), cross_dir = scratch_path("cross_flight");
  const std::string flight = "run --no-video --scenario narrow-gap --drones 2 --duration 3 --out ";
  const auto native = run(flight + native_dir.string());
  ASSERT_EQ(native.exit_code, 0) << flight_story(native, native_dir);
  const auto cross = run(flight + cross_dir.string() + " --nodes-from " + nodes + " --nodes-emulator '" + emulator + "'");
  ASSERT_EQ(cross.exit_code, 0) << flight_story(cross, cross_dir);
  const nlohmann::json m = read_metrics(cross_dir);
  EXPECT_TRUE(m["collisions"].empty());
  EXPECT_TRUE(m["all_landed"].get<bool>());
  // Not to the last bit: aarch64 contracts a * b + c into one fused multiply-add, so the
  // drones fly a hair apart and their cameras' pictures code into a few bytes more or less;
  // OpenCV's HOG runs its NEON code there, so her boxes move by fractions of a pixel and
  // her forecast's error by a few per cent (2.5 % measured: 1.639 m against 1.598 m).
  const auto figures = [](const nlohmann::json& metrics) {
    nlohmann::json f = flight_figures(metrics);
    for (auto& drone : f["video"]) {
      drone.erase("bytes");
      drone.erase("packets");
    }
    return f;
  };
  EXPECT_EQ(flight_difference(figures(m), figures(read_metrics(native_dir)), 0.05), "");
}

}  // namespace
