// Runs the `cinemesh` executable and checks what a user (or a script) gets back.

#include "command_runner.hpp"
#include "flight_compare.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace {

using cinemesh::testing::flight_difference;
using cinemesh::testing::CommandResult;
using cinemesh::testing::scratch_path;
using cinemesh::testing::run;

TEST(CinemeshPlan, JsonHasEveryDronesCellsPositionsAndCosts) {
  const CommandResult r = run("plan --scenario suburban --time 8 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["drones"].size(), 3U);
  for (const auto& drone : j["drones"]) {
    ASSERT_EQ(drone["cells"].size(), 6U);  // the current cell and 5 steps
    ASSERT_EQ(drone["positions"].size(), 6U);
    for (const auto& cell : drone["cells"]) {
      EXPECT_GE(cell[0].get<int>(), 0);
      EXPECT_LT(cell[0].get<int>(), 16);
      EXPECT_LT(cell[1].get<int>(), 6);
      EXPECT_LT(cell[2].get<int>(), 6);
    }
  }
  double sum = 0.0;
  for (const char* term : {"diversity", "collision", "visibility", "obstacle", "occlusion", "prior", "no_fly", "orbit"}) {
    ASSERT_TRUE(j["costs"].contains(term)) << term;
    sum += j["costs"][term].get<double>();
  }
  EXPECT_NEAR(j["total"].get<double>(), sum, 1e-6 * std::max(1.0, sum));
  EXPECT_GT(j["planning_ms"].get<double>(), 0.0);
  EXPECT_EQ(j["planner"], "greedy+refine") << "refined by default";
}

TEST(CinemeshPlan, ExactIsNoWorseThanGreedyAndRefined) {
  const CommandResult greedy = run("plan --scenario open-field --drones 2 --time 20 --greedy --json");
  const CommandResult refined = run("plan --scenario open-field --drones 2 --time 20 --json");
  const CommandResult exact = run("plan --scenario open-field --drones 2 --time 20 --exact --json");
  ASSERT_EQ(greedy.exit_code, 0) << greedy.err;
  ASSERT_EQ(refined.exit_code, 0) << refined.err;
  ASSERT_EQ(exact.exit_code, 0) << exact.err;
  const double g = nlohmann::json::parse(greedy.out)["total"];
  const double r = nlohmann::json::parse(refined.out)["total"];
  const double e = nlohmann::json::parse(exact.out)["total"];
  EXPECT_LE(e, r + 1e-4);
  EXPECT_LE(r, g + 1e-4);
}

TEST(CinemeshPlan, HumanOutputNamesTheTermsAndTheTime) {
  const CommandResult r = run("plan --scenario narrow-gap --drones 4");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("drone 3"), std::string::npos);
  EXPECT_NE(r.out.find("occlusion"), std::string::npos);
  EXPECT_NE(r.out.find("dolly"), std::string::npos) << "every term of the total";
  EXPECT_NE(r.out.find("planning time"), std::string::npos);
}

