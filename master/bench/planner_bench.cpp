// cinemesh-bench-planner (also `cinemesh bench planner`): the planner benchmark. It reproduces the paper's Table I
// (both the paper-faithful reference and cinemesh, side by side in one run), then
// the scaling with team size and horizon, the exact planner's time and the greedy gap.
//
// Every Table I measurement runs in a child process of its own, so that its peak
// resident memory (VmHWM) belongs to that planner alone.

#include "cinemesh/common/command_line.hpp"
#include "cinemesh/common/scenario.hpp"
#include "cinemesh/common/statistics.hpp"

#include "cinemesh/common/seeded_random.hpp"
#include "cinemesh/master/exact_planner.hpp"
#include "cinemesh/master/greedy_planner.hpp"
#include "cinemesh/master/reference_planner.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>

namespace cinemesh {
namespace {

#ifdef CINEMESH_CROSSCOMPILED
constexpr bool kCrossCompiled = true;
#else
constexpr bool kCrossCompiled = false;
#endif

struct BenchOptions {
  bool json = false;
  bool quick = false;
  std::string scenario = "suburban";
  double reference_max_mb = 4096.0;
  int seeds = 200;
};

struct Timing {
  double median_ms = 0.0;
  double p90_ms = 0.0;
  double peak_mb = 0.0;
  double planner_mb = 0.0;  // the planner's own buffers or tables
  int runs = 0;
  std::string skipped;      // why it was not measured, if it was not
};

double peak_resident_mb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return 0.0;
}

/// Runs @p work in a child process and returns what it measured (plus its peak memory).
Timing in_child(const std::function<Timing()>& work) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("bench: pipe() failed");
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("bench: fork() failed");
  if (pid == 0) {
    close(fds[0]);
    nlohmann::json result;
    try {
      Timing t = work();
      t.peak_mb = peak_resident_mb();
      result = {{"median_ms", t.median_ms}, {"p90_ms", t.p90_ms},   {"peak_mb", t.peak_mb},
                {"planner_mb", t.planner_mb}, {"runs", t.runs},     {"skipped", t.skipped}};
    } catch (const std::exception& e) {
      result = {{"error", e.what()}};
    }
    const std::string text = result.dump();
    std::size_t written = 0;
    while (written < text.size()) {
      const ssize_t n = write(fds[1], text.data() + written, text.size() - written);
      if (n <= 0) break;
      written += static_cast<std::size_t>(n);
    }
    close(fds[1]);
    _exit(0);
  }
  close(fds[1]);
  std::string text;
  std::array<char, 4096> buffer{};
  ssize_t n = 0;
  while ((n = read(fds[0], buffer.data(), buffer.size())) > 0) text.append(buffer.data(), static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (text.empty()) {
    throw std::runtime_error(fmt::format("bench: measuring child died (status {})", status));
  }
  const nlohmann::json result = nlohmann::json::parse(text);
  if (result.contains("error")) throw std::runtime_error("bench: " + result["error"].get<std::string>());
  Timing t;
  t.median_ms = result["median_ms"];
  t.p90_ms = result["p90_ms"];
  t.peak_mb = result["peak_mb"];
  t.planner_mb = result["planner_mb"];
  t.runs = result["runs"];
  t.skipped = result["skipped"];
  return t;
}

/// Planning instants spread over the script, each with the drones placed around the actor.
std::vector<PlanningInput> bench_inputs(const Scenario& scenario, const LatticeConfig& lattice, int drones) {
  const ActorScript script(scenario.actor, scenario.duration);
  std::vector<PlanningInput> inputs;
  constexpr int kInstants = 20;
  for (int k = 0; k < kInstants; ++k) {
    PlanningInput input;
    input.actor = actor_forecast(script, scenario.duration * k / kInstants, lattice.steps, lattice.step_dt);
    const ActorState& now = input.actor.front();
    for (int i = 0; i < drones; ++i) {
      const double angle = 2.0 * std::numbers::pi * i / drones + 0.3;
      input.drones.emplace_back(now.position + rotate_yaw(Vec3(5.0 * std::cos(angle), 5.0 * std::sin(angle), 2.5),
                                                          now.heading));
    }
    inputs.push_back(std::move(input));
  }
  return inputs;
}

/// @p count planning instants at random times of the script, each with @p drones drones
/// at random places on the lattice's shell round her (seeded: the same in every run).
std::vector<PlanningInput> random_inputs(const Scenario& scenario, const LatticeConfig& lattice, int drones, int count) {
  const ActorScript script(scenario.actor, scenario.duration);
  std::vector<PlanningInput> inputs;
  for (int seed = 1; seed <= count; ++seed) {
    SeededRandom random(static_cast<std::uint64_t>(seed));
    PlanningInput input;
    input.actor = actor_forecast(script, random.uniform(0.0, scenario.duration), lattice.steps, lattice.step_dt);
    for (int i = 0; i < drones; ++i) {
      const double rho = random.uniform(lattice.rho_min, lattice.rho_max);
      const double theta = random.uniform(0.0, 2.0 * std::numbers::pi);
      const double phi = random.uniform(0.2, 1.3);
      input.drones.emplace_back(input.actor.front().position +
                                rho * Vec3(std::cos(theta) * std::sin(phi), std::sin(theta) * std::sin(phi), std::cos(phi)));
    }
    inputs.push_back(std::move(input));
  }
  return inputs;
}

/// Times repeated plans: at least `min_runs` and `min_seconds`, at most 500 runs.
template <typename Planner>
Timing time_plans(Planner& planner, const std::vector<PlanningInput>& inputs, double min_seconds, int min_runs) {
  std::vector<double> times;
  planner.plan(inputs.front());  // warm caches and lazy allocations
  const auto start = Clock::now();
  while (static_cast<int>(times.size()) < 500) {
    const PlanningInput& input = inputs[times.size() % inputs.size()];
    const auto t0 = Clock::now();
    const Plan plan = planner.plan(input);
    times.push_back(milliseconds_since(t0));
    if (plan.drones.empty()) throw std::runtime_error("planner returned no drones");
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    if (static_cast<int>(times.size()) >= min_runs && elapsed >= min_seconds) break;
  }
  Timing t;
  t.median_ms = percentile(times, 0.5);
  t.p90_ms = percentile(times, 0.9);
  t.runs = static_cast<int>(times.size());
  return t;
}

PlannerConfig with_lattice(const PlannerConfig& base, int n_theta, int n_phi, int n_rho, int steps) {
  PlannerConfig config = base;
  config.refine = false;
  config.shot_change_weight = 0.0;  // the paper's cost, whatever the scenario adds to it
  config.lattice.n_theta = n_theta;
  config.lattice.n_phi = n_phi;
  config.lattice.n_rho = n_rho;
  config.lattice.steps = steps;
  return config;
}

nlohmann::json timing_json(const Timing& t) {
  nlohmann::json j = {{"median_ms", t.median_ms}, {"p90_ms", t.p90_ms}, {"peak_mb", t.peak_mb},
                      {"planner_mb", t.planner_mb}, {"runs", t.runs}};
  if (!t.skipped.empty()) j = {{"skipped", t.skipped}};
  return j;
}

int run_bench(const BenchOptions& options) {
  const std::filesystem::path scenario_file = resolve_scenario(options.scenario);
  const Scenario scenario = load_scenario(scenario_file);
  const PlannerConfig base = scenario.planner;
  const double min_seconds = options.quick ? 0.05 : 1.0;
  std::ostream& log = std::cerr;
  std::ostream* table = options.json ? nullptr : &std::cout;
  auto print = [&](const std::string& text) {
    if (table) *table << text << std::flush;
  };

  struct Discretization {
    int n_theta, n_phi, n_rho;
  };
  std::vector<Discretization> lattices = {{3, 3, 8},    {16, 6, 6},   {24, 9, 9},   {32, 12, 12},
                                          {40, 15, 15}, {48, 18, 18}, {52, 21, 21}, {64, 24, 24}};
  if (options.quick) lattices.resize(3);
  constexpr int kDrones = 3;
  constexpr int kHorizon = 5;

  log << fmt::format("bench planner: world {} ({}), {} drones, horizon {}, one thread, {}\n", scenario.name,
                     scenario_file.string(), kDrones, kHorizon, options.quick ? "quick mode" : "full mode");
  print(fmt::format("built for {}{}\n", CINEMESH_TARGET_PROCESSOR,
                    kCrossCompiled ? " by a cross compiler: under qemu-user these times are emulated, not comparable "
                                     "to native figures"
                                   : ""));
  print(fmt::format("\nTable I: planning time for {} drones, {} steps (full re-plan: cost maps, DP, paths)\n", kDrones,
                    kHorizon));
  print(fmt::format("{:>12} {:>8} | {:>20} {:>9} | {:>20} {:>9} | {:>7} {:>7}\n", "lattice", "states",
                    "reference ms (p90)", "peak MB", "cinemesh ms (p90)", "peak MB", "speedup", "mem x"));

  nlohmann::json table_rows = nlohmann::json::array();
  for (const Discretization& d : lattices) {
    const PlannerConfig config = with_lattice(base, d.n_theta, d.n_phi, d.n_rho, kHorizon);
    const std::size_t cells = static_cast<std::size_t>(d.n_theta) * d.n_phi * d.n_rho;
    const std::size_t states = cells * kHorizon;
    log << fmt::format("  ({},{},{}): cinemesh ...\n", d.n_theta, d.n_phi, d.n_rho);
    const Timing fast = in_child([&] {
      const PlanningWorld world = PlanningWorld::from_scenario(scenario);
      GreedyPlanner planner(config, world);
      Timing t = time_plans(planner, bench_inputs(scenario, config.lattice, kDrones), min_seconds, 20);
      t.planner_mb = planner.memory_bytes() / 1.0e6;
      return t;
    });
    const double table_mb = ReferencePlanner::table_bytes(cells) / 1.0e6;
    Timing reference;
    if (table_mb > options.reference_max_mb) {
      reference.skipped = fmt::format("pair tables need {:.0f} MB, over --reference-max-mb {:.0f}", table_mb,
                                      options.reference_max_mb);
      log << fmt::format("  ({},{},{}): reference skipped: {}\n", d.n_theta, d.n_phi, d.n_rho, reference.skipped);
    } else {
      log << fmt::format("  ({},{},{}): reference (building {:.0f} MB of tables) ...\n", d.n_theta, d.n_phi, d.n_rho,
                         table_mb);
      reference = in_child([&] {
        const PlanningWorld world = PlanningWorld::from_scenario(scenario);
        ReferencePlanner planner(config, world);
        Timing t = time_plans(planner, bench_inputs(scenario, config.lattice, kDrones), min_seconds, 5);
        t.planner_mb = table_mb;
        return t;
      });
    }
    const bool compared = reference.skipped.empty();
    print(fmt::format("{:>12} {:>8} | {:>20} {:>9} | {:>20} {:>9.1f} | {:>7} {:>7}\n",
                      fmt::format("({},{},{})", d.n_theta, d.n_phi, d.n_rho), states,
                      compared ? fmt::format("{:.3f} ({:.3f})", reference.median_ms, reference.p90_ms) : "skipped",
                      compared ? fmt::format("{:.1f}", reference.peak_mb) : "-",
                      fmt::format("{:.3f} ({:.3f})", fast.median_ms, fast.p90_ms), fast.peak_mb,
                      compared ? fmt::format("{:.1f}x", reference.median_ms / fast.median_ms) : "-",
                      compared ? fmt::format("{:.1f}x", reference.peak_mb / fast.peak_mb) : "-"));
    table_rows.push_back({{"lattice", {d.n_theta, d.n_phi, d.n_rho}},
                          {"cells", cells},
                          {"states", states},
                          {"drones", kDrones},
                          {"horizon", kHorizon},
                          {"cinemesh", timing_json(fast)},
                          {"reference", timing_json(reference)}});
  }
  for (const auto& row : table_rows) {
    if (!row["reference"].contains("skipped")) continue;
    print(fmt::format("  reference at ({},{},{}) {}\n", row["lattice"][0].get<int>(), row["lattice"][1].get<int>(),
                      row["lattice"][2].get<int>(), row["reference"]["skipped"].get<std::string>()));
  }

  // The remaining sections share one world in this process.
  const auto load_start = Clock::now();
  const PlanningWorld world = PlanningWorld::from_scenario(scenario);
  const double world_ms = milliseconds_since(load_start);
  print(fmt::format("\nworld fields (occupancy, obstacle field, sight field) built once at load: {:.0f} ms, {:.1f} MB\n",
                    world_ms, world.memory_bytes() / 1.0e6));

  // Planning time on the paper's lattice as one of team size or horizon varies.
  const auto scaling = [&](const std::string& key, int last, int fixed_drones, int fixed_steps) {
    const bool by_drones = key == "drones";
    print(fmt::format("\nplanning time against {}, lattice (16,6,6), {}\n  {:>6}   median ms\n",
                      by_drones ? "team size" : "horizon",
                      by_drones ? fmt::format("{} steps", fixed_steps) : fmt::format("{} drones", fixed_drones),
                      by_drones ? "drones" : "steps"));
    nlohmann::json rows = nlohmann::json::array();
    for (int value = 1; value <= last; ++value) {
      const int drones = by_drones ? value : fixed_drones;
      const PlannerConfig config = with_lattice(base, 16, 6, 6, by_drones ? fixed_steps : value);
      GreedyPlanner planner(config, world);
      const Timing t = time_plans(planner, bench_inputs(scenario, config.lattice, drones), min_seconds / 2, 20);
      print(fmt::format("  {:>6}   {:>9.4f}\n", value, t.median_ms));
      rows.push_back({{key, value}, {"median_ms", t.median_ms}});
    }
    return rows;
  };
  const nlohmann::json drones_scaling = scaling("drones", options.quick ? 4 : 10, 0, kHorizon);
  const nlohmann::json horizon_scaling = scaling("horizon", options.quick ? 5 : 20, kDrones, 0);

  // What refinement costs the 5 Hz loop: greedy and greedy+refine on the same instants,
  // the team's drones at random places around her (where refinement has most to do).
  const PlannerConfig paper = with_lattice(base, 16, 6, 6, kHorizon);
  PlannerConfig refining = paper;
  refining.refine = true;
  GreedyPlanner plain_planner(paper, world), refining_planner(refining, world);
  const std::vector<PlanningInput> scattered = random_inputs(scenario, paper.lattice, kDrones, 40);
  const Timing plain_timing = time_plans(plain_planner, scattered, min_seconds, 40);
  const Timing refined_timing = time_plans(refining_planner, scattered, min_seconds, 40);
  std::vector<double> rounds, cost_ratio;
  for (const PlanningInput& input : scattered) {
    const Plan plain = plain_planner.plan(input), refined = refining_planner.plan(input);
    rounds.push_back(refined.refine_rounds);
    if (plain.costs.total() > 1e-9) cost_ratio.push_back(refined.costs.total() / plain.costs.total());
  }
  print(fmt::format("\nrefinement, {} drones, lattice (16,6,6), {} steps, {} random instants: greedy median {:.4f} ms "
                    "(p90 {:.4f}), greedy+refine median {:.4f} ms (p90 {:.4f}); {:.2f} improving rounds a plan, "
                    "refined cost {:.3f} of greedy's (mean)\n",
                    kDrones, kHorizon, scattered.size(), plain_timing.median_ms, plain_timing.p90_ms,
                    refined_timing.median_ms, refined_timing.p90_ms, mean(rounds), mean(cost_ratio)));
  // The shot-change term as the shipped scenarios set it, on top: every cell typed at
  // every step of every plan, and a drone's own cost map each.
  PlannerConfig changing = refining;
  changing.shot_change_weight = 0.2;  // set after with_lattice, which leaves the paper's cost
  changing.shot_change_time = 20.0;
  GreedyPlanner changing_planner(changing, world);
  const Timing changing_timing = time_plans(changing_planner, scattered, min_seconds, 40);
  print(fmt::format("  with the shot-change term (weight 0.2, 20 s): greedy+refine median {:.4f} ms (p90 {:.4f})\n",
                    changing_timing.median_ms, changing_timing.p90_ms));

  // Exact joint planner: 2 drones on the paper's lattice (quick mode: a coarser one).
  const Discretization exact_lattice = options.quick ? Discretization{8, 4, 4} : Discretization{16, 6, 6};
  PlannerConfig exact_config = with_lattice(base, exact_lattice.n_theta, exact_lattice.n_phi, exact_lattice.n_rho, kHorizon);
  exact_config.check_moves = false;  // the gap is on the paper's cost, which sees cells only
  ExactPlanner exact(exact_config, world, 2);
  const Timing exact_timing = time_plans(exact, bench_inputs(scenario, exact_config.lattice, 2), min_seconds, 3);
  print(fmt::format("\nexact joint planner, 2 drones, 5 steps, lattice ({},{},{}): median {:.3f} s over {} plans "
                    "({:.1f} MB of buffers)\n",
                    exact_lattice.n_theta, exact_lattice.n_phi, exact_lattice.n_rho, exact_timing.median_ms / 1000.0,
                    exact_timing.runs, exact.memory_bytes() / 1.0e6));

  // Greedy gap over random instants and random drone starts.
  const int seeds = options.quick ? std::min(options.seeds, 20) : options.seeds;
  log << fmt::format("  greedy gap over {} seeds ...\n", seeds);
  GreedyPlanner greedy(exact_config, world);
  PlannerConfig refined_config = exact_config;
  refined_config.refine = true;
  GreedyPlanner refined(refined_config, world);
  std::vector<double> ratios;
  std::vector<double> refined_ratios;
  int both_zero = 0;
  int greedy_only_positive = 0;
  for (const PlanningInput& input : random_inputs(scenario, exact_config.lattice, 2, seeds)) {
    const double optimal = exact.plan(input).costs.total();
    const double greedy_total = greedy.plan(input).costs.total();
    const double refined_total = refined.plan(input).costs.total();
    if (optimal < 1e-9) {
      if (greedy_total < 1e-9) ++both_zero;
      else ++greedy_only_positive;
      if (greedy_total < 1e-9) ratios.push_back(1.0);
      if (refined_total < 1e-9) refined_ratios.push_back(1.0);
      continue;
    }
    ratios.push_back(greedy_total / optimal);
    refined_ratios.push_back(refined_total / optimal);
  }
  auto worst = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); };
  print(fmt::format("\ngreedy gap (greedy cost / optimal cost), 2 drones, {} seeds: mean {:.4f}, worst {:.4f}; "
                    "with refinement: mean {:.4f}, worst {:.4f}\n",
                    seeds, mean(ratios), worst(ratios), mean(refined_ratios), worst(refined_ratios)));
  if (greedy_only_positive > 0) {
    print(fmt::format("  ({} seeds had an optimal cost of 0 that greedy missed; they are left out of the ratios)\n",
                      greedy_only_positive));
  }

  if (options.json) {
    const nlohmann::json document = {
        {"world", {{"scenario", scenario.name}, {"build_ms", world_ms}, {"fields_mb", world.memory_bytes() / 1.0e6}}},
        {"mode", options.quick ? "quick" : "full"},
        {"table", table_rows},
        {"drones_scaling", drones_scaling},
        {"horizon_scaling", horizon_scaling},
        {"refinement",
         {{"drones", kDrones},
          {"greedy", timing_json(plain_timing)},
          {"refined", timing_json(refined_timing)},
          {"refined_with_shot_change", timing_json(changing_timing)},
          {"rounds_mean", mean(rounds)},
          {"cost_ratio_mean", mean(cost_ratio)}}},
        {"exact",
         {{"drones", 2},
          {"horizon", kHorizon},
          {"lattice", {exact_lattice.n_theta, exact_lattice.n_phi, exact_lattice.n_rho}},
          {"time_s", exact_timing.median_ms / 1000.0},
          {"runs", exact_timing.runs}}},
        {"greedy_gap",
         {{"seeds", seeds},
          {"mean_ratio", mean(ratios)},
          {"worst_ratio", worst(ratios)},
          {"refined_mean_ratio", mean(refined_ratios)},
          {"refined_worst_ratio", worst(refined_ratios)},
          {"optimal_zero_seeds", both_zero + greedy_only_positive},
          {"greedy_missed_zero_seeds", greedy_only_positive}}}};
    std::cout << document.dump(2) << "\n";
  }
  return 0;
}

}  // namespace

}  // namespace cinemesh

