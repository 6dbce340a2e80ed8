// cinemesh-ground as a process: this test plays the team over DDS (loopback only)
// and hits the console over HTTP from several threads at once while samples keep
// arriving (the sanitizer presets run it too: the HTTP threads and the DDS loop
// share the console). Each accepted change goes out as one OperatorSettings sample,
// numbered in order; refused ones send nothing.

#include "command_runner.hpp"
#include "raw_client.hpp"

#include "cinemesh/common/messages.hpp"
#include "cinemesh/common/topics.hpp"
#include "cinemesh/ground/requests.hpp"

#include <httplib.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <csignal>
#include <optional>
#include <iostream>
#include <thread>

namespace cinemesh {
namespace {

using namespace std::chrono_literals;
using cinemesh::testing::scratch_path;
using cinemesh::testing::run_command;

class GroundStation : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("CYCLONEDDS_URI", "file://" CINEMESH_DDS_CONFIG, 1);
    dir_ = scratch_path("ground_station");
    std::filesystem::create_directories(dir_);
    domain_ = 20 + (::getpid() * 11) % 200;
    const std::string line = std::string(CINEMESH_GROUND) + " --scenario " + CINEMESH_SCENARIO_DIR +
                             "/open-field.yaml --listen 127.0.0.1:0 --domain " + std::to_string(domain_) +
                             " --dds-config " + CINEMESH_DDS_CONFIG + " --operator tester > " + (dir_ / "ground.log").string() +
                             " 2>&1 & echo $!";
    pid_ = std::stoi(run_command(line).out);
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    while (port_ == 0 && std::chrono::steady_clock::now() < deadline) {
      const std::string log = read_log();
      if (const auto at = log.find("http://127.0.0.1:"); at != std::string::npos && log.find('/', at + 17) != std::string::npos) {
        port_ = std::stoi(log.substr(at + 17));
      }
      std::this_thread::sleep_for(50ms);
    }
    ASSERT_GT(port_, 0) << "the ground station did not start:\n" << read_log();
  }
  void TearDown() override {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      for (int k = 0; k < 200 && kill(pid_, 0) == 0; ++k) std::this_thread::sleep_for(50ms);
      EXPECT_NE(kill(pid_, 0), 0) << "the ground station did not stop on SIGTERM";
    }
    std::filesystem::remove_all(dir_);
  }
  std::string read_log() const {
    std::ifstream in(dir_ / "ground.log");
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  std::filesystem::path dir_;
  int domain_ = 0;
  int pid_ = -1;
  int port_ = 0;
};

