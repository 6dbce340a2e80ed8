// `cinemesh bench hil`: how fast the HIL bench flies the whole stack in lock-step,
// geometry only, with the cameras rendered at 15 frames per simulated second, and
// with every camera's video written too; plus the renderer's time per frame
// (`cinemesh bench detection` times the person tracker).

#include "commands.hpp"
#include "cinemesh/common/statistics.hpp"

#include "cinemesh/hil/in_process_flight.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <unistd.h>

#include <iostream>

namespace cinemesh::cli {

int run_hil_bench(bool json, bool quick) {
  const Scenario scenario = load_scenario(resolve_scenario("suburban"));
  const double duration = quick ? 4.0 : scenario.duration;
  const std::filesystem::path video_dir =
      std::filesystem::temp_directory_path() / ("cinemesh_bench_hil_" + std::to_string(::getpid()));
  struct Mode {
    const char* name;
    bool render;
    bool video;
  };
  nlohmann::json runs = nlohmann::json::array();
  if (!json) {
    std::cout << fmt::format("HIL bench: suburban, 3 drones, {:.0f} s of script, lock-step, one thread\n", duration);
    std::cout << fmt::format("{:>22} | {:>9} | {:>7} | {:>7} | {:>7}\n", "mode", "sim speed", "sim s", "wall s", "frames");
  }
  for (const Mode mode : {Mode{"geometry only", false, false}, Mode{"render 15 fps", true, false},
                          Mode{"render 15 fps + video", true, true}}) {
    hil::FlightOptions options;
    options.drones = 3;
    options.duration = duration;
    options.bench.render = mode.render;
    if (mode.video) options.bench.video_dir = video_dir;
    const auto start = Clock::now();
    const hil::FlightReport report = hil::fly_in_process(scenario, options, mode.video ? video_dir : std::filesystem::path());
    const double wall = milliseconds_since(start) / 1000.0;
    const double speed = report.metrics.duration_s / wall;
    runs.push_back({{"mode", mode.name},
                    {"sim_speed", speed},
                    {"sim_s", report.metrics.duration_s},
                    {"wall_s", wall},
                    {"frames", report.metrics.frames},
                    {"collisions", report.metrics.collisions.size()}});
    if (!json) {
      std::cout << fmt::format("{:>22} | {:>8.1f}x | {:>7.1f} | {:>7.2f} | {:>7}\n", mode.name, speed,
                               report.metrics.duration_s, wall, report.metrics.frames)
                << std::flush;
    }
  }
  std::filesystem::remove_all(video_dir);

  // The renderer alone: one camera's frame of the street from the drones' typical viewpoints.
  const hil::CameraRenderer renderer(CameraModel{}, scenario.obstacles);
  hil::DynamicScene scene;
  scene.actor.feet = Vec3(scenario.actor.start.x(), scenario.actor.start.y(), 0.0);
  scene.drones = {Vec3(0, 6, 3), Vec3(6, 0, 3)};
  cv::Mat image;
  std::vector<double> frame_ms;
  const int frames = quick ? 50 : 500;
  for (int k = 0; k < frames; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / frames;
    const Vec3 position = scene.actor.feet + Vec3(6.0 * std::cos(angle), 6.0 * std::sin(angle), 3.0);
    const auto start = Clock::now();
    renderer.render(CameraPose{position, angle + std::numbers::pi, deg_to_rad(-20.0), 0.0}, scene, image);
    frame_ms.push_back(milliseconds_since(start));
  }
  const auto summary = [&](const std::vector<double>& ms) {
    return nlohmann::json{{"median", percentile(ms, 0.5)}, {"p99", percentile(ms, 0.99)}, {"frames", frames}};
  };
  if (json) {
    std::cout << nlohmann::json{{"scenario", "suburban"}, {"drones", 3},          {"duration_s", duration},
                                {"runs", runs},           {"render_ms", summary(frame_ms)}}
                     .dump(2)
              << std::endl;
  } else {
    std::cout << fmt::format("renderer: {:.3f} ms per {}x{} frame (median, p99 {:.3f}) over {} frames\n", percentile(frame_ms, 0.5),
                             renderer.model().width, renderer.model().height, percentile(frame_ms, 0.99), frames);
  }
  return 0;
}

}  // namespace cinemesh::cli
