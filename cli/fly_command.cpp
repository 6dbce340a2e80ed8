// `cinemesh fly`: the whole stack in one process on the HIL bench (lock-step).

#include "commands.hpp"
#include "output_folder.hpp"

#include "cinemesh/common/scenario.hpp"
#include "cinemesh/hil/in_process_flight.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>

namespace cinemesh::cli {
namespace {

struct FlyOptions {
  std::string scenario = "suburban";
  int drones = 0;
  double duration = 0.0;
  std::string out = "out/fly";
  bool force = false;  // write into a folder that holds files already
  bool no_video = false;
  bool no_render = false;
  bool json = false;
  bool realtime = false;
  bool perception = false;
};

/// metrics.json's perception figures.
nlohmann::json perception_json(const hil::PerceptionFigures& p) {
  return {{"actor_position_rms_m", p.actor_position_rms_m},
          {"forecast_2s_error_m", p.forecast_2s_error_m},
          {"forecast_2s_rms_m", p.forecast_2s_rms_m},
          {"actor_identity_switches", p.identity_switches},
          {"perception_fixes",
           {{"triangulated", p.fusion.triangulated},
            {"from_ground", p.fusion.from_ground},
            {"from_size", p.fusion.from_size},
            {"outliers", p.fusion.outliers},
            {"unseen", p.fusion.unseen}}}};
}

int run_fly(const FlyOptions& o) {
  const Scenario scenario = load_scenario(resolve_scenario(o.scenario));
  hil::FlightOptions options;
  options.drones = o.drones;
  options.duration = o.duration;
  options.bench.render = !o.no_render;
  options.realtime = o.realtime;
  options.perception = o.perception;
  const std::filesystem::path out(o.out);
  prepare_output_folder(out, o.force);
  if (!o.no_video && !o.no_render) options.bench.video_dir = out;
  const double total = options.duration > 0.0 ? std::min(options.duration, scenario.duration) : scenario.duration;
  options.progress = [&](const hil::Bench& bench) {
    if (o.json) return;
    const hil::BenchMetrics m = bench.metrics();
    std::cerr << fmt::format("\r  t {:5.1f} s  shoot {:5.1f}/{:.1f} s  in frame {:5.1f}%  collisions {}  {:4.1f}x real time ",
                             bench.time(), bench.script_time(), total, m.actor_in_frame_pct, m.collisions.size(),
                             m.sim_speed)
              << std::flush;
  };
  if (!o.json) {
    std::cerr << fmt::format("fly: {} with {} drones, {:.0f} s of script, {} in one process -> {}/\n", scenario.name,
                             o.drones > 0 ? o.drones : scenario.drones.count, total, o.realtime ? "real time" : "lock-step",
                             out.string());
  }
  const hil::FlightReport report = hil::fly_in_process(scenario, options, out);
  const hil::BenchMetrics& m = report.metrics;
  if (report.perception) {  // the bench wrote metrics.json: add what perception did
    nlohmann::json written;
    if (std::ifstream in(out / "metrics.json"); in) written = nlohmann::json::parse(in, nullptr, false);
    if (written.is_object()) {
      written.update(perception_json(*report.perception));
      std::ofstream(out / "metrics.json") << written.dump(2) << "\n";
    }
  }
  if (o.json) {
    nlohmann::json j = hil::to_json(m);
    if (report.perception) j.update(perception_json(*report.perception));
    j["plans"] = report.plans;
    j["plan_median_ms"] = report.plan_median_ms;
    j["local_replans"] = report.local_replans;
    j["local_replan_median_ms"] = report.local_replan_median_ms;
    j["command_guard"] = report.guard;
    j["all_landed"] = report.all_landed;
    std::cout << j.dump(2) << std::endl;
  } else {
    std::cerr << "\n";
    std::cout << fmt::format(
        "shoot {:.1f} s in {:.1f} s simulated ({:.1f}x real time), all landed: {}\n"
        "actor in frame {:.1f}%, occluded {:.1f}%, another drone in frame {:.1f}%\n"
        "collisions {}, closest drone pair {:.2f} m, closest obstacle {}\n"
        "camera separation {:.1f} deg, tracking RMS {:.2f} m\n"
        "{} plans (median {:.3f} ms), {} local replans (median {:.3f} ms)\n"
        "wrote {}/metrics.json, topdown.png{}\n",
        m.filmed_s, m.duration_s, m.sim_speed, report.all_landed ? "yes" : "no", m.actor_in_frame_pct,
        m.actor_occluded_pct, m.inter_drone_visibility_pct, m.collisions.size(), m.min_drone_drone_m,
        m.min_drone_obstacle_m < 1e8 ? fmt::format("{:.2f} m", m.min_drone_obstacle_m) : std::string("none"),
        m.mean_camera_separation_deg, m.tracking_rms_m, report.plans, report.plan_median_ms,
        report.local_replans, report.local_replan_median_ms, out.string(),
        options.bench.video_dir.empty() ? "" : ", camera-N.mp4");
    if (report.perception) {
      std::cout << fmt::format("perception: actor position RMS {:.2f} m (2+ cameras), 2 s forecast error {:.2f} m "
                               "(RMS {:.2f} m); fixes {}\n",
                               report.perception->actor_position_rms_m, report.perception->forecast_2s_error_m,
                               report.perception->forecast_2s_rms_m, describe(report.perception->fusion));
    }
    for (const hil::Collision& c : m.collisions) {
      std::cout << fmt::format("  collision at {:.2f} s: drone {} with {}\n", c.time, c.drone, c.with);
    }
  }
  return m.collisions.empty() && report.all_landed ? 0 : 3;
}

}  // namespace

Runner add_fly_command(CommandLine& app) {
  auto options = std::make_shared<FlyOptions>();
  CommandLine* cmd = app.add_subcommand("fly", "Fly a shoot with the whole stack in one process on the HIL bench (lock-step)");
  cmd->add_option("--scenario", options->scenario, "Scenario file, or the name of a shipped one")->capture_default_str();
  cmd->add_option("--drones", options->drones, "Number of drones (default: the scenario's)")->check(Check::range(1, 16));
  cmd->add_option("--duration", options->duration, "Seconds of the script to film (default: all of it)")
      ->check(Check::positive_number());
  cmd->add_option("--out", options->out,
                  "Output folder: metrics.json, topdown.png, camera-N.mp4 (refused when it holds files already, but with --force)")
      ->capture_default_str();
  cmd->add_flag("--force", options->force, "Write into an --out folder that holds files already (same names are replaced)");
  cmd->add_flag("--no-video", options->no_video, "Do not write the camera videos");
  cmd->add_flag("--no-render", options->no_render, "Judge from geometry only: no camera images at all");
  cmd->add_flag("--json", options->json, "Print metrics.json (and the planner figures) on stdout");
  cmd->add_flag("--realtime", options->realtime, "Pace the flight to the wall clock (default: lock-step, as fast as it goes)");
  cmd->add_flag("--perception", options->perception,
                "Plan on the actor as the cameras see her (detection, triangulation, Kalman forecast) instead of her script")
      ->excludes("--no-render");
  cmd->set_example("cinemesh fly --scenario forest --drones 3 --duration 10 --out out/fly");
  return [options]() { return run_fly(*options); };
}

}  // namespace cinemesh::cli