TEST(CinemeshPlan, PrevizWritesPlanJsonAndPicture) {
  const auto dir = scratch_path("previz");
  const CommandResult r = run("plan --scenario narrow-gap --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("previz: t ="), std::string::npos) << "progress is shown";
  ASSERT_TRUE(std::filesystem::exists(dir / "plan.png"));
  EXPECT_GT(std::filesystem::file_size(dir / "plan.png"), 10000U);
  std::ifstream in(dir / "plan.json");
  const auto j = nlohmann::json::parse(in);
  const int plans = j["summary"]["plans"];
  EXPECT_EQ(plans, static_cast<int>(j["plans"].size()));
  EXPECT_EQ(plans, 126);  // 25 s of script, a plan every 0.2 s
  EXPECT_EQ(j["plans"][10]["drones"].size(), 3U);
  EXPECT_EQ(j["summary"]["plans_with_no_fly_cells"].get<int>(), 0);
  // Planned waypoints keep the collision distance (1.5 m by default); between plans the
  // previz only interpolates (the onboard local planner keeps drones apart in flight).
  EXPECT_GE(j["summary"]["closest_planned_pair_m"].get<double>(), 1.5);
  EXPECT_GT(j["summary"]["closest_drone_pair_m"].get<double>(), 0.0);
  std::filesystem::remove_all(dir);
}

TEST(CinemeshPlan, InvalidScenarioNamesFileKeyAndReason) {
  const auto dir = scratch_path("bad");
  std::filesystem::create_directories(dir);
  std::ifstream good(std::string(CINEMESH_SCENARIO_DIR) + "/open-field.yaml");
  std::string text((std::istreambuf_iterator<char>(good)), std::istreambuf_iterator<char>());
  text.replace(text.find("resolution: 0.25"), 16, "resolution: -1");
  std::ofstream(dir / "bad.yaml") << text;
  const CommandResult r = run("plan --scenario " + (dir / "bad.yaml").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("world.resolution: expected a number in [0.05, 5], got '-1'"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

TEST(CinemeshPlan, UnknownScenarioAndBadOptionsFailClearly) {
  const CommandResult missing = run("plan --scenario no-such-place");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("no shipped scenario of that name"), std::string::npos) << missing.err;
  const CommandResult late = run("plan --scenario suburban --time 999");
  EXPECT_EQ(late.exit_code, 1);
  EXPECT_NE(late.err.find("past the end of the scenario"), std::string::npos) << late.err;
  const CommandResult too_many = run("plan --scenario suburban --exact");  // 3 drones: 576^3 joint states
  EXPECT_EQ(too_many.exit_code, 1);
  EXPECT_NE(too_many.err.find("joint states"), std::string::npos) << too_many.err;
  EXPECT_NE(run("plan --scenario suburban --exact --greedy").exit_code, 0);
  EXPECT_EQ(run("plan").exit_code, 1);
  const CommandResult unknown = run("plan --scenario suburban --no-such-option");
  EXPECT_EQ(unknown.exit_code, 1) << "CLI11's own codes are 100 and up";
  EXPECT_NE(unknown.err.find("--no-such-option"), std::string::npos) << unknown.err;
}

TEST(CinemeshCli, NoNumericOptionTakesANanOrAnInfinity) {
  // CLI11 reads them as numbers, and a range check lets a NaN through.
  for (const auto& [command, option] : std::vector<std::pair<std::string, std::string>>{
           {"run --duration nan", "--duration: 'nan'"},
           {"run --pace NaN", "--pace: 'NaN'"},
           {"fly --duration inf", "--duration: 'inf'"},
           {"plan --scenario suburban --time=-infinity", "--time: '-infinity'"},
           {"bebop-emulator --for nan", "--for: 'nan'"}}) {
    const CommandResult r = run(command);
    EXPECT_EQ(r.exit_code, 1) << command << "\n" << r.err;
    EXPECT_NE(r.err.find(option + " is not a finite number"), std::string::npos) << command << "\n" << r.err;
  }
  EXPECT_EQ(run("plan --scenario suburban --time 1e400").exit_code, 1) << "beyond a double's range";
}

TEST(CinemeshBench, QuickPlannerBenchReportsEverySection) {
  const CommandResult r = run("bench planner --quick --json --seeds 10");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["table"].size(), 3U);
  for (const auto& row : j["table"]) {
    EXPECT_EQ(row["drones"], 3);
    EXPECT_EQ(row["horizon"], 5);
    for (const char* planner : {"cinemesh", "reference"}) {
      EXPECT_GT(row[planner]["median_ms"].get<double>(), 0.0);
      EXPECT_GE(row[planner]["p90_ms"].get<double>(), row[planner]["median_ms"].get<double>());
      EXPECT_GT(row[planner]["peak_mb"].get<double>(), 1.0);
    }
    EXPECT_EQ(row["states"].get<int>(), row["lattice"][0].get<int>() * row["lattice"][1].get<int>() *
                                            row["lattice"][2].get<int>() * 5);
  }
  EXPECT_EQ(j["drones_scaling"].size(), 4U);
  EXPECT_EQ(j["horizon_scaling"].size(), 5U);
  EXPECT_GT(j["exact"]["time_s"].get<double>(), 0.0);
  EXPECT_EQ(j["greedy_gap"]["seeds"], 10);
  EXPECT_GE(j["greedy_gap"]["mean_ratio"].get<double>(), 1.0);
  EXPECT_GE(j["greedy_gap"]["worst_ratio"].get<double>(), j["greedy_gap"]["mean_ratio"].get<double>());
  EXPECT_GE(j["greedy_gap"]["refined_mean_ratio"].get<double>(), 1.0);
  // Refinement starts from the greedy plan and keeps only what lowers the cost.
  EXPECT_GT(j["refinement"]["greedy"]["median_ms"].get<double>(), 0.0);
  EXPECT_GT(j["refinement"]["refined"]["median_ms"].get<double>(), 0.0);
  EXPECT_GT(j["refinement"]["rounds_mean"].get<double>(), 0.0) << "random starts leave refinement something to do";
  EXPECT_LE(j["refinement"]["cost_ratio_mean"].get<double>(), 1.0 + 1e-9);
}

}  // namespace

namespace {

TEST(CinemeshBench, QuickLocalPlannerBenchReportsBothScenariosAndTheTracker) {
  const CommandResult r = run("bench local-planner --quick --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["scenarios"].size(), 2U);
  for (const auto& s : j["scenarios"]) {
    for (const char* method : {"covariant", "plain"}) {
      EXPECT_GT(s[method]["median_ms"].get<double>(), 0.0);
      EXPECT_GE(s[method]["p99_ms"].get<double>(), s[method]["median_ms"].get<double>());
      EXPECT_GE(s[method]["iterations"].get<double>(), 1.0);
    }
    // Covariant descent needs far fewer iterations than plain descent to the same cost.
    EXPECT_LT(s["covariant"]["iterations"].get<double>(), s["plain"]["iterations"].get<double>());
  }
  EXPECT_GT(j["tracker_step_us"].get<double>(), 0.0);
}

TEST(CinemeshBench, QuickVideoBenchMeasuresBothCodecsAndTheStream) {
  const CommandResult r = run("bench video --quick --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frame_size"], nlohmann::json::array({856, 480}));
  for (const char* codec : {"h264", "jpeg_q90_baseline"}) {
    for (const char* step : {"encode_ms", "decode_ms"}) {
      EXPECT_GT(j[codec][step]["p50"].get<double>(), 0.0) << codec << " " << step;
      EXPECT_GE(j[codec][step]["p99"].get<double>(), j[codec][step]["p50"].get<double>());
    }
  }
  EXPECT_LT(j["h264"]["bytes_per_frame"].get<double>(), j["jpeg_q90_baseline"]["bytes_per_frame"].get<double>())
      << "inter-frame coding is what H.264 is for";
  EXPECT_EQ(j["stream"]["pictures"], j["frames"]) << "loopback loses nothing";
  EXPECT_GT(j["stream"]["latency_ms"]["p50"].get<double>(), 0.0);
  EXPECT_GT(j["stream"]["bytes_per_s"].get<double>(), 0.0);
}

TEST(CinemeshBench, QuickDetectionBenchMeetsTheTargetsOnTheLabelledClip) {
  const CommandResult r = run("bench detection --quick --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& ours = j["cinemesh"];
  EXPECT_GE(ours["recall"].get<double>(), 0.80) << j.dump(1);
  EXPECT_GE(ours["precision"].get<double>(), 0.90) << j.dump(1);
  // The target. Behind the lamp post in this stretch her colours stall while she walks on:
  // without keeping her velocity through the stall she is lost there (docs/detection.md).
  EXPECT_GE(ours["track_kept_pct"].get<double>(), 95.0) << j.dump(1);
  EXPECT_EQ(ours["identity_switches"], 0) << j.dump(1);
  EXPECT_GT(ours["mean_iou"].get<double>(), 0.6);
  // The baseline in the same run: plain full-frame HOG finds fewer people, more slowly.
  const auto& plain = j["baseline"];
  EXPECT_LT(plain["recall"].get<double>(), ours["recall"].get<double>());
  EXPECT_EQ(plain["frames"], ours["frames"]);
  EXPECT_GT(j["drone_tracking"]["found"].get<int>(), j["drone_tracking"]["frames"].get<int>() * 9 / 10) << "her on the bench's camera";
}

TEST(CinemeshDetect, WritesEveryPersonsBoxPerFrameAndTheFramesDrawn) {
  const auto out = scratch_path("detect");
  const std::string data = "/usr/share/doc/opencv-doc/examples/data/";
  const CommandResult r = run("detect " + data + "basketball1.png --json --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto line = nlohmann::json::parse(r.out.substr(0, r.out.find('\n')));
  EXPECT_EQ(line["frame"], 0);
  ASSERT_TRUE(line["boxes"].is_array());
  for (const auto& box : line["boxes"]) EXPECT_EQ(box.size(), 5U) << "x, y, w, h, score";
  EXPECT_TRUE(std::filesystem::exists(out / "basketball1-000000.jpg"));
  // A video, every 100th frame searched whole: one line each.
  const CommandResult video = run("detect " + data + "vtest.avi --json --every 100");
  ASSERT_EQ(video.exit_code, 0) << video.err;
  std::istringstream lines(video.out);
  int frames = 0, people = 0;
  for (std::string l; std::getline(lines, l);) {
    const auto j = nlohmann::json::parse(l);
    EXPECT_EQ(j["frame"], 100 * frames);
    people += static_cast<int>(j["boxes"].size());
    ++frames;
  }
  EXPECT_EQ(frames, 8) << "vtest.avi: 795 frames";
  EXPECT_GE(people, 8 * 3) << "vtest.avi has 4-8 people a frame";
  // Bad input: a clear error naming it.
  const CommandResult missing = run("detect /nonexistent.mp4");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("/nonexistent.mp4: no such file"), std::string::npos) << missing.err;
  const CommandResult bad = run("detect " + data + "vtest.avi --detector sift");
  EXPECT_NE(bad.err.find("unknown detector 'sift'"), std::string::npos) << bad.err;
}

/// A `cinemesh` process left running (an emulator) whose first stdout line is read; stopped on destruction.
class Background {
 public:
  explicit Background(const std::string& arguments) {
    int fds[2];
    if (pipe(fds) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(fds[1], STDOUT_FILENO);
      close(fds[0]);
      close(fds[1]);
      execl("/bin/sh", "sh", "-c", ("exec " + std::string(CINEMESH_BIN) + " " + arguments).c_str(), nullptr);
      _exit(127);
    }
    close(fds[1]);
    out_ = fdopen(fds[0], "r");
  }
  ~Background() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
    }
    if (out_ != nullptr) fclose(out_);
  }
  std::string first_line() {
    std::array<char, 512> line{};
    return out_ != nullptr && fgets(line.data(), line.size(), out_) != nullptr ? std::string(line.data()) : std::string();
  }

 private:
  pid_t pid_ = -1;
  FILE* out_ = nullptr;
};

/// The discovery address a standalone emulator's banner names (empty if it printed none).
std::string emulator_address(Background& emulator) {
  const std::string banner = emulator.first_line();
  const auto colon = banner.find(':');
  if (colon == std::string::npos) return "";
  return "127.0.0.1:" + std::to_string(std::stoi(banner.substr(colon + 1)));
}

TEST(CinemeshBebop, FliesTheEmulatorByHand) {
  Background emulator("bebop-emulator --port 0 --for 60 --status-every 0");
  const std::string address = emulator_address(emulator);
  ASSERT_FALSE(address.empty());

  CommandResult r = run("bebop " + address + " status --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["flying_state"], "landed");
  EXPECT_EQ(j["battery_percent"], 100);
  EXPECT_TRUE(j["link"]["connected"].get<bool>());

  r = run("bebop " + address + " takeoff");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("hovering"), std::string::npos) << r.out;

  r = run("bebop " + address + " pcmd 0 0 0 60 --for 1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["altitude"].get<double>(), 1.3) << "climbed on gaz";
  EXPECT_GE(j["link"]["pcmd_sent"].get<int>(), 15);

  r = run("bebop " + address + " pcmd 0 60 0 0 --for 1.5 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  const auto& v = j["velocity_enu"];
  EXPECT_GT(std::hypot(v[0].get<double>(), v[1].get<double>()), 1.0) << "moving forward on pitch";

  r = run("bebop " + address + " land");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("landed"), std::string::npos) << r.out;
}

TEST(CinemeshBebop, VideoDecodesTheEmulatorsH264Stream) {
  Background emulator("bebop-emulator --port 0 --for 60 --status-every 0 --scenario open-field");
  const std::string address = emulator_address(emulator);
  ASSERT_FALSE(address.empty());
  const CommandResult r = run("bebop " + address + " video --for 3 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["width"], 856);
  EXPECT_EQ(j["height"], 480);
  EXPECT_GE(j["pictures"].get<int>(), 30) << "3 s at 15 fps";
  EXPECT_EQ(j["packets_lost"], 0);
  EXPECT_TRUE(j["latency_ms_median"].is_number());
}

TEST(Interop, FfprobeAndFfmpegPlayTheEmulatorsStreamWithParrotsSdp) {
  if (cinemesh::testing::run_command("command -v ffprobe").exit_code != 0) {
    GTEST_SKIP() << "no ffprobe (scripts/install-deps installs ffmpeg)";
  }
  Background emulator("bebop-emulator --port 0 --for 60 --status-every 0 --scenario suburban");
  const std::string address = emulator_address(emulator);
  ASSERT_FALSE(address.empty());
  const auto dir = scratch_path("sdp");
  std::filesystem::create_directories(dir);
  const std::string sdp = (dir / "bebop.sdp").string();
  // A port of this test process's own range, apart from other tests' (RTCP on the next).
  const int port = 40000 + 2 * (static_cast<int>(::getpid()) % 5000);
  Background viewer("bebop " + address + " video --for 15 --stream-port " + std::to_string(port) + " --sdp " + sdp);
  ASSERT_NE(viewer.first_line().find("SDP in"), std::string::npos);
  std::ifstream file(sdp);
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("m=video " + std::to_string(port) + " RTP/AVP 96"), std::string::npos) << text;
  EXPECT_NE(text.find("a=rtpmap:96 H264/90000"), std::string::npos) << text;
  // Players no one here wrote: ffprobe names the stream, ffmpeg decodes 20 pictures of it.
  CommandResult r = cinemesh::testing::run_command(
      "timeout 10 ffprobe -v error -protocol_whitelist file,rtp,udp -select_streams v -show_entries "
      "stream=codec_name,width,height -of json -i " + sdp);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["streams"].size(), 1U) << r.out;
  EXPECT_EQ(j["streams"][0]["codec_name"], "h264");
  EXPECT_EQ(j["streams"][0]["width"], 856);
  EXPECT_EQ(j["streams"][0]["height"], 480);
  const std::string raw = (dir / "frames.gray").string();
  r = cinemesh::testing::run_command("timeout 10 ffmpeg -v error -protocol_whitelist file,rtp,udp -i " + sdp +
                                     " -frames:v 20 -f rawvideo -pix_fmt gray -y " + raw);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::filesystem::file_size(raw), 20U * 856U * 480U);
  std::filesystem::remove_all(dir);
}

