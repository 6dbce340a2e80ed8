// `cinemesh bench local-planner`: the onboard trajectory optimizer on the forest and
// narrow-gap scenarios, covariant against plain gradient descent to the same cost,
// and the tracker's step time.

#include "commands.hpp"
#include "cinemesh/common/statistics.hpp"

#include "cinemesh/master/greedy_planner.hpp"
#include "cinemesh/onboard/local_planner.hpp"
#include "cinemesh/onboard/tracker.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <iostream>

namespace cinemesh::cli {
namespace {

// The master's 2 s waypoints of one drone, resampled every dt along a straight line per leg.
std::vector<Vec3> resample(const std::vector<Vec3>& coarse, double coarse_dt, double dt, int count) {
  std::vector<Vec3> fine;
  for (int i = 0; i < count; ++i) {
    const double u = std::min(i * dt / coarse_dt, static_cast<double>(coarse.size() - 1));
    const auto k = std::min(static_cast<std::size_t>(u), coarse.size() - 2);
    fine.emplace_back(coarse[k] + (u - static_cast<double>(k)) * (coarse[k + 1] - coarse[k]));
  }
  return fine;
}

struct Run {
  std::vector<double> ms;
  std::vector<double> iterations;
};

nlohmann::json summary(const Run& run) {
  double sum = 0.0;
  for (double i : run.iterations) sum += i;
  return {{"median_ms", percentile(run.ms, 0.5)},
          {"p99_ms", percentile(run.ms, 0.99)},
          {"iterations", run.iterations.empty() ? 0.0 : sum / static_cast<double>(run.iterations.size())}};
}

}  // namespace

int run_local_planner_bench(bool json, bool quick) {
  nlohmann::json scenarios = nlohmann::json::array();
  if (!json) {
    std::cout << "local planner: 20 free waypoints every 0.5 s, 3 drones; shots from the greedy plan\n"
              << fmt::format("{:>12} | {:>24} {:>10} | {:>24} {:>10}\n", "scenario", "covariant ms (p99)",
                             "iterations", "plain ms (p99)", "iterations");
  }
  for (const std::string name : {"forest", "narrow-gap"}) {
    const Scenario scenario = load_scenario(resolve_scenario(name));
    const PlanningWorld world = PlanningWorld::from_scenario(scenario);
    const SignedDistanceField field(world.occupancy());
    GreedyPlanner master(scenario.planner, world);
    LocalPlannerConfig config;
    config.max_iterations = 5000;
    const LocalPlanner planner(config, field);
    const ActorScript script(scenario.actor, scenario.duration);
    const int count = config.free_waypoints + 1;
    Run covariant;
    Run plain;
    const double step = quick ? 4.0 : 1.0;
    for (double t = 0.0; t + 10.0 <= scenario.duration; t += step) {
      PlanningInput request;
      request.actor = actor_forecast(script, t, scenario.planner.lattice.steps, scenario.planner.lattice.step_dt);
      for (int i = 0; i < 3; ++i) {
        const double angle = 2.1 * i + 0.3;
        request.drones.emplace_back(request.actor[0].position + Vec3(4.0 * std::cos(angle), 4.0 * std::sin(angle), 2.0));
      }
      const Plan plan = master.plan(request);
      LocalPlanInput input;
      input.start = request.drones[0];
      input.shot = resample(plan.drones[0].positions, scenario.planner.lattice.step_dt, config.dt, count);
      for (int i = 1; i < 3; ++i) {
        input.others.push_back(resample(plan.drones[i].positions, scenario.planner.lattice.step_dt, config.dt, count));
      }
      for (int i = 0; i < count; ++i) input.actor.push_back(script.state_at(t + i * config.dt).position);
      auto start = Clock::now();
      const LocalPlan result = planner.plan(input);
      covariant.ms.push_back(milliseconds_since(start));
      covariant.iterations.push_back(result.iterations);
      start = Clock::now();
      const LocalPlan slow = planner.plan_plain(input, 0.002, 1.01 * result.costs.total());
      plain.ms.push_back(milliseconds_since(start));
      plain.iterations.push_back(slow.iterations);
    }
    const nlohmann::json c = summary(covariant);
    const nlohmann::json p = summary(plain);
    scenarios.push_back({{"name", name}, {"replans", covariant.ms.size()}, {"covariant", c}, {"plain", p}});
    if (!json) {
      std::cout << fmt::format("{:>12} | {:>24} {:>10.1f} | {:>24} {:>10.1f}\n", name,
                               fmt::format("{:.3f} ({:.3f})", c["median_ms"].get<double>(), c["p99_ms"].get<double>()),
                               c["iterations"].get<double>(),
                               fmt::format("{:.3f} ({:.3f})", p["median_ms"].get<double>(), p["p99_ms"].get<double>()),
                               p["iterations"].get<double>());
    }
  }

  // Tracker: time many steps of one tracker on a moving target.
  Tracker tracker;
  TrackerInput in;
  in.actor = Vec3(5, 0, 1);
  const int steps = quick ? 20000 : 1000000;
  std::int64_t checksum = 0;
  const auto start = Clock::now();
  for (int i = 0; i < steps; ++i) {
    in.target_position = Vec3(0.01 * (i % 1000), 0.5, 3.0);
    in.position = Vec3(0.01 * (i % 997), 0.0, 2.9);
    checksum += tracker.step(in, 0.02).pitch;
  }
  const double step_us = milliseconds_since(start) * 1000.0 / steps;
  if (json) {
    std::cout << nlohmann::json{{"scenarios", scenarios}, {"tracker_step_us", step_us}, {"checksum", checksum}}.dump(2)
              << "\n";
  } else {
    std::cout << fmt::format("tracker step: {:.3f} us ({} steps)\n", step_us, steps);
  }
  return 0;
}

}  // namespace cinemesh::cli
