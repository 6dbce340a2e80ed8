// cinemesh-onboard --drone N: one drone's companion-computer process. It flies its
// Bebop 2 over ARSDK3 (a real one, or the bench's emulator) and, on every tick: takes
// in the telemetry, the mission (its phase and this drone's order), the master's plan
// and forecast and the other drones' expected trajectories, looks for the actor in the
// camera's newest picture (H.264 over RTP, decoded), carries out the mission's take-off
// and landing on its own Bebop, runs the FlightController (local replans at 5 Hz, tracking at 50 Hz) or the
// phase's manoeuvre, sends the piloting command, publishes its actor observation,
// state and trajectory, and answers the tick.

#include "cinemesh/common/command_line.hpp"
#include "cinemesh/common/messages.hpp"
#include "cinemesh/common/node_options.hpp"
#include "cinemesh/common/planner_watch.hpp"
#include "cinemesh/common/occupancy_grid.hpp"
#include "cinemesh/common/scenario.hpp"
#include "cinemesh/common/tick_source.hpp"
#include "cinemesh/common/topics.hpp"
#include "cinemesh/onboard/bebop_autopilot.hpp"
#include "cinemesh/onboard/camera_feed.hpp"
#include "cinemesh/onboard/failsafe.hpp"
#include "cinemesh/onboard/flight_controller.hpp"
#include "cinemesh/onboard/person_tracker.hpp"
#include "cinemesh/onboard/shot_view.hpp"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <spdlog/spdlog.h>

#include <cmath>
#include <fstream>
#include <map>
#include <thread>

using namespace cinemesh;

namespace {

Trajectory trajectory_of(const msg::TimedPoints& t) { return Trajectory(t.stamp, t.dt, t.points); }

}  // namespace

