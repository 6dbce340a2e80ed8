// `cinemesh plan`: plans at one instant, or re-plans along the whole script (previz).

#include "commands.hpp"
#include "cinemesh/common/statistics.hpp"

#include "cinemesh/common/topdown_canvas.hpp"
#include "cinemesh/master/exact_planner.hpp"
#include "cinemesh/master/greedy_planner.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <numeric>

namespace cinemesh::cli {
namespace {

struct PlanOptions {
  std::string scenario;
  int drones = 0;  // 0: the scenario's count
  double time = 0.0;
  bool exact = false;
  bool greedy = false;  // the paper's greedy pass alone
  bool json = false;
  std::string out;
  double replan_period = 0.2;
};

/// Greedy (optionally refined) or exact, behind one call.
class AnyPlanner {
 public:
  AnyPlanner(const PlannerConfig& config, const PlanningWorld& world, bool exact, int drones) {
    if (exact) {
      exact_ = std::make_unique<ExactPlanner>(config, world, drones);
    } else {
      greedy_ = std::make_unique<GreedyPlanner>(config, world);
    }
  }
  Plan plan(const PlanningInput& input) { return exact_ ? exact_->plan(input) : greedy_->plan(input); }

 private:
  std::unique_ptr<GreedyPlanner> greedy_;
  std::unique_ptr<ExactPlanner> exact_;
};

nlohmann::json costs_json(const CostBreakdown& c) {
  return {{"diversity", c.diversity}, {"collision", c.collision}, {"visibility", c.visibility},
          {"obstacle", c.obstacle},   {"occlusion", c.occlusion}, {"prior", c.prior},
          {"no_fly", c.no_fly},       {"orbit", c.orbit},         {"dolly", c.dolly},
          {"shot_change", c.shot_change}};
}

nlohmann::json drones_json(const SphericalLattice& lattice, const Plan& plan) {
  nlohmann::json drones = nlohmann::json::array();
  for (const DronePlan& d : plan.drones) {
    nlohmann::json cells = nlohmann::json::array();
    nlohmann::json positions = nlohmann::json::array();
    for (std::size_t step = 0; step < d.cells.size(); ++step) {
      const LatticeCell c = lattice.cell(d.cells[step]);
      cells.push_back({c.theta, c.phi, c.rho});
      positions.push_back({d.positions[step].x(), d.positions[step].y(), d.positions[step].z()});
    }
    drones.push_back({{"id", d.id}, {"cells", cells}, {"positions", positions}});
  }
  return drones;
}

std::string planner_name(const PlanOptions& o, const PlannerConfig& config) {
  return o.exact ? "exact" : (config.refine ? "greedy+refine" : "greedy");
}

int plan_once(const PlanOptions& options, const Scenario& scenario, const PlannerConfig& config,
              const PlanningWorld& world, int drones) {
  const ActorScript script(scenario.actor, scenario.duration);
  AnyPlanner planner(config, world, options.exact, drones);
  PlanningInput input;
  input.actor = actor_forecast(script, options.time, config.lattice.steps, config.lattice.step_dt);
  input.drones = drone_start_positions(scenario, drones);
  input.t = options.time;
  const auto start = Clock::now();
  const Plan plan = planner.plan(input);
  const double planning_ms = milliseconds_since(start);
  const SphericalLattice lattice(config.lattice);

  if (options.json) {
    nlohmann::json out = {{"scenario", scenario.name},
                          {"time", options.time},
                          {"planner", planner_name(options, config)},
                          {"lattice", {lattice.n_theta(), lattice.n_phi(), lattice.n_rho()}},
                          {"steps", lattice.steps()},
                          {"step_dt", config.lattice.step_dt},
                          {"drones", drones_json(lattice, plan)},
                          {"costs", costs_json(plan.costs)},
                          {"total", plan.costs.total()},
                          {"refine_rounds", plan.refine_rounds},
                          {"planning_ms", planning_ms}};
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << fmt::format("{}: {} drones, t = {:.1f} s, {} planner, lattice {}x{}x{} ({} cells), {} steps of {:.1f} s\n",
                           scenario.name, drones, options.time, planner_name(options, config), lattice.n_theta(),
                           lattice.n_phi(), lattice.n_rho(), lattice.size(), lattice.steps(), config.lattice.step_dt);
  const ActorState& actor = input.actor.front();
  std::cout << fmt::format("actor at ({:.2f}, {:.2f}, {:.2f}), heading {:.0f} deg\n", actor.position.x(),
                           actor.position.y(), actor.position.z(), rad_to_deg(actor.heading));
  for (const DronePlan& d : plan.drones) {
    std::cout << fmt::format("\ndrone {}\n  step  t [s]  cell (theta, phi, rho)   position [m]\n", d.id);
    for (std::size_t step = 0; step < d.cells.size(); ++step) {
      const LatticeCell c = lattice.cell(d.cells[step]);
      const Vec3& p = d.positions[step];
      std::cout << fmt::format("  {:>4}  {:>5.1f}  ({:>3}, {:>2}, {:>2})             ({:7.2f}, {:7.2f}, {:5.2f})\n", step,
                               options.time + step * config.lattice.step_dt, c.theta, c.phi, c.rho, p.x(), p.y(), p.z());
    }
  }
  const CostBreakdown& c = plan.costs;
  std::cout << fmt::format(
      "\ncosts: diversity {:.3f}  collision {:.3f}  visibility {:.3f}  obstacle {:.3f}  occlusion {:.3f}  "
      "prior {:.3f}  no-fly {:.0f}  orbit {:.3f}  dolly {:.3f}  shot change {:.3f}\ntotal {:.3f}\nplanning time {:.3f} ms\n",
      c.diversity, c.collision, c.visibility, c.obstacle, c.occlusion, c.prior, c.no_fly, c.orbit, c.dolly, c.shot_change,
      c.total(), planning_ms);
  return 0;
}

int previsualize(const PlanOptions& options, const Scenario& scenario, const PlannerConfig& config,
                 const PlanningWorld& world, int drones) {
  const std::filesystem::path out_dir(options.out);
  std::filesystem::create_directories(out_dir);
  const ActorScript script(scenario.actor, scenario.duration);
  AnyPlanner planner(config, world, options.exact, drones);
  const SphericalLattice lattice(config.lattice);
  std::vector<Vec3> positions = drone_start_positions(scenario, drones);
  std::vector<std::vector<Vec3>> flown(drones);
  std::vector<Vec3> actor_path;
  std::vector<std::vector<Vec3>> sampled_viewpoints(drones);
  std::vector<double> planning_ms;
  std::vector<double> totals;
  double closest_pair = std::numeric_limits<double>::infinity();          // as flown between plans
  double closest_planned = std::numeric_limits<double>::infinity();       // planned waypoints, same step
  int no_fly_plans = 0;
  nlohmann::json steps = nlohmann::json::array();

  const int plans = static_cast<int>(std::floor(scenario.duration / options.replan_period + 1e-9)) + 1;
  std::cerr << fmt::format("previz: {} ({} drones, {} planner), {:.1f} s of script, a plan every {:.1f} s: {} plans\n",
                           scenario.name, drones, planner_name(options, config), scenario.duration, options.replan_period,
                           plans);
  int reported_decile = 0;
  for (int index = 0; index < plans; ++index) {
    const double t = index * options.replan_period;
    PlanningInput input;
    input.actor = actor_forecast(script, t, config.lattice.steps, config.lattice.step_dt);
    input.drones = positions;
    input.t = t;
    const auto start = Clock::now();
    const Plan plan = planner.plan(input);
    planning_ms.push_back(milliseconds_since(start));
    totals.push_back(plan.costs.total());
    if (plan.costs.no_fly > 0.0) ++no_fly_plans;
    for (int step = 1; step <= config.lattice.steps; ++step) {
      for (int i = 0; i < drones; ++i) {
        for (int j = i + 1; j < drones; ++j) {
          closest_planned = std::min(
              closest_planned, (plan.drones[i].positions[step] - plan.drones[j].positions[step]).norm());
        }
      }
    }
    actor_path.push_back(input.actor.front().position);
    for (int i = 0; i < drones; ++i) {
      flown[i].push_back(positions[i]);
      for (int j = i + 1; j < drones; ++j) closest_pair = std::min(closest_pair, (positions[i] - positions[j]).norm());
      if (index % 25 == 0) {
        const auto& viewpoints = plan.drones[i].positions;
        sampled_viewpoints[i].insert(sampled_viewpoints[i].end(), viewpoints.begin() + 1, viewpoints.end());
      }
      // Fly the first leg at the planned pace until the next plan.
      positions[i] += (options.replan_period / config.lattice.step_dt) * (plan.drones[i].positions[1] - positions[i]);
    }
    steps.push_back({{"t", t},
                     {"actor", {input.actor.front().position.x(), input.actor.front().position.y(),
                                input.actor.front().position.z(), input.actor.front().heading}},
                     {"drones", drones_json(lattice, plan)},
                     {"costs", costs_json(plan.costs)},
                     {"total", plan.costs.total()},
                     {"planning_ms", planning_ms.back()}});
    const int decile = (index + 1) * 10 / plans;
    if (decile > reported_decile) {
      reported_decile = decile;
      std::cerr << fmt::format("previz: t = {:6.1f} / {:.1f} s  ({} plans, median {:.3f} ms)\n", t, scenario.duration,
                               index + 1, percentile(planning_ms, 0.5));
    }
  }

  const nlohmann::json summary = {{"plans", plans},
                                  {"median_ms", percentile(planning_ms, 0.5)},
                                  {"p90_ms", percentile(planning_ms, 0.9)},
                                  {"max_ms", percentile(planning_ms, 1.0)},
                                  {"mean_total", std::accumulate(totals.begin(), totals.end(), 0.0) / plans},
                                  {"plans_with_no_fly_cells", no_fly_plans},
                                  {"closest_drone_pair_m", drones > 1 ? closest_pair : 0.0},
                                  {"closest_planned_pair_m", drones > 1 ? closest_planned : 0.0}};
  const nlohmann::json document = {{"scenario", scenario.name},
                                   {"source", scenario.source},
                                   {"planner", planner_name(options, config)},
                                   {"drones", drones},
                                   {"lattice", {lattice.n_theta(), lattice.n_phi(), lattice.n_rho()}},
                                   {"steps_per_plan", lattice.steps()},
                                   {"step_dt", config.lattice.step_dt},
                                   {"replan_period", options.replan_period},
                                   {"summary", summary},
                                   {"plans", steps}};
  const std::filesystem::path json_file = out_dir / "plan.json";
  std::ofstream json_out(json_file);
  json_out << document.dump(1) << "\n";
  if (!json_out) throw std::runtime_error("cannot write " + json_file.string());

  TopDownCanvas canvas(scenario.world.bounds);
  canvas.draw_occupancy(world.occupancy());
  canvas.set_title(fmt::format("{}: {} drones, {} planner, {:.0f} s previz", scenario.name, drones,
                               planner_name(options, config), scenario.duration));
  const cv::Scalar actor_colour(30, 30, 30);
  canvas.draw_path(actor_path, actor_colour, 3);
  canvas.add_legend("actor path", actor_colour);
  for (int i = 0; i < drones; ++i) {
    const cv::Scalar colour = TopDownCanvas::palette(i);
    canvas.draw_path(flown[i], colour, 2);
    for (const Vec3& p : sampled_viewpoints[i]) canvas.draw_dot(p, colour, 3);
    canvas.draw_ring(flown[i].front(), colour, 7);
    canvas.add_legend(fmt::format("drone {} (ring: start, dots: planned viewpoints every 5 s)", i), colour);
  }
  canvas.save(out_dir / "plan.png");

  std::cout << fmt::format(
      "previz done: {} plans, planning median {:.3f} ms, p90 {:.3f} ms, max {:.3f} ms\n"
      "closest drone pair: {:.2f} m between planned waypoints, {:.2f} m as flown between plans; "
      "{} plans touched no-fly cells\nwrote {} and {}\n",
      plans, summary["median_ms"].get<double>(), summary["p90_ms"].get<double>(), summary["max_ms"].get<double>(),
      drones > 1 ? closest_planned : 0.0, drones > 1 ? closest_pair : 0.0, no_fly_plans, json_file.string(),
      (out_dir / "plan.png").string());
  return 0;
}

}  // namespace

Runner add_plan_command(CommandLine& app) {
  auto options = std::make_shared<PlanOptions>();
  CommandLine* cmd = app.add_subcommand("plan", "Plan every camera's viewpoints at one instant, or previsualize a shoot");
  cmd->add_option("--scenario", options->scenario, "Scenario file, or the name of a shipped one (suburban, ...)")
      ->required();
  cmd->add_option("--drones", options->drones, "Number of drones (default: the scenario's)")->check(Check::range(1, 16));
  cmd->add_option("--time", options->time, "Instant of the actor's script to plan at [s]")->check(Check::non_negative_number());
  auto* exact = cmd->add_flag("--exact", options->exact, "Jointly optimal plan (small teams only)");
  cmd->add_flag("--greedy", options->greedy, "The paper's greedy plan alone, not refined (default: the scenario's planner.refine, on)")
      ->excludes(exact);
  cmd->add_flag("--json", options->json, "Print the plan as JSON");
  cmd->add_option("--out", options->out,
                  "Re-plan every 0.2 s along the whole script and write plan.json and plan.png into this folder");
  cmd->set_example("cinemesh plan --scenario suburban --time 8 --json");
  return [options]() {
    const Scenario scenario = load_scenario(resolve_scenario(options->scenario));
    PlannerConfig config = scenario.planner;
    if (options->greedy || options->exact) config.refine = false;
    const int drones = options->drones > 0 ? options->drones : scenario.drones.count;
    if (options->time > scenario.duration) {
      throw std::runtime_error(fmt::format("--time {:.1f} is past the end of the scenario ({:.1f} s)", options->time,
                                           scenario.duration));
    }
    const auto start = Clock::now();
    const PlanningWorld world = PlanningWorld::from_scenario(scenario);
    if (!options->json) {
      std::cerr << fmt::format("world {} rasterized in {:.0f} ms ({:.1f} MB of fields)\n", scenario.name,
                               milliseconds_since(start), world.memory_bytes() / 1.0e6);
    }
    if (!options->out.empty()) return previsualize(*options, scenario, config, world, drones);
    return plan_once(*options, scenario, config, world, drones);
  };
}

}  // namespace cinemesh::cli