// Outside the try/catch(std::exception) below only the command line's set-up can throw: on a
// programming error or out of memory, where std::terminate is right.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  cinemesh::BenchOptions options;
  // `cinemesh bench planner` runs this program under that name (its argv[0]): the help says so.
  const std::string via_cinemesh = "cinemesh bench planner";
  const std::string program = argc > 0 && argv[0] == via_cinemesh ? via_cinemesh : "cinemesh-bench-planner";
  cinemesh::CommandLine app{"cinemesh-bench-planner: the planner benchmark (the paper's Table I side by side with the reference, "
               "scaling, exact planner, greedy gap)",
               program};
  app.add_flag("--json", options.json, "Print the results as JSON on stdout (progress stays on stderr)");
  app.add_flag("--quick", options.quick, "Small lattices and few repetitions (a smoke run, not for figures)");
  app.add_option("--scenario", options.scenario, "World to plan in (default: suburban)");
  app.add_option("--reference-max-mb", options.reference_max_mb,
                 "Skip the reference where its pair tables would exceed this many MB")
      ->check(cinemesh::Check::positive_number());
  app.add_option("--seeds", options.seeds, "Random instants for the greedy gap (default 200)")->check(cinemesh::Check::range(1, 100000));
  app.add_version_flag("cinemesh-bench-planner");
  app.set_example(program + " --quick --scenario forest --json");
  if (const std::optional<int> stop = app.parse(argc, argv)) return *stop;
  try {
    return cinemesh::run_bench(options);
  } catch (const cinemesh::ScenarioError& e) {
    std::cerr << "cinemesh-bench-planner: invalid scenario: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cinemesh-bench-planner: " << e.what() << "\n";
    return 1;
  }
}
