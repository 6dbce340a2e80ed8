// `cinemesh bench`: the benchmarks. `bench planner` hands its arguments to
// cinemesh-bench-planner (the planner's benchmark lives beside the planner, DDS-free,
// so that the cross builds run it too); the others (desktop build) run here.

#include "commands.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>

namespace cinemesh::cli {
namespace {

struct BenchFlags {
  bool json = false;
  bool quick = false;
};

/// Replaces this process with cinemesh-bench-planner from this executable's folder. Its
/// argv[0] is "cinemesh bench planner", the name its --help then shows.
int exec_planner_bench(const std::vector<std::string>& arguments) {
  const std::filesystem::path program =
      std::filesystem::read_symlink("/proc/self/exe").parent_path() / "cinemesh-bench-planner";
  std::vector<std::string> argv{"cinemesh bench planner"};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  std::vector<char*> pointers;
  pointers.reserve(argv.size() + 1);
  for (std::string& a : argv) pointers.push_back(a.data());
  pointers.push_back(nullptr);
  execv(program.c_str(), pointers.data());
  throw std::runtime_error("cannot run " + program.string() + ": " + std::strerror(errno));
}

}  // namespace

Runner add_bench_command(CommandLine& app) {
  // The one bench every build has (set after the subcommands, which would inherit it).
  constexpr const char* kBenchExample = "cinemesh bench planner --quick --json";
  CommandLine* bench = app.add_subcommand("bench", "Measure the planner's, the onboard code's and the bench's speed and quality");
  bench->require_subcommand(1);
  CommandLine* planner = bench->add_subcommand(
      "planner",
      "Planner benchmark: the paper's Table I side by side with the reference, scaling, exact planner, greedy gap "
      "(runs cinemesh-bench-planner; `cinemesh bench planner --help` for its options)");
  planner->prefix_command();  // every argument goes to cinemesh-bench-planner, --help (and its example) too
  planner->remove_help_flag();
#ifdef CINEMESH_WITH_BENCH
  auto local = std::make_shared<BenchFlags>();
  CommandLine* local_planner = bench->add_subcommand(
      "local-planner", "Onboard optimizer on forest and narrow-gap (covariant vs plain descent) and the tracker step");
  local_planner->add_flag("--json", local->json, "Print the results as JSON on stdout");
  local_planner->add_flag("--quick", local->quick, "Fewer replans (a smoke run, not for figures)");
  local_planner->set_example("cinemesh bench local-planner --quick");
  auto hil = std::make_shared<BenchFlags>();
  CommandLine* hil_bench = bench->add_subcommand(
      "hil", "HIL bench speed: the whole stack flown in lock-step, with and without cameras and videos");
  hil_bench->add_flag("--json", hil->json, "Print the results as JSON on stdout");
  hil_bench->add_flag("--quick", hil->quick, "A 4 s shoot and fewer frames (a smoke run, not for figures)");
  hil_bench->set_example("cinemesh bench hil --quick --json");
  auto video = std::make_shared<BenchFlags>();
  CommandLine* video_bench = bench->add_subcommand(
      "video", "The Bebop 2's video path at 856 x 480: H.264 encode/decode per frame (JPEG beside it) and its latency "
               "over loopback");
  video_bench->add_flag("--json", video->json, "Print the results as JSON on stdout");
  video_bench->add_flag("--quick", video->quick, "3 s of stream instead of 30 (a smoke run, not for figures)");
  video_bench->set_example("cinemesh bench video --quick");
  auto detection = std::make_shared<DetectionBenchOptions>();
  CommandLine* detection_bench = bench->add_subcommand(
      "detection", "The person detector on labelled real footage (OpenCV's vtest.avi) against plain full-frame HOG, "
                   "and the actor tracked on the bench's 856 x 480 camera");
  detection_bench->add_flag("--json", detection->json, "Print the results as JSON on stdout");
  detection_bench->add_flag("--quick", detection->quick, "Labelled frames 10-19 of the clip (frames 200-380 of vtest.avi): a smoke run, not for figures");
  detection_bench->add_option("--detector", detection->detector, "hog, haar[:CASCADE.xml] or onnx:NETWORK.onnx[@SIZE]")
      ->capture_default_str();
  detection_bench->add_option("--labels", detection->labels, "The labels (default: the shipped vtest-people.json)");
  detection_bench->add_option("--video", detection->video, "The clip (default: the labels' source)");
  detection_bench->set_example("cinemesh bench detection --quick --detector hog --json");
  bench->set_example(kBenchExample);
  return [local, hil, video, detection, planner, hil_bench, video_bench, detection_bench]() {
    if (detection_bench->parsed()) return run_detection_bench(*detection);
    if (planner->parsed()) return exec_planner_bench(planner->remaining());
    if (hil_bench->parsed()) return run_hil_bench(hil->json, hil->quick);
    if (video_bench->parsed()) return run_video_bench(video->json, video->quick);
    return run_local_planner_bench(local->json, local->quick);
  };
#else
  bench->set_example(kBenchExample);
  return [planner]() { return exec_planner_bench(planner->remaining()); };
#endif
}

}  // namespace cinemesh::cli