// Outside the try/catch(std::exception) below only the command line's set-up can throw: on a
// programming error or out of memory, where std::terminate is right.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  CommandLine app{"cinemesh-onboard: one drone's local planner, tracker and Bebop link, over DDS"};
  NodeOptions node;
  node.add_to(app);
  node.add_clock_to(app);
  int drone = 0;
  std::string bebop = "192.168.42.1:44444";
  double connect_timeout = 10.0;
  std::string report;
  FailsafeConfig failsafe_config;
  std::string detector = "hog";
  app.add_option("--drone", drone, "This drone's index in the team")->required()->check(Check::range(0, 15));
  app.add_option("--bebop", bebop, "The Bebop's discovery endpoint IPv4[:PORT]")->capture_default_str();
  app.add_option("--connect-timeout", connect_timeout, "Keep trying to reach the Bebop this long [s]")
      ->check(Check::positive_number());
  app.add_option("--detector", detector, "The person detector: hog, haar[:CASCADE.xml] or onnx:NETWORK.onnx[@SIZE]")
      ->capture_default_str();
  app.add_option("--report", report,
                 "Write this drone's latency samples and rejected-sample counts here (JSON) when it ends");
  app.add_option("--plan-loss", failsafe_config.plan_loss_s,
                 "Failsafe: no new plan for this long while filming: fly the last shot, then hold [s]")
      ->check(Check::positive_number())
      ->capture_default_str();
  app.add_option("--land-after", failsafe_config.land_after_s, "Failsafe: no new plan for this long: land [s]")
      ->check(Check::positive_number())
      ->capture_default_str();
  app.add_option("--telemetry-loss", failsafe_config.telemetry_loss_s,
                 "Failsafe: no telemetry for this long: stop piloting (the Bebop brakes to a hover) [s]")
      ->check(Check::positive_number())
      ->capture_default_str();
  app.add_version_flag("cinemesh-onboard");
  app.set_example("cinemesh-onboard --scenario scenarios/soccer.yaml --drones 3 --drone 0 --bebop 192.168.42.1:44444 --domain 7");
  if (const std::optional<int> stop = app.parse(argc, argv)) return *stop;
  const std::string name = "onboard " + std::to_string(drone);
  try {
    node.apply();
    const Scenario scenario = load_scenario(node.scenario);
    const int n = node.drones > 0 ? node.drones : scenario.drones.count;
    if (drone >= n) throw std::runtime_error("--drone " + std::to_string(drone) + " is not in a team of " + std::to_string(n));
    const Vec3 launch = drone_start_positions(scenario, n)[static_cast<std::size_t>(drone)];
    const SignedDistanceField field(rasterize(scenario.obstacles, scenario.world.bounds, scenario.world.resolution));
    // The geofence and ceiling, enforced here whatever the planners send (also without them).
    const CommandLimits envelope = command_limits_for(scenario.world);
    FlightControllerConfig config = flight_config_for(scenario.drones.dynamics);
    config.geofence = flight_box(envelope);
    FlightController controller(config, field);
    StateEstimator estimator;
    // The camera's people, the actor among them: a detector that cannot run stops the node here.
    PersonTracker people(parse_detector_spec(detector));
    std::optional<Trajectory> actor_forecast;  // the newest applied, to search where she should be
    Failsafe failsafe(failsafe_config);
    GuardCounts guard_counts;
    double last_plan_t = 0.0, shot_end = 0.0, last_telemetry_t = 0.0;
    std::uint64_t altitude_updates = 0;

    BebopConfig bebop_config = bebop_config_for(bebop);
    bebop_config.origin = scenario.world.origin;  // the Bebop's GPS fixes, in the shoot's frame
    BebopAutopilot autopilot(bebop_config);
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(connect_timeout);
    for (;;) {
      try {
        autopilot.connect();
        break;
      } catch (const AutopilotError& e) {
        if (std::chrono::steady_clock::now() > give_up) throw;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    }
    spdlog::info("{}: connected to the Bebop at {}", name, bebop);
    // The camera stream, asked for (and acknowledged) before the first tick: acknowledged
    // commands go one at a time, and this one must not hold up the take-off.
    if (auto video = autopilot.enable_video(true); video.wait_for(std::chrono::duration<double>(connect_timeout)) !=
                                                        std::future_status::ready ||
                                                    video.get() != CommandOutcome::Acknowledged) {
      spdlog::warn("{}: the Bebop did not acknowledge VideoEnable: no camera frames", name);
    }

    dds::Topics topics(static_cast<dds_domainid_t>(node.domain), dds::credentials_in(node.keys, dds::drone_partition(drone)),
                       node.team);
    TickSource ticks(topics, node.sim_time);
    // Lock-step picks the exact samples the others wrote before the last tick's answer,
    // so the readers keep a short history (the others may already be writing this tick's).
    // (Durability as each topic's writer has it: a transient-local reader never matches a volatile writer.)
    // Plans and forecasts come from the strongest live planner only (exclusive ownership).
    dds::Qos history, plan_history_qos(topics.plan_qos), forecast_qos(topics.actor_qos);
    history.reliable().transient_local().keep_last(8).partition(dds::kEveryDronePartition);
    plan_history_qos.keep_last(8);
    forecast_qos.keep_last(8);
    const dds::Reader<cinemesh_msg_Plan> plans(topics.participant, topics.plan, plan_history_qos);
    const dds::Reader<cinemesh_msg_ActorForecast> forecasts(topics.participant, topics.actor, forecast_qos);
    const dds::Reader<cinemesh_msg_MissionState> missions(topics.participant, topics.mission, topics.mission_qos);
    // Another team's planner never reaches those readers; a second one at a strength of this team's does, and is dropped.
    dds::PlannerWatch planner_watch(topics, node.team);
    const dds::Reader<cinemesh_msg_ExpectedTrajectory> trajectories(topics.participant, topics.trajectory, history);
    dds::WriterPartitions trajectory_writers;
    // This drone's state and trajectory go in its own partition (its permissions allow no other).
    dds::Qos state_qos(topics.state_qos), trajectory_qos(topics.trajectory_qos), observation_qos(topics.observation_qos),
        camera_qos(topics.camera_qos);
    state_qos.partition(dds::drone_partition(drone));
    camera_qos.partition(dds::drone_partition(drone));
    trajectory_qos.partition(dds::drone_partition(drone));
    observation_qos.partition(dds::drone_partition(drone));
    const dds::Writer<cinemesh_msg_DroneState> states(topics.participant, topics.drone_state, state_qos);
    const dds::Writer<cinemesh_msg_ActorObservation> observations(topics.participant, topics.observation, observation_qos);
    const dds::Writer<cinemesh_msg_ExpectedTrajectory> expected(topics.participant, topics.trajectory, trajectory_qos);
    const dds::Writer<cinemesh_msg_TickDone> done(topics.participant, topics.tick_done, topics.tick_qos);
    // The camera's frames for the ground station, as the Bebop streamed them, a few a second.
    const dds::Writer<cinemesh_msg_CameraImage> camera_images(topics.participant, topics.camera, camera_qos);
    constexpr double kCameraImagePeriod = 0.5;  // [s]
    double next_camera_image = 0.0;
    dds::WaitSet data_waitset(topics.participant);  // the lock-step data barrier
    data_waitset.attach(plans);
    data_waitset.attach(forecasts);
    data_waitset.attach(missions);
    data_waitset.attach(trajectories);

    msg::Rejections rejected;
    // The camera: the actor in the newest frame the Bebop streamed, sent every tick.
    const CameraModel camera_model;  // the Bebop 2's field of view
    CameraFeed camera_feed;
    const CameraFeed::SenderClock sender_clock = [&autopilot](std::uint32_t rtp_timestamp) {
      return autopilot.video_sender_wall_seconds(rtp_timestamp);
    };
    msg::ActorObservation sighting{drone, 0.0, -1.0, false, {}, 0.0, 0.0, -1.0, -1};
    std::uint64_t frames_seen = 0, frames_with_actor = 0;
    std::uint64_t datagrams_lost = 0;  // the Bebop's datagrams that never came (lock-step waits for the rest)
    // Received samples by counter (a few of each), and what the controller was last given.
    std::map<std::uint32_t, Trajectory> plan_history, forecast_history;
    std::map<std::uint32_t, int> plan_planner;  // who planned each plan received, by counter
    std::map<std::uint32_t, msg::MissionState> mission_history;  // the strongest planner's, by counter
    std::uint32_t selection_taken = 0;   // the newest operator's pick of the actor seen in the mission
    std::optional<ActorSelection> operator_pick;  // one in this drone's camera, for the tracker's next frame
    // When the plans flown started coming from another planner (a failover): {t, planner}.
    std::vector<std::pair<double, int>> planner_changes;
    std::optional<int> flown_planner;
    std::map<int, std::map<std::uint32_t, Trajectory>> trajectory_history;
    std::uint32_t applied_plan = 0, applied_forecast = 0, written = 0;
    // Latency figures [ms]: a plan's age when it arrives; an actor observation to the
    // first PCMD flown on a replan that used it.
    std::vector<double> plan_age_ms, obs_to_pcmd_ms;
    std::map<std::uint32_t, double> forecast_observed;  // wall stamp by forecast counter
    std::map<std::uint32_t, double> forecast_heading;   // her heading by forecast counter (kept while she stands)
    std::optional<double> actor_heading;                // the applied forecast's
    double observation_in_flight = 0.0;  // wall stamp of the newest applied forecast's observation; 0: none
    const auto remember = [](auto& history_by_counter, std::uint32_t counter, auto value) {
      history_by_counter.insert_or_assign(counter, std::move(value));
      while (history_by_counter.size() > 16) history_by_counter.erase(history_by_counter.begin());
    };
    // The sample with exactly the wanted counter (lock-step); 0: the newest written before
    // tick @p now (counters are the writing tick + 1: one written during this very tick,
    // by a node that runs beside this one, may or may not be in yet).
    const auto pick = [](const std::map<std::uint32_t, Trajectory>& history_by_counter, std::uint32_t wanted,
                         std::uint64_t now) -> std::optional<std::pair<std::uint32_t, Trajectory>> {
      if (wanted == 0) {
        const auto after = history_by_counter.upper_bound(static_cast<std::uint32_t>(std::min<std::uint64_t>(now, 0xFFFFFFFFU)));
        if (after == history_by_counter.begin()) return std::nullopt;
        return *std::prev(after);
      }
      const auto found = history_by_counter.find(wanted);
      if (found == history_by_counter.end()) return std::nullopt;
      return *found;
    };
    std::optional<std::uint64_t> last_tick, first_tick;
    cinemesh_msg_TickDone last_answer{};
    std::optional<MissionPhase> phase;             // the phase this drone acts in
    MissionPhase mission_phase = MissionPhase::Preflight;  // the mission's newest
    std::optional<int> mission_planner;            // who decides it
    DroneOrder order = DroneOrder::Fly;
    bool took_off = false;
    bool landing = false;
    bool stopped_motors = false;
    std::optional<Vec3> landing_spot;  // where it lands, once told to
    std::uint32_t state_written = 0;  // the tick + 1 of the newest DroneState written
    for (;;) {
      const std::optional<Tick> tick = ticks.next();
      if (!tick) continue;
      if (tick->over) break;
      if (tick->published.size() > 18) {
        rejected.add("clock", "more published counts than nodes");
        continue;
      }
      const std::vector<std::uint32_t>& published = tick->published;
      // Datagrams this drone's Bebop has sent of its own so far (lock-step; 0 on the wall clock: nothing to wait for).
      const std::uint32_t bebop_sent = static_cast<std::size_t>(drone) < tick->sent.size() ? tick->sent[static_cast<std::size_t>(drone)] : 0U;
      if (last_tick && tick->tick <= *last_tick) {
        // The bench sends a tick again when an answer is missing: answer again.
        if (tick->tick == *last_tick && tick->simulated) done.write(last_answer);
        continue;
      }
      last_tick = tick->tick;
      if (!first_tick) first_tick = tick->tick;
      const double t = tick->time;
      // The telemetry and video of the bench's last step: lock-step, every datagram the
      // Bebop sent during it (one can lag the clock on a busy machine).
      dds::take_in_link(bebop_sent, datagrams_lost, [&] { return autopilot.drone_datagrams_received(); },
                        [&] { autopilot.drain(); });
      const msg::Limits limits;
      const auto take_data = [&] {
        for (const dds::ReportedPlanner& r : planner_watch.poll()) spdlog::warn("{}: {}", name, r.describe());
        plans.take_from([&](const cinemesh_msg_Plan& m, dds_instance_handle_t writer) {
          if (planner_watch.from_reported(plans.get(), writer)) return rejected.add("plan", "from a reported planner");
          std::string why;
          const auto plan = msg::accept(m, t, limits, why);
          if (!plan) return rejected.add("plan", why);
          // A standby may plan the same tick: the master's plan is the one the barrier names.
          if (const auto known = plan_planner.find(plan->counter);
              known != plan_planner.end() && known->second == 0 && plan->planner != 0) {
            return;
          }
          remember(plan_planner, plan->counter, plan->planner);
          // A plan without this drone (it has just come back, or was lost) counts for the
          // barrier but has nothing to fly.
          const auto mine = plan->drones.find(drone);
          if (mine != plan->drones.end()) {
            remember(plan_history, plan->counter, Trajectory(plan->stamp, plan->step_dt, mine->second));
          }
          if (plan->wall_stamp > 0.0) plan_age_ms.push_back(1000.0 * (msg::wall_seconds() - plan->wall_stamp));
        });
        forecasts.take_from([&](const cinemesh_msg_ActorForecast& m, dds_instance_handle_t writer) {
          if (planner_watch.from_reported(forecasts.get(), writer)) return rejected.add("actor", "from a reported planner");
          std::string why;
          const auto forecast = msg::accept(m, t, limits, why);
          if (!forecast) return rejected.add("actor", why);
          if (forecast->id != -1) return;
          remember(forecast_history, forecast->counter, trajectory_of(*forecast));
          remember(forecast_observed, forecast->counter, forecast->wall_stamp);
          remember(forecast_heading, forecast->counter, forecast->heading);
        });
        missions.take_from([&](const cinemesh_msg_MissionState& m, dds_instance_handle_t writer) {
          if (planner_watch.from_reported(missions.get(), writer)) return rejected.add("mission", "from a reported planner");
          std::string why;
          std::optional<msg::MissionState> state = msg::accept(m, why);
          if (!state) return rejected.add("mission", why);
          const std::uint32_t key = state->counter;
          remember(mission_history, key, std::move(*state));
        });
        trajectories.take_from([&](const cinemesh_msg_ExpectedTrajectory& m, dds_instance_handle_t writer) {
          std::string why;
          if (!dds::from_drone_partition(m.drone, trajectory_writers, trajectories.get(), writer, why)) {
            return rejected.add("trajectory", why);
          }
          const auto trajectory = msg::accept(m, t, limits, why);
          if (!trajectory) return rejected.add("trajectory", why);
          if (trajectory->id != drone) remember(trajectory_history[trajectory->id], trajectory->counter, trajectory_of(*trajectory));
        });
      };
      // Lock-step: what the others wrote before they answered the last tick, exactly.
      const auto wanted = [&](std::size_t j) { return j < published.size() ? published[j] : 0U; };
      // Nobody waits for a node the bench lost or that missed the last tick, nor, after a (re)start, for
      // samples written before this process was there to read them (counters are the
      // writing tick + 1), nor for a sample older than the receive gate takes (the newest
      // plan after the shoot, seen by a drone that rejoins late, is stale and refused).
      const auto too_old = [&](std::uint32_t counter) {
        return static_cast<double>(tick->tick + 1 - std::min<std::uint64_t>(counter, tick->tick + 1)) * tick->dt > limits.max_age;
      };
      // The master answered the last tick (it is neither lost nor late).
      const auto master_answered = [&] { return wanted(0) != dds::kLostNode && wanted(0) != dds::kLateNode; };
      // What the barrier still waits for (empty: nothing).
      const auto missing = [&]() -> std::string {
        const auto waits_for = [&](std::size_t j) {
          return dds::barrier_waits_for(wanted(j)) && wanted(j) > *first_tick && !too_old(wanted(j));
        };
        if (master_answered() && tick->mission > *first_tick && !too_old(tick->mission) &&
            mission_history.count(tick->mission) == 0) {
          return fmt::format("the mission state #{}", tick->mission);
        }
        if (waits_for(0)) {
          const auto planner = plan_planner.find(wanted(0));
          if (planner == plan_planner.end() || planner->second != 0) return fmt::format("the master's plan #{}", wanted(0));
        }
        if (master_answered() && tick->forecast > *first_tick && !too_old(tick->forecast) &&
            forecast_history.count(tick->forecast) == 0) {
          return fmt::format("the actor forecast #{}", tick->forecast);
        }
        for (std::size_t j = 1; j < published.size(); ++j) {
          const int other = static_cast<int>(j) - 1;
          if (other != drone && waits_for(j) && !trajectory_history[other].count(wanted(j))) {
            return fmt::format("drone {}'s trajectory #{}", other, wanted(j));
          }
        }
        return {};
      };
      take_data();
      const auto barrier_deadline = std::chrono::steady_clock::now() + dds::kBarrierTimeout;
      while (!missing().empty() && std::chrono::steady_clock::now() < barrier_deadline) {
        data_waitset.wait(std::chrono::milliseconds(20));
        take_data();
      }
      if (const std::string what = missing(); !what.empty()) {
        spdlog::warn("{}: tick {}: going on without {}", name, tick->tick, what);
      }
      // The mission: the state the master wrote before its last answer; without the master, the newest.
      {
        const std::uint32_t wanted_mission = master_answered() ? tick->mission : 0U;
        auto chosen = wanted_mission != 0 ? mission_history.find(wanted_mission) : mission_history.end();
        if (chosen == mission_history.end()) {
          const auto after = mission_history.upper_bound(static_cast<std::uint32_t>(std::min<std::uint64_t>(tick->tick, 0xFFFFFFFFU)));
          if (after != mission_history.begin()) chosen = std::prev(after);
        }
        if (chosen != mission_history.end()) {
          const msg::MissionState& state = chosen->second;
          const std::size_t me = static_cast<std::size_t>(drone);
          mission_phase = state.phase;
          order = me < state.orders.size() ? state.orders[me] : DroneOrder::Fly;
          if (state.selection.number > selection_taken) {
            selection_taken = state.selection.number;
            if (state.selection.drone == drone) operator_pick = state.selection;  // taken at the next frame
          }
          if (mission_planner != state.planner) {
            if (mission_planner) spdlog::warn("{}: t {:.2f} s: the mission now from {}", name, t, msg::planner_name(state.planner));
            mission_planner = state.planner;
          }
        }
      }
      // With the master lost (or late), the newest plan and forecast: a standby planner's.
      const std::uint32_t wanted_plan = dds::barrier_waits_for(wanted(0)) ? wanted(0) : 0U;
      // On the wall clock the planners tick ahead of the drones: their samples of this very tick
      // (numbered tick + 1) are in, and flown now.
      const std::uint64_t newest = tick->simulated ? tick->tick : tick->tick + 1;
      if (const auto plan = pick(plan_history, wanted_plan, newest); plan && plan->first > applied_plan) {
        applied_plan = plan->first;
        if (const int planner = plan_planner[plan->first]; flown_planner != planner) {
          if (flown_planner) spdlog::warn("{}: t {:.2f} s: plans now from planner {}", name, t, planner);
          planner_changes.emplace_back(t, planner);
          flown_planner = planner;
        }
        if (mission_phase == MissionPhase::Shoot) {
          controller.set_shot(plan->second);
          last_plan_t = t;
          shot_end = plan->second.end_time();
        }
      }
      const std::uint32_t wanted_forecast = master_answered() ? tick->forecast : 0U;
      if (const auto forecast = pick(forecast_history, wanted_forecast, newest); forecast && forecast->first > applied_forecast) {
        applied_forecast = forecast->first;
        controller.set_actor_forecast(forecast->second);
        actor_forecast = forecast->second;
        if (const auto heading = forecast_heading.find(forecast->first); heading != forecast_heading.end()) {
          actor_heading = heading->second;
        }
        if (const auto observed = forecast_observed.find(forecast->first);
            observed != forecast_observed.end() && observed->second > 0.0) {
          observation_in_flight = observed->second;
        }
      }
      std::vector<Trajectory> other_list;
      for (const auto& [id, by_counter] : trajectory_history) {
        const std::size_t j = static_cast<std::size_t>(id) + 1;
        if (wanted(j) == dds::kLostNode && !by_counter.empty()) {
          // A lost drone's Bebop brakes to a hover near where its last trajectory began:
          // keep clear of that spot, not of the path it no longer flies.
          const Trajectory& last = by_counter.rbegin()->second;
          other_list.emplace_back(t, 1.0, std::vector<Vec3>{last.position(last.start_time() + 0.5)});
        } else if (const auto chosen = pick(by_counter, wanted(j), tick->tick)) {
          other_list.push_back(chosen->second);
        } else if (auto older = by_counter.lower_bound(wanted(j)); older != by_counter.begin()) {
          other_list.push_back(std::prev(older)->second);  // the barrier timed out: the newest before it
        }
      }
      controller.set_others(other_list);

      const Telemetry telemetry = autopilot.telemetry();
      const std::optional<DroneEstimate> estimate = estimator.update(telemetry, t);
      if (telemetry.altitude_updates != altitude_updates) {  // the Bebop reports altitude at 5 Hz
        altitude_updates = telemetry.altitude_updates;
        last_telemetry_t = t;
      }
      const std::vector<rtp::AccessUnit> access_units = autopilot.take_video();
      if (const std::optional<cv::Mat> picture = camera_feed.take(access_units, sender_clock); picture && estimate) {
        const cv::Mat& image = *picture;
        // The camera where this drone's own estimate has it, looking where the gimbal was told to.
        CameraModel model = camera_model;
        model.width = image.cols;
        model.height = image.rows;
        const arsdk::CameraOrientation gimbal = autopilot.camera_orientation().value_or(arsdk::CameraOrientation{});
        const CameraPose pose{estimate->position, estimate->yaw, deg_to_rad(gimbal.tilt), deg_to_rad(gimbal.pan)};
        const std::optional<cv::Rect2d> where_she_should_be =
            actor_forecast ? expected_person_box(model, pose, actor_forecast->position(t), scenario.actor.height) : std::nullopt;
        if (operator_pick) {
          // The operator clicked on someone in this camera's image: the tracker's people as of the last frame.
          const ActorSelection& click = *operator_pick;
          const bool found =
              people.select(cv::Point2d(click.x, click.y), click.person >= 0 ? std::optional<int>(click.person) : std::nullopt);
          spdlog::log(found ? spdlog::level::info : spdlog::level::warn, "{}: t {:.2f} s: the operator's pick at ({:.0f}, {:.0f}): {}",
                      name, t, click.x, click.y, found ? fmt::format("person {}", people.target()->id) : std::string("nobody there"));
          operator_pick.reset();
        }
        people.update(image, where_she_should_be);
        const std::optional<ActorRay> found = actor_ray(people, model, pose);
        sighting.frame_stamp = t;
        sighting.wall_stamp = msg::wall_seconds();
        sighting.seen = found.has_value();
        sighting.ray = found.value_or(ActorRay{});
        // The frame as a shot for the master's director, from this drone's own estimates.
        ShotViewInputs shot{drone, t, model, pose, std::nullopt, controller.trajectory(), other_list, actor_forecast, actor_heading,
                            scenario.actor.height};
        shot.world = &field;
        if (const std::optional<TrackedPerson> she = people.target(); found && she) shot.actor_seen = she->score;
        const CameraView view = shot_view(shot);
        sighting.quality = view.quality;
        sighting.clear_ahead_s = std::isfinite(view.clear_ahead_s) ? view.clear_ahead_s : -1.0;
        sighting.shot_type = view.type ? view.type->code() : -1;
        ++frames_seen;
        frames_with_actor += found ? 1 : 0;
        if (t + 1e-9 >= next_camera_image) {
          next_camera_image = t + kCameraImagePeriod;
          // The ground station's preview: a JPEG of the decoded picture, a few a second.
          std::vector<std::uint8_t> jpeg;
          cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, 80});
          if (jpeg.empty() || jpeg.size() > msg::kMaxCameraImageBytes) {
            rejected.add("camera", fmt::format("a preview of {} bytes, over the {} the camera topic takes", jpeg.size(),
                                               msg::kMaxCameraImageBytes));
          } else {
            msg::CameraImage frame{drone, t, std::move(jpeg), {}};
            const std::optional<TrackedPerson> her = people.target();
            for (const TrackedPerson& p : people.people()) {
              if (frame.people.size() == msg::kMaxCameraPeople) break;
              frame.people.push_back({p.id, p.box.x, p.box.y, p.box.width, p.box.height, her && her->id == p.id});
            }
            try {
              camera_images.write(msg::CameraImageMessage(frame).get());
            } catch (const dds::DdsError& e) {  // a preview for the ground station: never worth the flight
              rejected.add("camera", e.what());
            }
          }
        }
      }
      if (mission_phase != phase) {
        phase = mission_phase;
        controller.set_filming(*phase == MissionPhase::Shoot);
        if (*phase == MissionPhase::Shoot) last_plan_t = t;  // the failsafe counts from the shoot's start
        spdlog::info("{}: t {:.2f} s: mission {}", name, t, to_string(*phase));
        if (estimate && (*phase == MissionPhase::Climb || *phase == MissionPhase::TakeOff)) {
          controller.set_shot(Trajectory(t, 1.0, {launch}));
          // The scenario names her: where she starts is where the camera looks for her first.
          actor_forecast = Trajectory(t, 1.0, {Vec3(scenario.actor.start.x(), scenario.actor.start.y(), scenario.actor.height / 2)});
          controller.set_actor_forecast(*actor_forecast);
        }
        if (estimate && *phase == MissionPhase::Hold) controller.set_shot(Trajectory(t, 1.0, {estimate->position}));
        // The camera streams from the connection (the preflight looks for her) to the shoot's end.
        if (*phase == MissionPhase::Return) autopilot.enable_video(false);
        if (estimate && *phase == MissionPhase::Return) {
          const double height = return_height(scenario.obstacles, drone, scenario.world.bounds.max.z() - 0.5);
          controller.set_shot(Trajectory(t, 0.5, return_to_launch_path(estimate->position, launch, height, field)));
        }
      }
      const bool landed = telemetry.flying_state == arsdk::FlyingState::Landed;
      if (phase == MissionPhase::TakeOff && order == DroneOrder::Fly && landed && !took_off) {
        autopilot.take_off();
        took_off = true;
        controller.set_shot(Trajectory(t, 1.0, {launch}));
      }
      // Land where it is; over an obstacle (a tree crown), first to the nearest open column.
      if ((phase == MissionPhase::Land || order == DroneOrder::Land) && !landing && !landed && estimate) {
        if (!landing_spot) {
          if (order == DroneOrder::Land) spdlog::warn("{}: t {:.2f} s: ordered to land", name, t);
          const std::vector<Vec3> path = landing_path(estimate->position, field);
          landing_spot = path.back();
          if (path.size() > 1) {
            spdlog::warn("{}: t {:.2f} s: the column below is not clear: landing {:.1f} m away", name, t,
                         (path.back() - path.front()).norm());
            controller.set_filming(false);
            controller.set_shot(Trajectory(t, 0.5, path));
          }
        }
        if ((estimate->position - *landing_spot).head<2>().norm() < 0.4) {
          autopilot.land();
          landing = true;
        }
      }
      if (order == DroneOrder::Emergency && !stopped_motors) {
        spdlog::error("{}: t {:.2f} s: emergency ordered: motors stopped", name, t);
        autopilot.emergency();
        stopped_motors = landing = true;
      }
      const bool flying = telemetry.flying_state && arsdk::piloted(*telemetry.flying_state);
      // The failsafe while filming: a lost plan, then a lost link.
      FailsafeMode mode = FailsafeMode::Nominal;
      if (phase == MissionPhase::Shoot && flying && !landing) {
        const FailsafeMode before = failsafe.mode();
        mode = failsafe.update({t, last_plan_t, shot_end, last_telemetry_t});
        if (mode != before) {
          spdlog::warn("{}: t {:.2f} s failsafe {}: {}", name, t, to_string(mode), failsafe.transitions().back().reason);
          if (mode == FailsafeMode::Hold && estimate) controller.set_shot(Trajectory(t, 1.0, {estimate->position}));
          if (mode == FailsafeMode::Land) {
            autopilot.land();
            landing = true;
          }
        }
      }
      PilotingCommand command;
      bool replanned = false;
      if (estimate && flying && !landing && mode != FailsafeMode::LinkLost) {
        const FlightCommand out = controller.tick(t, *estimate, tick->dt);
        command = guard_command(out.piloting, *estimate, envelope, guard_counts);
        autopilot.set_camera_orientation(out.gimbal_tilt_deg, 0.0);
        replanned = out.replanned;
        if (out.replanned) {
          const Trajectory& mine = controller.trajectory();
          // Numbered by tick, as plans are: a restarted process goes on from the others' count.
          written = static_cast<std::uint32_t>(tick->tick + 1);
          msg::TimedPoints points{drone, written, t, 0.5, 0.0, {}, msg::wall_seconds()};
          for (int k = 0; k <= config.local.free_waypoints; ++k) points.points.push_back(mine.position(t + 0.5 * k));
          const msg::TrajectoryMessage message(points);
          expected.write(message.get());
        }
      }
      autopilot.send_piloting_now(command, static_cast<std::uint32_t>(std::llround(t * 1000.0)));
      if (replanned && observation_in_flight > 0.0) {
        obs_to_pcmd_ms.push_back(1000.0 * (msg::wall_seconds() - observation_in_flight));
        observation_in_flight = 0.0;
      }
      sighting.stamp = t;
      observations.write(msg::to_message(sighting));
      // Its state, also without a position fix (the preflight names what is missing; a drone
      // without a fix is never planned for). Lock-step: not on its first tick, whose telemetry
      // the bench's count may not cover (it was written before this drone connected).
      const bool settled = !tick->simulated || tick->tick != *first_tick;
      if (settled && (estimate || telemetry.flying_state)) {
        msg::DroneState state{drone,
                              t,
                              estimate ? estimate->position : Vec3::Zero(),
                              estimate ? estimate->velocity : Vec3::Zero(),
                              estimate ? estimate->yaw : 0.0,
                              static_cast<int>(telemetry.flying_state.value_or(arsdk::FlyingState::Landed)),
                              telemetry.battery_percent.value_or(0),
                              static_cast<int>(failsafe.mode()),
                              estimate.has_value()};
        states.write(msg::to_message(state));
        state_written = static_cast<std::uint32_t>(tick->tick + 1);
      }
      last_answer = cinemesh_msg_TickDone{.drone = drone,
                                          .tick = tick->tick,
                                          .published = written,
                                          .link_sent = static_cast<std::uint32_t>(autopilot.datagrams_sent()),
                                          .mission = 0,
                                          .forecast = 0,
                                          .state = state_written,
                                          .cut = 0};
      if (tick->simulated) done.write(last_answer);
      if (phase == MissionPhase::Done) break;
    }
    const LinkStatus link = autopilot.link_status();
    spdlog::info("{}: done; {} local replans, {} PCMD sent, {} rejected samples, link: {} malformed, {} unknown", name,
                 controller.statistics().replans, link.pcmd_sent, rejected.total(), link.malformed_datagrams,
                 link.unknown_commands);
    // Its last samples reach every reader (the recorder's too) before the writers go.
    constexpr std::chrono::milliseconds kLastWords{500};
    if (!(states.wait_for_acks(kLastWords) && observations.wait_for_acks(kLastWords) && expected.wait_for_acks(kLastWords) &&
          done.wait_for_acks(kLastWords))) {
      spdlog::warn("{}: some of its last samples were not acknowledged by every reader", name);
    }
    spdlog::info("{}: samples sent: {}", name, dds::describe_samples_sent());
    const VideoStatistics video = autopilot.video_statistics();
    const CameraFeedStatistics& feed = camera_feed.statistics();
    spdlog::info("{}: camera: {} RTP packets ({} lost, {} late), {} pictures decoded ({} damaged), {} looked at, the actor in {}",
                 name, video.stream.packets, video.stream.lost, video.stream.late, feed.pictures, feed.damaged_pictures,
                 frames_seen, frames_with_actor);
    for (const auto& [kind, count] : rejected.counts()) {
      spdlog::warn("{}: rejected {} x {} (first: {})", name, count, kind, rejected.examples().at(kind));
    }
    for (const auto& [reason, count] : guard_counts) spdlog::warn("{}: command guard: {} x {}", name, count, reason);
    autopilot.disconnect();
    if (!report.empty()) {
      nlohmann::json rejected_counts = nlohmann::json::object();
      for (const auto& [topic, count] : rejected.by_topic()) rejected_counts[topic] = count;
      nlohmann::json transitions = nlohmann::json::array();
      for (const Failsafe::Transition& change : failsafe.transitions()) {
        transitions.push_back({{"at_s", change.at}, {"mode", to_string(change.to)}, {"reason", change.reason}});
      }
      nlohmann::json planners = nlohmann::json::array();
      for (const auto& [at, planner] : planner_changes) planners.push_back({{"at_s", at}, {"planner", planner}});
      nlohmann::json reported_planners = nlohmann::json::array();
      for (const dds::ReportedPlanner& r : planner_watch.reported()) {
        reported_planners.push_back({{"participant", r.participant}, {"partition", r.partition}, {"strength", r.strength},
                                     {"claims", r.claims}, {"why", r.why}, {"seen_wall", r.seen_wall}});
      }
      std::ofstream out(report);
      out << nlohmann::json{{"drone", drone},
                            {"planners", planners},
                            {"reported_planners", reported_planners},
                            {"plan_age_ms", plan_age_ms},
                            {"obs_to_pcmd_ms", obs_to_pcmd_ms},
                            {"rejected", rejected_counts},
                            {"failsafe", transitions},
                            {"guard", guard_counts},
                            {"video", {{"packets", video.stream.packets},
                                       {"bytes", video.stream.bytes},
                                       {"packets_lost", video.stream.lost},
                                       {"packets_late", video.stream.late},
                                       {"packets_duplicated", video.stream.duplicates},
                                       {"malformed", video.stream.malformed + video.stream.unsupported + video.malformed_reports},
                                       {"frames_whole", video.stream.frames_complete},
                                       {"frames_lost", video.stream.frames_incomplete},
                                       {"frames_decoded", feed.pictures},
                                       {"frames_damaged", feed.damaged_pictures},
                                       {"frames_late", feed.late_pictures},
                                       {"frames_looked_at", frames_seen},
                                       {"decode_errors", camera_feed.decoder_statistics().errors},
                                       {"stream_s", camera_feed.stream_seconds()},
                                       {"decode_ms", feed.decode_ms},
                                       {"latency_ms", feed.latency_ms}}}}
                 .dump(1)
          << "\n";
      if (!out) throw std::runtime_error("cannot write the report " + report);
    }
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", name, e.what());
    return 1;
  }
}
