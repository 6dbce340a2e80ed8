#pragma once
/// @file
/// The whole stack in one process on the bench's clock, deterministic (lock-step by
/// construction): the master's greedy planner at 5 Hz, one FlightController per
/// drone at 50 Hz (local replans at 5 Hz) on telemetry at the Bebop's rates, the
/// bench's flight models, cameras and judge. Take-off, climb to the start
/// positions, the shoot, landing. The distributed flight runs the same parts as
/// separate processes over DDS and ARSDK3.

#include "cinemesh/hil/actor_perception.hpp"
#include "cinemesh/hil/bench.hpp"
#include "cinemesh/onboard/failsafe.hpp"
#include "cinemesh/onboard/flight_controller.hpp"

#include <functional>

namespace cinemesh::hil {

struct FlightOptions {
  int drones = 0;               ///< 0: the scenario's count.
  double duration = 0.0;        ///< Seconds of the actor's script to film; 0: the whole script.
  double plan_period = 0.2;     ///< The master's replanning period [s].
  double control_period = 0.02; ///< The onboard tick [s] (50 Hz).
  bool realtime = false;        ///< Pace simulated time to the wall clock (demos); default lock-step, as fast as it goes.
  /// Plan on the actor as the cameras see her (detection, fusion, forecast: ActorPerception)
  /// instead of her script, and cut the film on what the cameras see (the director); needs
  /// rendering. Without it there is no film.
  bool perception = false;
  BenchConfig bench;
  FlightControllerConfig onboard;
  /// Called about once per simulated second with the bench (progress display).
  std::function<void(const Bench&)> progress;
};

/// What the flight did besides the bench's metrics.
struct FlightReport {
  BenchMetrics metrics;
  std::uint64_t plans = 0;
  double plan_median_ms = 0.0;
  std::uint64_t local_replans = 0;
  double local_replan_median_ms = 0.0;
  bool all_landed = false;
  GuardCounts guard;  ///< What the command guard changed, by kind.
  std::optional<PerceptionFigures> perception;  ///< With FlightOptions::perception.
};

/// Flies @p scenario; writes the bench's outputs (metrics.json, topdown.png, videos
/// when options.bench.video_dir is set) into @p out_dir unless it is empty.
FlightReport fly_in_process(const Scenario& scenario, const FlightOptions& options, const std::filesystem::path& out_dir);

}  // namespace cinemesh::hil
