#include "cinemesh/hil/in_process_flight.hpp"

#include "cinemesh/master/mission_controller.hpp"

#include "cinemesh/common/signed_distance_field.hpp"
#include "cinemesh/master/greedy_planner.hpp"
#include "cinemesh/onboard/failsafe.hpp"
#include "cinemesh/onboard/shot_view.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <thread>

namespace cinemesh::hil {
namespace {

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
  return values[values.size() / 2];
}

}  // namespace

FlightReport fly_in_process(const Scenario& scenario, const FlightOptions& options, const std::filesystem::path& out_dir) {
  using arsdk::FlyingState;
  const int n = options.drones > 0 ? options.drones : scenario.drones.count;
  const double shoot_duration = options.duration > 0.0 ? std::min(options.duration, scenario.duration) : scenario.duration;
  const PlannerConfig& planner_config = scenario.planner;

  // The master's world and planner; each drone's own distance field (the same map).
  const PlanningWorld world = PlanningWorld::from_scenario(scenario);
  GreedyPlanner planner(planner_config, world);
  const SignedDistanceField field(world.occupancy());

  const std::vector<Vec3> starts = drone_start_positions(scenario, n);
  const Vec3 actor_start(scenario.actor.start.x(), scenario.actor.start.y(), scenario.actor.height / 2.0);
  std::vector<std::unique_ptr<Airframe>> airframes;
  std::vector<LocalAirframe*> drones;
  for (const Vec3& start : starts) {
    const Vec3 to_actor = actor_start - start;
    auto airframe = std::make_unique<LocalAirframe>(bebop_model_for(scenario.drones.dynamics), start,
                                                    std::atan2(to_actor.y(), to_actor.x()));
    drones.push_back(airframe.get());
    airframes.push_back(std::move(airframe));
  }
  Bench bench(scenario, std::move(airframes), options.bench);
  std::vector<std::unique_ptr<FlightController>> controllers;
  std::vector<StateEstimator> estimators(static_cast<std::size_t>(n));
  // Every command passes the same guard, and every shot the same geofence, as on the drones (cinemesh-onboard).
  const CommandLimits envelope = command_limits_for(scenario.world);
  FlightControllerConfig onboard = flight_config_for(scenario.drones.dynamics, options.onboard);
  onboard.geofence = flight_box(envelope);
  controllers.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) controllers.push_back(std::make_unique<FlightController>(onboard, field));

  FlightReport report;
  std::vector<double> plan_ms, replan_ms;
  const int physics_per_tick = std::max(1, static_cast<int>(std::lround(options.control_period / options.bench.physics_dt)));
  const int ticks_per_plan = std::max(1, static_cast<int>(std::lround(options.plan_period / options.control_period)));
  if (options.perception && !options.bench.render) throw std::invalid_argument("perception needs the cameras rendered");
  const Vec3 call_sheet = bench.actor().position;  // where the actor stands before the shoot
  std::optional<ActorPerception> perception;
  if (options.perception) perception.emplace(options.bench.camera, scenario.actor.height, call_sheet);
  std::uint64_t frames_seen = 0;
  std::optional<Director> director;  // with perception, during the shoot
  // The actor's forecast for the local planners: from her script, or from perception.
  const auto forecast_trajectory = [&](double script_t) {
    std::vector<Vec3> points;
    const LocalPlannerConfig& local = options.onboard.local;
    if (perception) {
      for (const ActorState& a : perception->forecast(bench.time(), local.dt, local.free_waypoints + 1, call_sheet)) {
        points.push_back(a.position);
      }
    } else {
      for (int k = 0; k <= local.free_waypoints; ++k) points.push_back(bench.script().state_at(script_t + k * local.dt).position);
    }
    return Trajectory(bench.time(), local.dt, std::move(points));
  };
  // The mission, automatic as on the bench's distributed runs: take off at go; climb to the
  // start positions; film; return to the start positions (they were clear for the take-off); land.
  MissionConfig mission_config;
  mission_config.starts = starts;
  mission_config.shoot_duration = shoot_duration;
  mission_config.automatic = true;
  MissionController mission(mission_config, "in-process");
  // The drones as their Bebops report them (here: the airframes themselves); the actor on the call sheet.
  const auto mission_inputs = [&] {
    MissionInputs in;
    in.time = bench.time();
    in.actor_seen = true;
    for (LocalAirframe* drone : drones) {
      const BebopState s = drone->state();
      in.drones.push_back({true, s.position, static_cast<int>(s.flying_state), static_cast<int>(std::ceil(s.battery)), true});
    }
    return in;
  };
  const auto hold_starts = [&] {
    for (int i = 0; i < n; ++i) {
      controllers[i]->set_shot(Trajectory(bench.time(), 1.0, {starts[i]}));
      controllers[i]->set_actor_forecast(Trajectory(bench.time(), 1.0, {bench.actor().position}));
      controllers[i]->set_others({});
    }
  };
  // Every other drone's current trajectory, for drone i to keep clear of.
  const auto trajectories_but = [&](int i) {
    std::vector<Trajectory> others;
    for (int j = 0; j < n; ++j) {
      if (j != i && !controllers[j]->trajectory().empty()) others.push_back(controllers[j]->trajectory());
    }
    return others;
  };
  // Return to launch over the obstacles; the local planners keep flying, clear of each other.
  const auto return_to_starts = [&] {
    for (int i = 0; i < n; ++i) {
      const double height = return_height(scenario.obstacles, i, scenario.world.bounds.max.z() - 0.5);
      controllers[i]->set_shot(
          Trajectory(bench.time(), 0.5, return_to_launch_path(drones[i]->state().position, starts[i], height, field)));
      controllers[i]->set_actor_forecast(Trajectory(bench.time(), 1.0, {bench.actor().position}));
    }
  };
  GuardCounts& guard_counts = report.guard;
  hold_starts();
  double next_progress = 1.0;
  std::uint64_t tick = 0;
  const auto wall_start = std::chrono::steady_clock::now();
  for (;;) {
    if (mission.update(mission_inputs())) {
      const MissionPhase now = mission.phase();
      if (now == MissionPhase::TakeOff) {
        for (LocalAirframe* drone : drones) drone->model().take_off();
      }
      if (now == MissionPhase::Shoot) bench.start_shoot();
      if (now == MissionPhase::Return || now == MissionPhase::Land) {
        if (director) {
          director->finish(bench.time());
          if (const std::optional<CutEvent> cut = director->take_cut()) bench.direct(*cut);
          director.reset();
        }
        bench.stop_shoot();
      }
      for (auto& controller : controllers) controller->set_filming(now == MissionPhase::Shoot);
      if (now == MissionPhase::Return) return_to_starts();
      if (now == MissionPhase::Land) {
        for (LocalAirframe* drone : drones) drone->model().land();
      }
    }
    if (mission.phase() == MissionPhase::Done) break;
    const double t = bench.time();
    const MissionPhase phase = mission.phase();
    const bool landing = phase == MissionPhase::Land;

    // Perception on each new set of camera frames (the cameras film at 15 fps).
    if (perception && bench.frames_rendered() != frames_seen) {
      frames_seen = bench.frames_rendered();
      std::vector<cv::Mat> frames;
      std::vector<CameraPose> poses;
      for (int i = 0; i < n; ++i) {
        frames.push_back(bench.frame(i));
        poses.push_back(bench.camera_pose(i));
      }
      perception->observe(t, frames, poses);
      if (bench.shooting()) perception->judge(t, bench.actor().position, bench.bystanders());
      // The master's director on every drone's view of its new frame (as the distributed flight's).
      if (bench.shooting()) {
        if (!director) director.emplace(scenario.director);
        std::vector<CameraView> views;
        const Trajectory her = forecast_trajectory(bench.script_time());
        for (int i = 0; i < n; ++i) {
          const auto k = static_cast<std::size_t>(i);
          ShotViewInputs shot{i, t, options.bench.camera, poses[k], k < perception->seen().size() ? perception->seen()[k] : std::nullopt,
                              controllers[k]->trajectory(), trajectories_but(i), her, std::nullopt, scenario.actor.height};
          views.push_back(shot_view(shot));
        }
        director->update(t, views);
        if (const std::optional<CutEvent> cut = director->take_cut()) bench.direct(*cut);
      }
    }
    // The master at 5 Hz, on the actor's script or on what the cameras see.
    if (phase == MissionPhase::Shoot && tick % static_cast<std::uint64_t>(ticks_per_plan) == 0) {
      PlanningInput input;
      input.actor = perception ? perception->forecast(t, planner_config.lattice.step_dt, planner_config.lattice.steps + 1, call_sheet)
                               : actor_forecast(bench.script(), bench.script_time(), planner_config.lattice.steps,
                                                planner_config.lattice.step_dt);
      for (int i = 0; i < n; ++i) input.drones.push_back(drones[static_cast<std::size_t>(i)]->state().position);
      const auto started = std::chrono::steady_clock::now();
      const Plan plan = planner.plan(input);
      plan_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count());
      const Trajectory forecast = forecast_trajectory(bench.script_time());
      for (const DronePlan& drone_plan : plan.drones) {
        FlightController& controller = *controllers[static_cast<std::size_t>(drone_plan.id)];
        controller.set_shot(Trajectory(t, planner_config.lattice.step_dt, drone_plan.positions));
        controller.set_actor_forecast(forecast);
        controller.set_others(trajectories_but(drone_plan.id));
      }
    }
    // Outside the shoot the drones still keep clear of each other's trajectories.
    if (phase == MissionPhase::Return && tick % static_cast<std::uint64_t>(ticks_per_plan) == 0) {
      for (int i = 0; i < n; ++i) controllers[i]->set_others(trajectories_but(i));
    }
    // Each drone's onboard tick.
    for (int i = 0; i < n; ++i) {
      const std::optional<DroneEstimate> estimate = estimators[i].update(drones[i]->telemetry(), t);
      const BebopState s = drones[i]->state();
      const bool flying = arsdk::piloted(s.flying_state);
      if (!estimate || !flying || landing) {
        bench.set_reference(i, std::nullopt);
        continue;
      }
      const FlightCommand command = controllers[i]->tick(t, *estimate, options.control_period);
      if (command.replanned) replan_ms.push_back(controllers[i]->statistics().last_replan_ms);
      const PilotingCommand piloting = guard_command(command.piloting, *estimate, envelope, guard_counts);
      drones[i]->model().set_pcmd(arsdk::Pcmd{1, piloting.roll, piloting.pitch, piloting.yaw, piloting.gaz, 0});
      drones[i]->model().set_camera(command.gimbal_tilt_deg, 0.0);
      bench.set_reference(i, controllers[i]->trajectory().position(t));
    }
    for (int k = 0; k < physics_per_tick; ++k) bench.step();
    ++tick;
    if (options.realtime) std::this_thread::sleep_until(wall_start + std::chrono::duration<double>(bench.time()));
    if (options.progress && bench.time() >= next_progress) {
      options.progress(bench);
      next_progress += 1.0;
    }
  }
  report.all_landed = mission.all_landed();
  report.metrics = bench.metrics();
  if (perception) report.perception = perception->figures();
  report.plans = plan_ms.size();
  report.plan_median_ms = median(plan_ms);
  for (const auto& controller : controllers) report.local_replans += controller->statistics().replans;
  report.local_replan_median_ms = median(replan_ms);
  if (!out_dir.empty()) bench.write_outputs(out_dir);
  return report;
}

}  // namespace cinemesh::hil