TEST_F(GroundStation, ServesManyClientsAtOnceWhileTheTeamPublishes) {
  dds::Topics team(static_cast<dds_domainid_t>(domain_));
  const dds::Writer<cinemesh_msg_SimClock> clock(team.participant, team.clock, team.clock_qos);
  const dds::Writer<cinemesh_msg_PlannerSettings> settings(team.participant, team.settings, team.settings_qos);
  std::vector<std::unique_ptr<dds::Writer<cinemesh_msg_DroneState>>> states;
  std::vector<std::unique_ptr<dds::Writer<cinemesh_msg_CameraImage>>> cameras;
  for (int i = 0; i < 3; ++i) {
    dds::Qos state_qos(team.state_qos), camera_qos(team.camera_qos);
    state_qos.partition(dds::drone_partition(i));
    camera_qos.partition(dds::drone_partition(i));
    states.push_back(std::make_unique<dds::Writer<cinemesh_msg_DroneState>>(team.participant, team.drone_state, state_qos));
    cameras.push_back(std::make_unique<dds::Writer<cinemesh_msg_CameraImage>>(team.participant, team.camera, camera_qos));
  }
  const dds::Reader<cinemesh_msg_OperatorSettings> wanted(team.participant, team.operator_settings, team.operator_qos);
  const dds::Reader<cinemesh_msg_MissionCommand> commands(team.participant, team.mission_command, team.command_qos);
  settings.write(msg::to_message(msg::PlannerSettings{0, 1, 0, "scenario", {}, 0.0}));

  // The team: a clock, drone states and camera images, 50 times a second.
  std::atomic<bool> flying{true};
  std::thread publisher([&] {
    const msg::CameraImage image{0, 0.0, {0xFF, 0xD8, 0xFF, 0xD9}, {{7, 100, 50, 40, 120, true}}};
    for (std::uint64_t tick = 0; flying; ++tick) {
      const double t = 0.02 * static_cast<double>(tick);
      clock.write(cinemesh_msg_SimClock{tick, t, 0.02, false, 0, 0, {}, {}, {}});
      for (int i = 0; i < 3; ++i) {
        states[static_cast<std::size_t>(i)]->write(msg::to_message(msg::DroneState{i, t, Vec3(i, 0, 3), Vec3::Zero(), 0.0, 3, 90, 0}));
        msg::CameraImage mine = image;
        mine.drone = i;
        mine.stamp = t;
        cameras[static_cast<std::size_t>(i)]->write(msg::CameraImageMessage(mine).get());
      }
      std::this_thread::sleep_for(20ms);
    }
  });
  httplib::Client probe("127.0.0.1", port_);
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  for (;;) {  // until the station has the planners' settings and every camera
    const auto state = probe.Get("/api/state");
    if (state && state->status == 200) {
      const nlohmann::json s = nlohmann::json::parse(state->body);
      if (s.contains("settings") && s["drones"][2].contains("camera")) break;
    }
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "the station never showed the team\n" << read_log();
    std::this_thread::sleep_for(50ms);
  }

  // Four clients at once: each reads the state and the cameras, and makes changes of its own.
  std::atomic<int> changes{0}, refused{0}, failures{0};
  constexpr int kClients = 4;
  std::vector<std::thread> clients;
  clients.reserve(kClients);
  for (int c = 0; c < kClients; ++c) {
    clients.emplace_back([&, c] {
      httplib::Client client("127.0.0.1", port_);
      for (int k = 0; k < 25; ++k) {
        const auto state = client.Get("/api/state");
        const auto image = client.Get("/api/camera/" + std::to_string(k % 3) + ".jpg");
        if (!state || state->status != 200 || !image || image->status != 200 || image->body.substr(0, 2) != "\xFF\xD8") ++failures;
        const std::string body = nlohmann::json{{"weights", {{"visibility", 2.0 + c * 100 + k}}}}.dump();
        const auto changed = client.Post("/api/settings", body, "application/json");
        if (changed && changed->status == 200) ++changes;
        const auto bad = client.Post("/api/settings", R"({"weights": {"visibility": -1}})", "application/json");
        if (bad && bad->status == 422) ++refused;
      }
    });
  }
  for (std::thread& t : clients) t.join();
  flying = false;
  publisher.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_EQ(changes.load(), 100);
  EXPECT_EQ(refused.load(), 100);

  // Every accepted change went out, numbered 1..100 in order; the newest holds the last one's value.
  std::uint32_t newest = 0;
  const auto sent_deadline = std::chrono::steady_clock::now() + 10s;
  while (newest < 100 && std::chrono::steady_clock::now() < sent_deadline) {
    wanted.take([&](const cinemesh_msg_OperatorSettings& m) {
      EXPECT_GT(m.counter, newest) << "changes go out in order";
      newest = m.counter;
      EXPECT_STREQ(m.operator_name, "tester");
    });
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(newest, 100U);
  const auto oversized = probe.Post("/api/settings", std::string(ground::kMaxRequestBody + 1, ' '), "application/json");
  ASSERT_TRUE(oversized);
  EXPECT_EQ(oversized->status, 413);
  EXPECT_NE(oversized->body.find("larger than"), std::string::npos) << oversized->body;
  const auto not_json = probe.Post("/api/land-all", "{}", "text/plain");
  ASSERT_TRUE(not_json);
  EXPECT_EQ(not_json->status, 415) << "a cross-site form or no-cors fetch sends text/plain";
  const auto cross_site = probe.Post("/api/land-all", httplib::Headers{{"Origin", "http://example.com"}}, "{}", "application/json");
  ASSERT_TRUE(cross_site);
  EXPECT_EQ(cross_site->status, 403);
  EXPECT_NE(cross_site->body.find("another site"), std::string::npos) << cross_site->body;
  const auto bad_utf8 = probe.Get("/%FF%FE");
  ASSERT_TRUE(bad_utf8) << "the station is still up after a path that is not UTF-8";
  EXPECT_EQ(bad_utf8->status, 404);
  const auto missing = probe.Get("/no/such/page");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_NE(missing->body.find("no such page: /no/such/page"), std::string::npos) << missing->body;
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(wanted.take([](const cinemesh_msg_OperatorSettings&) {}), 0) << "the refused land-alls sent nothing";
  EXPECT_EQ(commands.take([](const cinemesh_msg_MissionCommand&) {}), 0) << "the refused land-alls sent no command";
  // An accepted land-all goes to the mission as a command from the operator.
  const auto land_all = probe.Post("/api/land-all", "{}", "application/json");
  ASSERT_TRUE(land_all);
  EXPECT_EQ(land_all->status, 200) << land_all->body;
  const auto bad_command = probe.Post("/api/mission", R"({"command": "land", "drone": 9})", "application/json");
  ASSERT_TRUE(bad_command);
  EXPECT_EQ(bad_command->status, 422) << bad_command->body;
  // A click on a person in drone 2's tile: a select naming the track under it.
  const auto select = probe.Post("/api/mission", R"({"command": "select", "drone": 2, "x": 120, "y": 100.5})", "application/json");
  ASSERT_TRUE(select);
  EXPECT_EQ(select->status, 200) << select->body;
  const auto select_outside = probe.Post("/api/mission", R"({"command": "select", "drone": 2, "x": -4, "y": 10})", "application/json");
  ASSERT_TRUE(select_outside);
  EXPECT_EQ(select_outside->status, 422) << select_outside->body;
  int land_alls = 0, selects = 0;
  const auto command_deadline = std::chrono::steady_clock::now() + 5s;
  while ((land_alls == 0 || selects == 0) && std::chrono::steady_clock::now() < command_deadline) {
    commands.take([&](const cinemesh_msg_MissionCommand& m) {
      EXPECT_STREQ(m.sender, "tester");
      if (m.command == static_cast<int>(MissionCommandKind::Select)) {
        EXPECT_EQ(m.drone, 2);
        EXPECT_EQ(m.person, 7) << "the box under the click in drone 2's newest image";
        EXPECT_FLOAT_EQ(m.y, 100.5F);
        ++selects;
      } else {
        EXPECT_EQ(m.command, static_cast<int>(MissionCommandKind::LandAll));
        ++land_alls;
      }
    });
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(land_alls, 1);
  EXPECT_EQ(selects, 1);
}

// Issue 24: the console stays up under floods, and a page of another site (DNS
// rebinding: Host and Origin both name it) is refused before anything is sent.
TEST_F(GroundStation, AnswersLandAllUnderFloodsAndRefusesAForeignHost) {
  dds::Topics team(static_cast<dds_domainid_t>(domain_));
  const dds::Writer<cinemesh_msg_PlannerSettings> settings(team.participant, team.settings, team.settings_qos);
  const dds::Reader<cinemesh_msg_MissionCommand> commands(team.participant, team.mission_command, team.command_qos);
  settings.write(msg::to_message(msg::PlannerSettings{0, 1, 0, "scenario", {}, 0.0}));
  httplib::Client probe("127.0.0.1", port_);
  const auto matched_deadline = std::chrono::steady_clock::now() + 30s;
  for (;;) {  // until the station hears a mission-command reader (this test's)
    const auto answer = probe.Post("/api/mission", R"({"command": "land", "drone": 9})", "application/json");
    if (answer && answer->status == 422) break;
    ASSERT_LT(std::chrono::steady_clock::now(), matched_deadline) << "the station never matched the reader\n" << read_log();
    std::this_thread::sleep_for(50ms);
  }

  const std::string rebound_host = "evil.example:" + std::to_string(port_);
  const auto foreign = probe.Post("/api/land-all", httplib::Headers{{"Host", rebound_host}, {"Origin", "http://" + rebound_host}},
                                  "{}", "application/json");
  ASSERT_TRUE(foreign);
  EXPECT_EQ(foreign->status, 421) << foreign->body;
  const auto foreign_state = probe.Get("/api/state", httplib::Headers{{"Host", rebound_host}});
  ASSERT_TRUE(foreign_state);
  EXPECT_EQ(foreign_state->status, 421) << "nor is the state shown to it";
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(commands.take([](const cinemesh_msg_MissionCommand&) {}), 0) << "the foreign land-all sent nothing";

  std::optional<testing::Flood> flood(std::in_place, port_, "/api/state");
  std::chrono::steady_clock::duration slowest{};
  for (int k = 0; k < 3; ++k) {
    httplib::Client operator_client("127.0.0.1", port_);
    operator_client.set_read_timeout(1, 0);
    operator_client.set_connection_timeout(1, 0);
    const auto asked = std::chrono::steady_clock::now();
    const auto state = operator_client.Get("/api/state");
    const auto land_all = operator_client.Post("/api/land-all", "{}", "application/json");
    const auto took = std::chrono::steady_clock::now() - asked;
    ASSERT_TRUE(state) << "round " << k << ": " << httplib::to_string(state.error());
    EXPECT_EQ(state->status, 200);
    ASSERT_TRUE(land_all) << "round " << k << ": " << httplib::to_string(land_all.error());
    EXPECT_EQ(land_all->status, 200) << land_all->body;
    EXPECT_LT(took, 1s) << "round " << k;
    slowest = std::max(slowest, took);
    std::this_thread::sleep_for(500ms);
  }
  std::cout << "state and land-all under the floods: the slowest round took "
            << std::chrono::duration_cast<std::chrono::milliseconds>(slowest).count() << " ms" << std::endl;
  flood.reset();
  int land_alls = 0;
  const auto command_deadline = std::chrono::steady_clock::now() + 5s;
  while (land_alls < 3 && std::chrono::steady_clock::now() < command_deadline) {
    commands.take([&](const cinemesh_msg_MissionCommand& m) {
      EXPECT_EQ(m.command, static_cast<int>(MissionCommandKind::LandAll));
      ++land_alls;
    });
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(land_alls, 3);
  std::this_thread::sleep_for(5500ms);  // the station reports a flood at most every 5 s
  EXPECT_NE(read_log().find("closed to make room"), std::string::npos) << read_log();
}

// Issue 24: a planner of another team on the station's domain is reported in the
// console's log (and the process's) within 2 s of its writer's discovery.
TEST_F(GroundStation, ReportsAPlannerOfAnotherTeam) {
  const dds::Topics outsider(static_cast<dds_domainid_t>(domain_), std::nullopt, "other-crew");
  dds::Qos qos(outsider.mission_qos);
  qos.exclusive_ownership(dds::kMasterStrength);
  const dds::Writer<cinemesh_msg_MissionState> writer(outsider.participant, outsider.mission, qos);
  httplib::Client probe("127.0.0.1", port_);
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  std::string log;
  while (log.find("not of this team") == std::string::npos && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(100ms);
    const auto state = probe.Get("/api/state");
    if (state && state->status == 200) log = nlohmann::json::parse(state->body)["log"].dump();
  }
  EXPECT_NE(log.find("a planner not of this team: it writes in partition 'team-other-crew', this team in 'team-cinemesh'"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("claims to be master"), std::string::npos) << log;
  EXPECT_NE(read_log().find("never flown"), std::string::npos) << read_log();
}

}  // namespace
}  // namespace cinemesh