TEST(CinemeshBebop, BadArgumentsAndUnreachableDronesFailClearly) {
  CommandResult r = run("bebop 127.0.0.1:9 pcmd 1 2 3");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("four values"), std::string::npos) << r.err;
  r = run("bebop 127.0.0.1:9 pcmd 0 0 0 101");
  EXPECT_NE(r.err.find("outside -100..100"), std::string::npos) << r.err;
  r = run("bebop 127.0.0.1:9 hover");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("hover"), std::string::npos) << r.err;
  r = run("bebop 192.168.42:x status");
  EXPECT_NE(r.err.find("port must be a number"), std::string::npos) << r.err;
  r = run("bebop 127.0.0.1:9 status");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("Connection refused"), std::string::npos) << r.err;
}

TEST(CinemeshFly, AShortFlightWritesMetricsPictureAndVideos) {
  const auto dir = scratch_path("fly");
  const CommandResult r = run("fly --scenario open-field --drones 2 --duration 3 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("all landed: yes"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("real time"), std::string::npos) << "progress on stderr";
  std::ifstream metrics_file(dir / "metrics.json");
  ASSERT_TRUE(metrics_file.good());
  const auto m = nlohmann::json::parse(metrics_file);
  for (const char* key : {"duration_s", "actor_in_frame_pct", "actor_occluded_pct", "inter_drone_visibility_pct",
                          "collisions", "min_drone_drone_m", "min_drone_obstacle_m", "mean_camera_separation_deg",
                          "tracking_rms_m", "sim_speed"}) {
    EXPECT_TRUE(m.contains(key)) << key;
  }
  EXPECT_TRUE(m["collisions"].empty());
  EXPECT_GT(m["actor_in_frame_pct"].get<double>(), 90.0);
  EXPECT_GT(std::filesystem::file_size(dir / "topdown.png"), 1000U);
  for (const char* video : {"camera-0.mp4", "camera-1.mp4"}) {
    cv::VideoCapture capture((dir / video).string());
    ASSERT_TRUE(capture.isOpened()) << video;
    EXPECT_GT(capture.get(cv::CAP_PROP_FRAME_COUNT), 15.0 * m["duration_s"].get<double>() - 2.0) << "15 frames per second";
  }
}

TEST(CinemeshFly, PlansOnWhatTheCamerasSee) {
  // Suburban's walk: the planner flies on the actor as detection, triangulation and the
  // filter have her, never on her script; the bench judges against ground truth.
  const auto dir = scratch_path("fly_perception");
  const CommandResult r = run("fly --scenario suburban --perception --no-video --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("perception: actor position RMS"), std::string::npos) << r.out;
  std::ifstream metrics_file(dir / "metrics.json");
  const auto m = nlohmann::json::parse(metrics_file);
  SCOPED_TRACE(m.dump(1));
  EXPECT_LE(m["actor_position_rms_m"].get<double>(), 0.3) << "issue 6 target, while 2+ cameras see her";
  EXPECT_LE(m["forecast_2s_error_m"].get<double>(), 0.6) << "issue 6 target for walking";
  EXPECT_GT(m["perception_fixes"]["triangulated"].get<int>(), 100);
  EXPECT_TRUE(m["collisions"].empty());
  EXPECT_GE(m["actor_in_frame_pct"].get<double>(), 95.0);
  EXPECT_NE(run("fly --perception --no-render").exit_code, 0) << "perception needs the cameras";
}

TEST(CinemeshFly, BadScenarioAndOptionsFailClearly) {
  CommandResult r = run("fly --scenario no-such-place");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("no-such-place"), std::string::npos) << r.err;
  r = run("fly --drones 0");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--drones"), std::string::npos) << r.err;
}

TEST(CinemeshRun, ADistributedFlightOverDdsLandsCleanly) {
  const auto dir = scratch_path("run");
  const CommandResult r = run("run --scenario open-field --drones 2 --duration 3 --no-record --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.err.find("loopback only"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "flight.mcap")) << "--no-record";
  EXPECT_NE(r.out.find("metrics.json, report.md, topdown.png, paths.csv, camera-0.mp4, live_cut.mp4"), std::string::npos)
      << "what it says it wrote\n" << r.out;
  std::ifstream metrics_file(dir / "metrics.json");
  ASSERT_TRUE(metrics_file.good());
  const auto m = nlohmann::json::parse(metrics_file);
  EXPECT_EQ(m["drones"], 2);
  EXPECT_EQ(m["scenario"], "open-field");
  EXPECT_EQ(m["mode"], "lockstep");
  EXPECT_EQ(m["late_ticks"], 0) << "every node answered every tick";
  EXPECT_TRUE(m["all_landed"].get<bool>());
  EXPECT_TRUE(m["collisions"].empty());
  EXPECT_GT(m["actor_in_frame_pct"].get<double>(), 90.0);
  EXPECT_GT(m["filmed_s"].get<double>(), 2.9);
  // Latency figures from the drones' reports: a plan every 0.2 s of the 3 s shoot, per drone.
  for (const char* key : {"plan_age_ms", "obs_to_pcmd_ms"}) {
    ASSERT_TRUE(m[key].is_object()) << key;
    EXPECT_GE(m[key]["samples"].get<int>(), 2 * 10) << key;
    EXPECT_GT(m[key]["p50"].get<double>(), 0.0) << key;
    EXPECT_GE(m[key]["p99"].get<double>(), m[key]["p50"].get<double>()) << key;
  }
  for (const char* file : {"report.md", "topdown.png", "camera-0.mp4", "camera-1.mp4", "cyclonedds.xml", "logs/hil.log",
                           "logs/master.log", "logs/onboard-0.log", "logs/onboard-1.log"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / file)) << file;
  }
  std::ifstream config(dir / "cyclonedds.xml");
  const std::string xml((std::istreambuf_iterator<char>(config)), std::istreambuf_iterator<char>());
  EXPECT_NE(xml.find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
}

TEST(CinemeshRecord, AFlightsRecordingTellsWhatTheBenchMeasuredAndSurvivesACut) {
  const auto dir = scratch_path("record");
  CommandResult r = run("run --scenario open-field --drones 2 --duration 3 --no-video --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto bench = nlohmann::json::parse(std::ifstream(dir / "metrics.json"));
  const nlohmann::json& recording = bench["recording"];
  ASSERT_TRUE(recording["complete"].get<bool>()) << recording.dump(1);
  EXPECT_EQ(recording["samples_dropped"], 0);
  EXPECT_EQ(recording["samples_written"], recording["samples_received"]);
  EXPECT_GT(recording["samples_written"].get<int>(), 1000);

  r = run("report " + (dir / "flight.mcap").string() + " --out " + (dir / "from-recording").string());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto m = nlohmann::json::parse(std::ifstream(dir / "from-recording" / "metrics.json"));
  SCOPED_TRACE(m.dump(1).substr(0, 4000));
  EXPECT_TRUE(m["recording"]["complete"].get<bool>());
  EXPECT_EQ(m["drones"], 2);
  // The closest pair by the drones' own estimates, against the bench's truth: within the estimates' error.
  EXPECT_NEAR(m["min_drone_drone_m"].get<double>(), bench["min_drone_drone_m"].get<double>(), 0.1);
  // A bench recording carries its ground truth: the bench's own closest pair, and the estimates' misses.
  ASSERT_TRUE(m["truth"].is_object());
  EXPECT_NEAR(m["truth"]["min_drone_drone_m"].get<double>(), bench["min_drone_drone_m"].get<double>(), 1e-9);
  EXPECT_LT(m["truth"]["state_error_rms_m"].get<double>(), 0.1);
  EXPECT_GT(m["truth"]["states_judged"].get<int>(), 500);
  // A plan's age on arrival is the first part of its age at a drone (which waits for its tick).
  // Both are scheduling delays on a shared machine: the recorder's median is held to the
  // drones' 99th percentile, which still catches a wrong clock or unit.
  EXPECT_GT(m["plan_delivery_ms"]["samples"].get<int>(), 10);
  EXPECT_LE(m["plan_delivery_ms"]["p50"].get<double>(), bench["plan_age_ms"]["p99"].get<double>() + 1.0);
  std::vector<std::string> phases, bench_phases;
  for (const auto& p : m["mission"]["phases"]) phases.push_back(p["phase"]);
  for (const auto& p : bench["mission"]["phases"]) bench_phases.push_back(p["phase"]);
  EXPECT_EQ(phases, bench_phases);
  EXPECT_EQ(m["cuts"].size(), bench["cuts_received"].get<std::size_t>());
  // The master lived: no standby's director cut (its first cut would beat the master's to a reader at times).
  for (const auto& cut : m["cuts"]) EXPECT_EQ(cut["planner"], "master") << cut.dump();
  EXPECT_EQ(m["rejected_samples"].size(), 0U);
  for (const char* file : {"report.md", "topdown.png"}) EXPECT_TRUE(std::filesystem::exists(dir / "from-recording" / file)) << file;

  // Power lost mid-flight: the file cut in two is read, and made whole, up to its last whole chunk.
  const auto size = std::filesystem::file_size(dir / "flight.mcap");
  std::filesystem::copy_file(dir / "flight.mcap", dir / "cut.mcap");
  std::filesystem::resize_file(dir / "cut.mcap", size / 2);
  r = run("record --recover " + (dir / "cut.mcap").string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto recovered = nlohmann::json::parse(r.out);
  EXPECT_FALSE(recovered["was_complete"].get<bool>());
  EXPECT_GT(recovered["messages"].get<int>(), 100);
  EXPECT_TRUE(std::filesystem::exists(dir / "cut-recovered.mcap"));
  r = run("report " + (dir / "cut-recovered.mcap").string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = run("report " + (dir / "metrics.json").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("not an MCAP file"), std::string::npos) << r.err;
}

TEST(CinemeshRun, AScriptedSelectIsRefusedBeforeAnythingStarts) {
  // Whom a click is on is known only in a camera image: a script cannot pick her.
  const auto dir = scratch_path("scripted_select");
  std::filesystem::create_directories(dir);
  const auto commands = dir / "commands.txt";
  std::ofstream(commands) << "go takeoff\n12 select 1\n";
  const CommandResult r = run("run --no-video --scenario open-field --commands " + commands.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.err.find(":2: select is a click on a person in a camera tile"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "metrics.json")) << "no flight";
}

TEST(CinemeshRun, BadFaultsAreRefusedBeforeAnythingStarts) {
  const auto dir = scratch_path("bad_fault");
  CommandResult r = run("run --fault explode@3 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("unknown fault 'explode'"), std::string::npos) << r.err;
  r = run("run --drones 2 --fault kill-drone:7@3 --out " + dir.string());
  EXPECT_NE(r.err.find("no drone 7 in a team of 2"), std::string::npos) << r.err;
  r = run("run --fault kill-master@soon --out " + dir.string());
  EXPECT_NE(r.err.find("T must be a time"), std::string::npos) << r.err;
  r = run("run --drones 2 --fault restart-drone:1@9 --fault kill-drone:1@12 --out " + dir.string());
  EXPECT_NE(r.err.find("restarts drone 1, which no earlier kill-drone fault stops"), std::string::npos) << r.err;
  r = run("run --drones 2 --fault freeze-telemetry:1@5 --out " + dir.string());
  EXPECT_NE(r.err.find("expected freeze-telemetry:I@T+D"), std::string::npos) << r.err;
  r = run("run --drones 2 --fault link-loss:1.5 --out " + dir.string());
  EXPECT_NE(r.err.find("P must be a fraction of packets in (0, 1)"), std::string::npos) << r.err;
  r = run("run --drones 2 --fault partition:1@5+2 --out " + dir.string());
  EXPECT_NE(r.err.find("it needs --mesh"), std::string::npos) << r.err;
  r = run("run --drones 2 --mesh --fault partition:4@5+2 --out " + dir.string());
  EXPECT_NE(r.err.find("expected partition:I@T+D with I a drone of the 2"), std::string::npos) << r.err;
  r = run("run --drones 2 --fault freeze-telemetry:1@5+2 --fault restart-drone:1@9 --out " + dir.string());
  EXPECT_NE(r.err.find("which no earlier kill-drone fault stops"), std::string::npos) << "a freeze is not a kill\n" << r.err;
  r = run("run --keys " + dir.parent_path().string() + " --out " + dir.string());
  EXPECT_NE(r.err.find("--keys requires --secure"), std::string::npos) << r.err;
  r = run("run --ground --mesh --out " + dir.string());
  EXPECT_NE(r.err.find("--ground with --mesh"), std::string::npos) << r.err;
  r = run("run --ground-listen 127.0.0.1:9000 --out " + dir.string());
  EXPECT_NE(r.err.find("--ground-listen requires --ground"), std::string::npos) << r.err;
  r = run("run --realtime --pace 2 --out " + dir.string());
  EXPECT_NE(r.err.find("excludes"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "logs")) << "nothing was started";
}

TEST(CinemeshKeys, InitMakesEveryIdentityAndRefusesToOverwrite) {
  const auto dir = scratch_path("keys");
  CommandResult r = run("keys init " + dir.string() + " --drones 2 --days 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"bench", "master", "ground", "standby-0", "standby-1", "drone-0", "drone-1"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / name / "identity.pem")) << name;
    EXPECT_TRUE(std::filesystem::exists(dir / name / "identity.key")) << name;
    EXPECT_EQ(std::filesystem::status(dir / name / "identity.key").permissions() & std::filesystem::perms::others_read,
              std::filesystem::perms::none) << "private keys are the owner's only";
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "drone-2"));
  std::ifstream in(dir / "permissions.xml");
  const std::string permissions((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(permissions.find("<subject_name>CN=drone-1,O=cinemesh</subject_name>"), std::string::npos) << permissions;
  EXPECT_NE(permissions.find("<partition>drone-1</partition>"), std::string::npos) << permissions;
  EXPECT_TRUE(std::filesystem::exists(dir / "governance.p7s"));
  EXPECT_TRUE(std::filesystem::exists(dir / "permissions.p7s"));
  r = run("keys init " + dir.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("already holds a CA; --force"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

TEST(CinemeshRun, NodesRejectBadArgumentsClearly) {
  const std::filesystem::path bin = std::filesystem::path(CINEMESH_BIN).parent_path();
  const auto node = [&](const std::string& command) {
    const std::string line = (bin / command).string() + " 2>&1";
    FILE* pipe = popen(line.c_str(), "r");
    std::string out;
    std::array<char, 512> buffer{};
    while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) out += buffer.data();
    const int status = pclose(pipe);
    return std::make_pair(WEXITSTATUS(status), out);
  };
  const std::string scenario = std::string(CINEMESH_SCENARIO_DIR) + "/open-field.yaml";
  auto [code, out] = node("cinemesh-onboard --scenario " + scenario);
  EXPECT_EQ(code, 1);
  EXPECT_NE(out.find("--drone is required"), std::string::npos) << out;
  std::tie(code, out) = node("cinemesh-onboard --scenario " + scenario + " --drones 2 --drone 5 --bebop 127.0.0.1:9");
  EXPECT_EQ(code, 1);
  EXPECT_NE(out.find("not in a team of 2"), std::string::npos) << out;
  std::tie(code, out) = node("cinemesh-master --scenario /no/such.yaml");
  EXPECT_EQ(code, 1);
  EXPECT_NE(out.find("such.yaml"), std::string::npos) << out;
  std::tie(code, out) = node("cinemesh-master --scenario " + scenario + " --duration nan");
  EXPECT_EQ(code, 1);
  EXPECT_NE(out.find("--duration: 'nan' is not a finite number"), std::string::npos) << out;
  std::tie(code, out) = node("cinemesh-hil --scenario " + scenario + " --domain 999");
  EXPECT_EQ(code, 1);
  EXPECT_NE(out.find("--domain"), std::string::npos) << out;
  std::tie(code, out) = node("cinemesh-ground --scenario " + scenario + " --listen localhost");
  EXPECT_EQ(code, 1);
  EXPECT_NE(out.find("expected HOST:PORT"), std::string::npos) << out;
  std::tie(code, out) = node("cinemesh-ground --scenario " + scenario + " --listen 192.0.2.1:8080");
  EXPECT_EQ(code, 1);
  EXPECT_NE(out.find("cannot listen on 192.0.2.1:8080"), std::string::npos) << "not this host's address\n" << out;
}

TEST(CinemeshRun, DistributedLockStepRunsAreIdentical) {
  nlohmann::json runs[2];
  for (int k = 0; k < 2; ++k) {
    const auto dir = scratch_path("run_repeat_" + std::to_string(k));
    const CommandResult r = run("run --scenario narrow-gap --drones 2 --duration 3 --no-video --out " + dir.string());
    ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
    EXPECT_NE(r.out.find("wrote into " + dir.string() + "/: metrics.json, report.md"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find(".mp4"), std::string::npos) << "no video, and none said to be written\n" << r.out;
    std::ifstream in(dir / "metrics.json");
    runs[k] = cinemesh::testing::without_wall_clock_figures(nlohmann::json::parse(in));
  }
  EXPECT_EQ(flight_difference(runs[0], runs[1]), "")
      << "four processes over DDS and ARSDK3, in lock-step, fly the same flight twice";
}

TEST(CinemeshRun, TheOutFolderIsCheckedBeforeAnythingFlies) {
  const auto dir = scratch_path("out_checks");
  std::filesystem::create_directories(dir);
  const auto file = dir / "a-file";
  std::ofstream(file) << "not a folder\n";
  CommandResult r = run("run --drones 2 --duration 3 --no-video --out " + file.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--out " + file.string() + ": not a folder"), std::string::npos) << r.err;
  r = run("fly --drones 2 --duration 3 --no-render --out " + (file / "sub").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(": cannot make the folder"), std::string::npos) << r.err;
  // An earlier flight's folder: refused, nothing started, nothing written.
  r = run("run --drones 2 --duration 3 --no-video --out " + dir.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("holds files already"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "logs"));
  r = run("fly --scenario open-field --drones 2 --duration 3 --no-render --out " + dir.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("or --force to write into it"), std::string::npos) << r.err;
  r = run("fly --scenario open-field --drones 2 --duration 3 --no-render --force --out " + dir.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "metrics.json"));
  EXPECT_TRUE(std::filesystem::exists(file)) << "--force replaces files of the same name only";
  std::filesystem::remove_all(dir);
}

/// The loopback Cyclone DDS configuration every DDS test uses (ctest gives cli_tests no
/// CYCLONEDDS_URI, so the mission commands are pointed at it with --dds-config).
std::string loopback_dds_config() {
#ifdef CINEMESH_DDS_CONFIG
  return CINEMESH_DDS_CONFIG;
#else
  return (std::filesystem::path(CINEMESH_SCENARIO_DIR).parent_path() / "config" / "cyclonedds-loopback.xml").string();
#endif
}

/// A DDS domain of this test process that no other test's team uses (each test runs in
/// its own process under ctest).
// 201..230: domains `cinemesh run` never picks (it takes 1..200), so no flight of another test is there.
int fresh_domain(int offset) { return 201 + (::getpid() * 13 + offset) % 30; }

/// `cinemesh mission ARGUMENTS` on @p domain, over loopback only.
CommandResult mission(const std::string& arguments, int domain) {
  return run("mission " + arguments + " --domain " + std::to_string(domain) + " --dds-config " + loopback_dds_config());
}

TEST(CinemeshMission, HelpNamesEveryAction) {
  const CommandResult r = run("mission --help");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Each action as a word of its own ("land" not only inside "land-all").
  const auto names = [&](const std::string& action) {
    const auto word_char = [](char c) { return std::islower(static_cast<unsigned char>(c)) != 0 || c == '-'; };
    for (std::size_t at = r.out.find(action); at != std::string::npos; at = r.out.find(action, at + 1)) {
      const std::size_t end = at + action.size();
      if ((at == 0 || !word_char(r.out[at - 1])) && (end == r.out.size() || !word_char(r.out[end]))) return true;
    }
    return false;
  };
  for (const char* action : {"status", "takeoff", "shoot", "stop", "hold", "land-all", "land", "emergency"}) {
    EXPECT_TRUE(names(action)) << action << "\n" << r.out;
  }
  EXPECT_NE(r.out.find("--domain"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--when-go"), std::string::npos) << r.out;
}

TEST(CinemeshMission, AnUnknownActionIsRefused) {
  const CommandResult r = run("mission dance");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE((r.err + r.out).find("dance"), std::string::npos) << "the refusal names the action\n" << r.err << r.out;
}

TEST(CinemeshMission, LandEmergencyAndSelectNeedTheDroneAndTheOthersTakeNone) {
  CommandResult r = run("mission land");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("needs the drone"), std::string::npos) << r.err;
  r = run("mission emergency");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("needs the drone"), std::string::npos) << r.err;
  r = run("mission land-all 1");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("takes no drone"), std::string::npos) << r.err;
  r = run("mission land 16");
  EXPECT_NE(r.exit_code, 0) << "drone ids are 0..15";
  r = run("mission select 1");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("needs the click"), std::string::npos) << r.err;
  r = run("mission land 1 --at 10,20");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("takes no --at"), std::string::npos) << r.err;
  r = run("mission select 1 --at 10");
  EXPECT_NE(r.exit_code, 0) << "a click is X,Y";
}

TEST(CinemeshMission, StatusWithNoPlannerSaysSoWithinTheTimeout) {
  const auto start = std::chrono::steady_clock::now();
  const CommandResult r = mission("status --timeout 0.5", fresh_domain(1));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("no planner's mission state"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "") << "no state to print";
  EXPECT_LT(seconds, 10.0) << "it gives up after --timeout";
}

TEST(CinemeshMission, ACommandWithNoPlannerIsNotSent) {
  const CommandResult r = mission("land-all --timeout 0.5", fresh_domain(2));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("not sent"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("land-all"), std::string::npos) << "it names the command\n" << r.err;
}

// --version and --help (issue 23).

/// The lines of @p text.
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// The subcommands a --help lists under "Subcommands:": each name at two spaces, the
/// further lines of its description deeper.
std::vector<std::string> subcommands_in(const std::string& help) {
  std::vector<std::string> names;
  bool listing = false;
  for (const std::string& line : lines_of(help)) {
    if (!listing) {
      listing = line == "Subcommands:" || line == "SUBCOMMANDS:";
    } else if (line.empty()) {
      break;
    } else if (line.size() > 2 && line.compare(0, 2, "  ") == 0 && line[2] != ' ') {
      names.push_back(line.substr(2, line.find(' ', 2) - 2));
    }
  }
  return names;
}

/// The line of @p help that starts with "Example: ", without that; nullopt if none.
std::optional<std::string> example_in(const std::string& help) {
  for (const std::string& line : lines_of(help)) {
    if (line.rfind("Example: ", 0) == 0) return line.substr(9);
  }
  return std::nullopt;
}

/// Whether @p help names @p option ("--drone" not only inside "--drones").
bool names_option(const std::string& help, const std::string& option) {
  for (std::size_t at = help.find(option); at != std::string::npos; at = help.find(option, at + 1)) {
    const std::size_t end = at + option.size();
    if (end == help.size() || (std::isalnum(static_cast<unsigned char>(help[end])) == 0 && help[end] != '-')) return true;
  }
  return false;
}

/// What `PROGRAM --help` must say: what it does on its first line, its usage, and an example
/// of its own (a command line of @p program whose every --option is one of its options).
void expect_described_with_an_example(const std::string& program, const CommandResult& help) {
  ASSERT_EQ(help.exit_code, 0) << help.err;
  const std::size_t first_line = help.out.find('\n');
  EXPECT_GT(first_line, 0U) << "it says what it does first\n" << help.out;
  EXPECT_EQ(help.out.find("\nUsage:"), first_line) << "in one line, then its usage\n" << help.out;
  const std::optional<std::string> example = example_in(help.out);
  ASSERT_TRUE(example.has_value()) << "no line starting with 'Example: '\n" << help.out;
  EXPECT_EQ(example->rfind(program + " ", 0), 0U) << "an example of " << program << " itself, not of another command\n"
                                                  << help.out;
  std::istringstream words(*example);
  for (std::string word; words >> word;) {
    if (word.rfind("--", 0) == 0) {
      EXPECT_TRUE(names_option(help.out, word)) << "the example's " << word << " is no option\n" << help.out;
    }
  }
}

/// "PROGRAM 0.1.0 (git 168c52b)": the version and the commit built from ("-dirty" if the
/// work tree had changes; "unknown" only built outside a git work tree).
void expect_version(const std::string& program, const CommandResult& r) {
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // "PROGRAM VERSION (git COMMIT)\n", COMMIT a short hash (maybe "-dirty") or "unknown".
  // (Parsed by hand: with ASan, GCC 12 warns maybe-uninitialized inside std::regex.)
  const std::string prefix = program + " " + CINEMESH_PROJECT_VERSION + " (git ";
  ASSERT_TRUE(r.out.starts_with(prefix) && r.out.ends_with(")\n")) << "'" << r.out << "'";
  std::string commit = r.out.substr(prefix.size(), r.out.size() - prefix.size() - 2);
  if (commit.ends_with("-dirty")) commit.resize(commit.size() - 6);
  if (commit == "unknown") {
    EXPECT_FALSE(std::filesystem::exists(std::filesystem::path(CINEMESH_SOURCE_DIR) / ".git"))
        << "built in a git work tree: the commit is known";
    return;
  }
  EXPECT_GE(commit.size(), 7U) << r.out;
  EXPECT_EQ(commit.find_first_not_of("0123456789abcdef"), std::string::npos) << r.out;
}

TEST(CinemeshVersion, PrintsTheVersionAndTheCommit) { expect_version("cinemesh", run("--version")); }

TEST(CinemeshHelp, EverySubcommandSaysWhatItDoesAndGivesAnExample) {
  // Every subcommand the top-level --help lists, and theirs in turn: a new one is walked too.
  std::vector<std::string> commands{""};
  for (std::size_t k = 0; k < commands.size(); ++k) {
    const std::string command = commands[k];  // a copy: the walk appends to commands
    const std::string prefix = command.empty() ? "" : command + " ";
    SCOPED_TRACE("cinemesh " + prefix + "--help");
    const CommandResult help = run(prefix + "--help");
    expect_described_with_an_example(command.empty() ? "cinemesh" : "cinemesh " + command, help);
    for (const std::string& name : subcommands_in(help.out)) commands.push_back(prefix + name);
  }
  // The walk went down into the nested ones (`bench planner` is cinemesh-bench-planner's help).
  for (const char* nested : {"bench planner", "bench local-planner", "bench hil", "bench video", "bench detection",
                             "keys init", "mission", "run", "bebop-emulator"}) {
    EXPECT_NE(std::find(commands.begin(), commands.end(), nested), commands.end()) << nested;
  }
}

TEST(CinemeshVersion, EveryProgramPrintsItsVersionAndItsExample) {
  const std::filesystem::path bin = std::filesystem::path(CINEMESH_BIN).parent_path();
  for (const char* program :
       {"cinemesh-master", "cinemesh-onboard", "cinemesh-ground", "cinemesh-hil", "cinemesh-bench-planner"}) {
    SCOPED_TRACE(program);
    const std::string path = (bin / program).string();
    expect_version(program, cinemesh::testing::run_command(path + " --version"));
    expect_described_with_an_example(program, cinemesh::testing::run_command(path + " --help"));
  }
  // `cinemesh bench planner` runs cinemesh-bench-planner, which prints its own version.
  expect_version("cinemesh-bench-planner", run("bench planner --version"));
}

}  // namespace
