#pragma once
// Subcommands of the `cinemesh` tool. Each registers its options on the app and
// returns the function that runs it once the command line is parsed. A companion
// computer's build (CINEMESH_BUILD=nodes) has bebop, mission, keys and bench planner; the
// desktop's (all) has every command.

#include "cinemesh/common/command_line.hpp"


#include <filesystem>
#include <functional>
#include <string>

namespace cinemesh::cli {

using Runner = std::function<int()>;

/// `cinemesh plan`: one plan at an instant, or a previsualization of the whole shoot.
Runner add_plan_command(CommandLine& app);

/// `cinemesh bench planner`: the planner benchmark (the paper's Table I and more).
Runner add_bench_command(CommandLine& app);

/// `cinemesh bench local-planner`: the onboard optimizer and tracker timings.
int run_local_planner_bench(bool json, bool quick);

/// `cinemesh bebop ADDRESS ACTION`: fly a Bebop by hand.
Runner add_bebop_command(CommandLine& app);

/// `cinemesh bebop-emulator`: one emulated Bebop 2 in real time.
Runner add_bebop_emulator_command(CommandLine& app);

/// `cinemesh fly`: the whole stack in one process on the HIL bench; exit 3 when something collided.
Runner add_fly_command(CommandLine& app);

/// `cinemesh bench hil`: the bench's speed with and without cameras, and the renderer's frame time.
int run_hil_bench(bool json, bool quick);
/// `cinemesh bench video`: H.264 encode/decode per 856 x 480 frame (JPEG beside it), and the
/// stream's latency over loopback in real time.
int run_video_bench(bool json, bool quick);

/// What `cinemesh bench detection` runs.
struct DetectionBenchOptions {
  bool json = false;
  bool quick = false;               ///< Labelled frames 10-19 only (the clip's second quarter).
  std::string detector = "hog";     ///< cinemesh's detector (--detector).
  std::filesystem::path labels;     ///< Empty: the shipped vtest-people.json.
  std::filesystem::path video;      ///< Empty: the labels' source.
};
/// `cinemesh bench detection`: the person detector and tracker on labelled real footage
/// (vtest.avi) against plain full-frame HOG, and her tracked on the bench's camera.
int run_detection_bench(const DetectionBenchOptions& options);

/// `cinemesh detect VIDEO|IMAGE...`: every person's box and score per frame, as JSON lines.
Runner add_detect_command(CommandLine& app);

/// `cinemesh record`: the flight recorder (every topic into one MCAP file), and `--recover`.
Runner add_record_command(CommandLine& app);

/// `cinemesh report FILE.mcap`: a flight's report from its recording.
Runner add_report_command(CommandLine& app);

/// `cinemesh replay FILE.mcap`: a recording played back onto a DDS domain.
Runner add_replay_command(CommandLine& app);

/// `cinemesh run`: the distributed flight (one process per role over DDS); exit 3 when something collided.
Runner add_run_command(CommandLine& app);

/// `cinemesh mission ACTION [DRONE]`: the operator's mission commands and status over DDS.
Runner add_mission_command(CommandLine& app);

/// `cinemesh keys init DIR` and `cinemesh keys export DIR --for IDENTITY OUT`: the DDS
/// Security credentials of a secure team, and one node's bundle of them.
Runner add_keys_command(CommandLine& app);

/// Writes the credentials of a team of up to @p drones into @p dir (what `keys init` does);
/// throws std::runtime_error with openssl's message when it fails.
void make_keys(const std::filesystem::path& dir, int drones, int valid_days);

/// Writes into @p out the bundle one node needs of the team's keys in @p dir: the CA
/// certificate, the signed governance and permissions, and @p identity's certificate
/// and private key (in @p out / @p identity), nothing else. @p out must be missing or
/// empty unless @p force. Throws std::runtime_error naming what is missing or in the way.
void export_keys(const std::filesystem::path& dir, const std::string& identity, const std::filesystem::path& out, bool force);

}  // namespace cinemesh::cli
