// cinemesh-master: the master drone's process. On every tick it takes the drones'
// states and their cameras' sightings of the actor, fuses the sightings of each new
// frame set (triangulation, Kalman filter), runs the mission (preflight, take-off,
// climb, shoot, return, landing: master/mission_controller.hpp) and the operator's
// mission commands; during the shoot it re-plans the team at 5 Hz (greedy planner on
// the fused forecast) and publishes the plan and the forecast, then answers the tick.
// With --actor script it plans on the actor's script instead (the oracle, for comparison).
//
// During the shoot its director cuts the film: every drone scores its own camera's newest
// frame (onboard/shot_view.hpp) and sends the score with its sighting; the director picks
// the live camera from them (master/director.hpp) and publishes each cut, with its reason.
//
// It applies the ground station's operator settings (cost weights, priors, a pinned
// camera) as they come, and publishes the settings it plans with.
//
// With --standby I it is drone I's standby planner, run beside that drone's onboard
// process: it plans the same way but with a lower ownership strength, so the
// drones take its plans only once the master's writers have lost their liveliness
// (DDS exclusive ownership: no election of ours). Its mission controller follows the
// master's published mission, so a standby that takes over goes on in the master's
// phase. A standby does not answer ticks, and writes no cut while it follows: a cut is
// an event, both directors cut on the same tick, and DDS ownership lets a weaker
// writer's first sample of an instance through before the stronger writer's first.
//
// SIGINT or SIGTERM (systemd's stop) ends it as its mission's end would: its last samples
// acknowledged, its report written. The drones then fly on a standby's plans, or their failsafe.

#include "cinemesh/common/command_line.hpp"
#include "cinemesh/common/messages.hpp"
#include "cinemesh/common/node_options.hpp"
#include "cinemesh/common/planner_watch.hpp"
#include "cinemesh/common/scenario.hpp"
#include "cinemesh/common/statistics.hpp"
#include "cinemesh/common/tick_source.hpp"
#include "cinemesh/common/topics.hpp"
#include "cinemesh/master/actor_fusion.hpp"
#include "cinemesh/master/director.hpp"
#include "cinemesh/master/greedy_planner.hpp"
#include "cinemesh/master/mission_controller.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <csignal>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <type_traits>

using namespace cinemesh;

namespace {
volatile std::sig_atomic_t g_stop = 0;  // SIGINT / SIGTERM: end the loop

/// How stale a drone's newest state may be before the planner leaves the drone out [s].
constexpr double kStateLease = 1.0;
/// The mission state is written on every change and at least this often [s].
constexpr double kMissionPeriod = 0.5;
/// A standby follows a stronger planner's mission until none came for this long [s].
constexpr double kFollowLease = 1.0;
/// A standby that has not yet heard of a stronger planner waits this long for one [s] (the
/// master may start after it, slowly on a loaded computer).
constexpr double kStartLease = 10.0;
/// A camera's sighting counts for the preflight's "actor seen" this long [s].
constexpr double kActorSeenLease = 2.0;

msg::MissionRecord record_of(const CommandRecord& r) {
  return {r.command.id, r.command.kind, r.command.drone, r.command.sender, r.accepted, r.outcome, r.time};
}

}  // namespace

// Outside the try/catch(std::exception) below only the command line's set-up can throw: on a
// programming error or out of memory, where std::terminate is right.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  CommandLine app{"cinemesh-master: the team's viewpoint planner, over DDS"};
  NodeOptions node;
  node.add_to(app);
  node.add_clock_to(app);
  double plan_period = 0.2;
  app.add_option("--plan-period", plan_period, "Re-planning period [s]")->check(Check::range(0.02, 5.0));
  int standby_of = -1;
  app.add_option("--standby", standby_of, "Be drone I's standby planner (ownership strength below the master's)")
      ->check(Check::range(0, 15));
  std::string actor_source = "cameras";
  app.add_option("--actor", actor_source,
                 "Where the actor's forecast comes from: the drones' cameras (fused sightings) or her script (the oracle)")
      ->check(Check::one_of({"cameras", "script"}))
      ->capture_default_str();
  std::string mission_mode = "operator";
  app.add_option("--mission", mission_mode,
                 "operator: take-off and the shoot wait for the operator's commands; automatic: take off at go, shoot "
                 "at the starts (a rehearsal, the bench's flights)")
      ->check(Check::one_of({"operator", "automatic"}))
      ->capture_default_str();
  int min_battery = 30;
  app.add_option("--min-battery", min_battery, "Preflight: every battery at least this full [%]")
      ->check(Check::range(0, 100))
      ->capture_default_str();
  double preflight_timeout = -1.0;
  app.add_option("--preflight-timeout", preflight_timeout,
                 "No take-off for this long ends the mission on the ground [s]; 0: wait for ever (default: 30 s "
                 "automatic, 0 operator)")
      ->check(Check::range(0.0, 86400.0));
  std::string report_file;
  app.add_option("--report", report_file,
                 "Write its plans' planning times, costs and refinement rounds, and when it wrote its first mission "
                 "sample, here (JSON) when it ends");
  double duration = 0.0;
  app.add_option("--duration", duration, "Seconds of shoot before the return (default: the scenario's)")
      ->check(Check::positive_number());
  app.add_version_flag("cinemesh-master");
  app.set_example("cinemesh-master --scenario scenarios/soccer.yaml --drones 3 --domain 7 --min-battery 40");
  if (const std::optional<int> stop = app.parse(argc, argv)) return *stop;
  std::signal(SIGINT, [](int) { g_stop = 1; });
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  const bool from_cameras = actor_source == "cameras";
  const bool standby = standby_of >= 0;
  const int planner_id = standby ? 1 + standby_of : 0;
  // The master is strongest; drone 0's standby is next, then drone 1's, ...
  const int strength = standby ? dds::kStandbyStrength - standby_of : dds::kMasterStrength;
  const std::string name = msg::planner_name(planner_id);
  try {
    node.apply();
    const Scenario scenario = load_scenario(node.scenario);
    const int n = node.drones > 0 ? node.drones : scenario.drones.count;
    const PlanningWorld world = PlanningWorld::from_scenario(scenario);
    // Rebuilt when the operator changes the weights or priors (the cost maps hold them).
    std::optional<GreedyPlanner> planner;
    planner.emplace(scenario.planner, world);
    const ActorScript script(scenario.actor, scenario.duration);
    ActorFusion fusion(scenario.actor.height);
    // Before the first sighting she stands where the call sheet puts her.
    const Vec3 call_sheet(scenario.actor.start.x(), scenario.actor.start.y(), scenario.actor.height / 2.0);
    MissionConfig mission_config;
    mission_config.starts = drone_start_positions(scenario, n);
    mission_config.shoot_duration = duration > 0.0 ? std::min(duration, scenario.duration) : scenario.duration;
    mission_config.min_battery_percent = min_battery;
    mission_config.automatic = mission_mode == "automatic";
    mission_config.preflight_timeout = preflight_timeout >= 0.0 ? preflight_timeout : (mission_config.automatic ? 30.0 : 0.0);
    MissionController mission(mission_config, name);
    // An automatic flight takes her position from the call sheet; an operator's waits for a camera to see her.
    const bool actor_given = mission_config.automatic;
    double actor_seen_at = -1e9;
    bool actor_lost = false;

    dds::Topics topics(static_cast<dds_domainid_t>(node.domain), dds::credentials_in(node.keys, name), node.team);
    // On the wall clock the planners tick half a tick ahead of the drones: a plan is in before they look.
    TickSource ticks(topics, node.sim_time, 0.02, 0.01);
    // A short history: in lock-step the plan uses each drone's state of the last tick
    // exactly, and a drone may already have written this tick's.
    dds::Qos history;
    history.reliable().keep_last(8).partition(dds::kEveryDronePartition);
    const dds::Reader<cinemesh_msg_DroneState> states(topics.participant, topics.drone_state, history);
    const dds::Reader<cinemesh_msg_ActorObservation> observations(topics.participant, topics.observation, history);
    dds::WriterPartitions state_writers, observation_writers;
    dds::Qos plan_qos(topics.plan_qos), forecast_qos(topics.actor_qos);
    plan_qos.exclusive_ownership(strength);
    forecast_qos.exclusive_ownership(strength);
    const dds::Writer<cinemesh_msg_Plan> plans(topics.participant, topics.plan, plan_qos);
    const dds::Writer<cinemesh_msg_ActorForecast> forecasts(topics.participant, topics.actor, forecast_qos);
    const dds::Writer<cinemesh_msg_TickDone> done(topics.participant, topics.tick_done, topics.tick_qos);
    const dds::Reader<cinemesh_msg_OperatorSettings> operator_settings(topics.participant, topics.operator_settings,
                                                                       topics.operator_qos);
    dds::Qos settings_qos(topics.settings_qos);
    settings_qos.exclusive_ownership(strength);
    const dds::Writer<cinemesh_msg_PlannerSettings> settings_writer(topics.participant, topics.settings, settings_qos);
    dds::Qos cut_qos(topics.cut_qos);
    cut_qos.exclusive_ownership(strength);
    const dds::Writer<cinemesh_msg_DirectorCut> cut_writer(topics.participant, topics.cut, cut_qos);
    std::optional<Director> director;  // during the shoot
    std::uint32_t cut_counter = 0;  // the newest cut written: its tick + 1
    dds::Qos mission_qos(topics.mission_qos);
    mission_qos.exclusive_ownership(strength);
    const dds::Writer<cinemesh_msg_MissionState> mission_writer(topics.participant, topics.mission, mission_qos);
    // The strongest planner's mission (a standby follows the master's).
    const dds::Reader<cinemesh_msg_MissionState> mission_reader(topics.participant, topics.mission, topics.mission_qos);
    // Planners that must not be followed: another team's, a second one at a strength of this team's.
    dds::PlannerWatch planner_watch(topics, node.team);
    const dds::Reader<cinemesh_msg_MissionCommand> commands(topics.participant, topics.mission_command, topics.command_qos);
    std::uint32_t mission_counter = 0;  // the newest mission state written: its tick + 1
    double mission_written_at = -1e9;
    std::optional<double> first_mission_wall;  // when it wrote its first mission sample [Unix s], for --report
    std::size_t mission_commands_written = 0;
    std::vector<DroneOrder> mission_orders_written;
    bool armed_written = false;
    ActorSelection selection_written;     // the selection in the last mission state written
    std::uint32_t selection_applied = 0;  // the newest selection fusion has started again from
    std::vector<msg::MissionRecord> mission_records;
    std::set<std::uint32_t> decided_commands;  // the commands' ids decided (or taken over from the master)
    std::map<std::uint32_t, msg::MissionCommand> undecided;  // taken, not yet decided (a standby's: by the master)
    double stronger_seen_at = -1e9;  // a standby: when the strongest planner's mission last came
    bool following = false;
    bool started = false;  // its first tick was taken
    msg::PlannerSettings applied{planner_id, 1, 0, "scenario", shot_settings_of(scenario.planner), 0.0};
    // First published on the first tick, after the operator's stored settings were taken
    // in: a restarted planner does not undo them for a moment.
    bool settings_published = false;
    spdlog::info("{}: {} drones on domain {}, planning every {:.2f} s, ownership strength {}, mission {}", name, n,
                 node.domain, plan_period, strength, mission_mode);

    std::map<int, std::map<double, msg::DroneState>> received;  // per drone, by stamp (a few)
    std::map<int, std::map<double, msg::ActorObservation>> sightings;  // per drone, by stamp (a few)
    std::map<int, double> fused_frame;  // per drone, the newest frame's stamp already fused
    double newest_sighting_wall = 0.0;  // wall clock of the newest frame fused, at its arrival onboard
    msg::Rejections rejected;
    std::optional<std::uint64_t> last_tick;
    cinemesh_msg_TickDone last_answer{};
    double last_time = -1e9;  // the previous tick's time (none before the first: no state is from before it)
    std::uint32_t counter = 0;  // the newest plan's: its tick's number + 1, the same in every planner
    std::uint32_t plans_written = 0;
    std::vector<double> planning_ms, plan_costs;  // each plan's, for --report
    std::vector<int> refine_rounds;
    std::uint32_t forecast_counter = 0;  // the newest forecast's: its tick's number + 1
    double next_plan = 0.0;
    dds::WaitSet state_waitset(topics.participant);
    state_waitset.attach(states);
    state_waitset.attach(observations);
    while (g_stop == 0) {
      const std::optional<Tick> tick = ticks.next();
      for (const dds::ReportedPlanner& r : planner_watch.poll()) spdlog::warn("{}: {}", name, r.describe());
      if (!tick) continue;
      if (tick->over) break;
      std::set<int> lost;  // drones the bench has given up on: planned without
      std::set<int> late;  // drones that did not answer the last tick: not waited for
      std::set<int> wrote_state;  // drones that wrote a state on the last tick (the barrier waits for it)
      for (std::size_t j = 1; j < tick->published.size(); ++j) {
        if (tick->published[j] == dds::kLostNode) lost.insert(static_cast<int>(j) - 1);
        if (tick->published[j] == dds::kLateNode) late.insert(static_cast<int>(j) - 1);
      }
      for (std::size_t i = 0; i < tick->states.size(); ++i) {
        if (tick->states[i] == tick->tick) wrote_state.insert(static_cast<int>(i));
      }
      if (last_tick && tick->tick <= *last_tick) {
        // The bench sends a tick again when an answer is missing: answer again.
        if (tick->tick == *last_tick && !standby) done.write(last_answer);
        continue;
      }
      last_tick = tick->tick;
      operator_settings.take([&](const cinemesh_msg_OperatorSettings& m) {
        std::string why;
        std::optional<msg::OperatorSettings> wanted = msg::accept(m, why);
        if (wanted) why = check_shot_settings(wanted->settings, n, scenario.planner);
        if (!wanted || !why.empty()) {
          spdlog::warn("{}: operator settings refused: {}", name, why);
          return rejected.add("operator", why);
        }
        if (wanted->counter <= applied.operator_counter) return;  // one already applied (a late joiner's copy)
        applied.operator_counter = wanted->counter;
        if (wanted->settings == applied.settings) return;
        const std::string change = describe_change(applied.settings, wanted->settings);
        spdlog::info("{}: t {:.2f} s: operator '{}' (change #{}): {}", name, tick->time, wanted->operator_name,
                     wanted->counter, change);
        if (wanted->settings.weights != applied.settings.weights || wanted->settings.rules != applied.settings.rules) {
          planner.emplace(with_shot_settings(scenario.planner, wanted->settings), world);
        }
        applied.settings = wanted->settings;
        applied.changed_by = wanted->operator_name;
        ++applied.version;
        applied.stamp = tick->time;
        settings_writer.write(msg::to_message(applied));
        settings_published = true;
      });
      if (!settings_published) {
        applied.stamp = tick->time;
        settings_writer.write(msg::to_message(applied));
        settings_published = true;
      }
      // A drone topic's samples, checked against their writer's partition and the receive
      // gate, kept by stamp (a few per drone).
      const auto take_into = [&](const auto& reader, dds::WriterPartitions& writers, auto& by_drone, const char* topic) {
        reader.take_from([&](const auto& m, dds_instance_handle_t writer) {
          std::string why;
          if (dds::from_drone_partition(m.drone, writers, reader.get(), writer, why)) {
            if (auto value = msg::accept(m, tick->time, msg::Limits{}, why)) {
              auto& by_stamp = by_drone[value->drone];
              by_stamp.insert_or_assign(value->stamp, *value);
              while (by_stamp.size() > 16) by_stamp.erase(by_stamp.begin());
              return;
            }
          }
          rejected.add(topic, why);
        });
      };
      const auto take_states = [&] { take_into(states, state_writers, received, "drone_state"); };
      const auto take_sightings = [&] { take_into(observations, observation_writers, sightings, "actor_observation"); };
      take_states();
      take_sightings();
      const double previous_time = last_time;
      last_time = tick->time;
      const bool plan_due_phase = mission.phase() == MissionPhase::Shoot;
      const bool filming = plan_due_phase || mission.phase() == MissionPhase::Hold;
      const bool plan_due = plan_due_phase && tick->time + 1e-9 >= next_plan;
      // Lock-step barrier: plan on every drone's state of the last tick.
      // Each drone's newest state (or sighting) from before this tick (the last tick's, once it is in).
      const auto newest_before = [&](const auto& by_drone, int drone) {
        const auto found = by_drone.find(drone);
        using Sample = typename std::decay_t<decltype(by_drone)>::mapped_type::mapped_type;
        if (found == by_drone.end()) return static_cast<const Sample*>(nullptr);
        auto after = found->second.upper_bound(previous_time + 1e-9);
        return after == found->second.begin() ? nullptr : &std::prev(after)->second;
      };
      const auto state_before = [&](int drone) { return newest_before(received, drone); };
      const auto sighting_before = [&](int drone) { return newest_before(sightings, drone); };
      // The barrier waits for the drones that sent a sample of the tick before too: one
      // that has just come back (restarted) has none of the last tick to wait for. States
      // and sightings each on their own: a drone sends sightings from its first tick, its
      // state only once it has an estimate.
      const auto steady_in = [&](const auto& by_drone, int drone) {
        const auto found = by_drone.find(drone);
        if (found == by_drone.end()) return false;
        auto after = found->second.upper_bound(previous_time - 0.5 * tick->dt);
        return after != found->second.begin() && std::prev(after)->first + 1.5 * tick->dt >= previous_time;
      };
      const auto have_last_states = [&] {
        for (int i = 0; i < n; ++i) {
          if (lost.count(i) != 0 || late.count(i) != 0) continue;
          if (steady_in(received, i) || wrote_state.count(i) != 0) {
            const msg::DroneState* s = state_before(i);
            if (s == nullptr || s->stamp + 1e-9 < previous_time) return false;
          }
          if ((from_cameras || filming) && steady_in(sightings, i)) {
            const msg::ActorObservation* o = sighting_before(i);
            if (o == nullptr || o->stamp + 1e-9 < previous_time) return false;
          }
        }
        return true;
      };
      // A standby is not in the barrier and its plans are not flown while the master's
      // come: it plans on what it has rather than wait.
      const auto barrier_deadline =
          std::chrono::steady_clock::now() + (standby ? std::chrono::milliseconds(50) : dds::kBarrierTimeout);
      // Fusion takes every frame set, from take-off on, so with the cameras it waits on every
      // tick (lock-step only: on the wall clock it plans on what has come).
      const bool barrier_due = tick->simulated && (plan_due || from_cameras || filming);
      while (barrier_due && !have_last_states() && std::chrono::steady_clock::now() < barrier_deadline) {
        state_waitset.wait(std::chrono::milliseconds(20));
        take_states();
        take_sightings();
      }
      if (barrier_due && !have_last_states() && !standby) {
        spdlog::warn("{}: tick {}: going on without every drone's last state and sighting", name, tick->tick);
      }
      bool fused_new_frames = false;
      if (from_cameras) {
        // The frames that arrived since the last tick make one frame set (the cameras shoot together).
        std::vector<ActorRay> rays;
        bool new_frames = false;
        double frame_stamp = 0.0;
        for (int i = 0; i < n; ++i) {
          const msg::ActorObservation* o = lost.count(i) != 0 ? nullptr : sighting_before(i);
          if (o == nullptr || o->frame_stamp < 0.0) continue;
          const auto fused = fused_frame.find(i);
          if (fused != fused_frame.end() && o->frame_stamp <= fused->second + 1e-9) continue;
          fused_frame[i] = o->frame_stamp;
          new_frames = true;
          frame_stamp = std::max(frame_stamp, o->frame_stamp);
          newest_sighting_wall = std::max(newest_sighting_wall, o->wall_stamp);
          if (o->seen) rays.push_back(o->ray);
        }
        if (new_frames) fusion.add(frame_stamp, rays);
        if (!rays.empty()) actor_seen_at = tick->time;
        // The crew hears when every camera has lost her, and when one finds her again.
        const bool lost_now = fusion.tracking() && fusion.tracker().lost(tick->time);
        if (lost_now != actor_lost) {
          const ActorEstimate held = fusion.tracker().estimate(tick->time);
          if (lost_now) {
            spdlog::warn("{}: t={:.2f}: the actor is lost (no camera has seen her for {:.1f} s); held at ({:.1f}, {:.1f})", name,
                         tick->time, kLostAfter, held.position.x(), held.position.y());
          } else {
            spdlog::info("{}: t={:.2f}: the actor found again at ({:.1f}, {:.1f})", name, tick->time, held.position.x(), held.position.y());
          }
          actor_lost = lost_now;
        }
        fused_new_frames = new_frames;
      }
      // The mission: the drones' reports of the last tick, the operator's commands, then its own clock.
      MissionInputs mission_in;
      mission_in.time = tick->time;
      mission_in.actor_seen = actor_given || !from_cameras || tick->time - actor_seen_at <= kActorSeenLease;
      for (int i = 0; i < n; ++i) {
        const msg::DroneState* s = lost.count(i) != 0 ? nullptr : state_before(i);
        DroneReport report;
        if (s != nullptr && s->stamp + kStateLease >= previous_time) {
          report = {true, s->position, s->flying_state, s->battery_percent, s->position_fix};
        }
        mission_in.drones.push_back(report);
      }
      // A standby follows the strongest planner's mission while one writes it, and is in
      // charge (commands, its own clock) once none has for kFollowLease.
      std::optional<msg::MissionState> stronger;
      // At start, the master is given kStartLease to appear before a standby takes charge.
      if (standby && !started) stronger_seen_at = tick->time + kStartLease - kFollowLease;
      started = true;
      if (standby) {
        mission_reader.take_from([&](const cinemesh_msg_MissionState& m, dds_instance_handle_t writer) {
          if (planner_watch.from_reported(mission_reader.get(), writer)) return rejected.add("mission", "from a reported planner");
          std::string why;
          std::optional<msg::MissionState> state = msg::accept(m, why);
          if (!state) return rejected.add("mission", why);
          // A stronger planner's (the master 0, then standby 0, 1, ...: lower ids are stronger), not its own nor a weaker one's.
          if (state->planner < planner_id) stronger = std::move(state);
        });
        if (stronger) stronger_seen_at = tick->time;
      }
      const bool follows = standby && tick->time - stronger_seen_at <= kFollowLease;
      if (standby && follows != following) {
        following = follows;
        spdlog::log(follows ? spdlog::level::info : spdlog::level::warn, "{}: t {:.2f} s: {}", name, tick->time,
                    follows ? "following the master's mission" : "no stronger planner's mission: in charge of it");
      }
      const std::size_t phases_before = mission.phases().size();
      if (stronger) {
        mission.adopt({stronger->phase, stronger->phase_start, stronger->shoot_start, stronger->orders,
                       msg::planner_name(stronger->phase_decided_by), stronger->phase_reason, stronger->shoot_armed,
                       stronger->selection},
                      tick->time);
        mission_records = stronger->commands;
        mission_commands_written = mission_records.size();
        for (const msg::MissionRecord& r : mission_records) {
          decided_commands.insert(r.id);
          undecided.erase(r.id);
        }
      }
      // While it follows, a standby keeps the commands for the master to decide; one the master
      // had not decided when it died, the standby decides once in charge (while still fresh).
      commands.take([&](const cinemesh_msg_MissionCommand& m) {
        std::string why;
        std::optional<msg::MissionCommand> wanted = msg::accept(m, why);
        if (!wanted) {
          spdlog::warn("{}: mission command refused: {}", name, why);
          return rejected.add("mission_command", why);
        }
        if (decided_commands.count(wanted->id) == 0) undecided.insert_or_assign(wanted->id, std::move(*wanted));
      });
      std::erase_if(undecided, [](const auto& entry) {  // a stale one no longer goes to anyone
        return msg::wall_seconds() - entry.second.wall_stamp > dds::kMissionCommandLifetime;
      });
      for (auto it = undecided.begin(); !follows && it != undecided.end(); it = undecided.erase(it)) {
        const msg::MissionCommand* wanted = &it->second;
        if (!decided_commands.insert(wanted->id).second) continue;  // one already decided (a copy)
        if (const double age = msg::wall_seconds() - wanted->wall_stamp; age > dds::kMissionCommandLifetime) {
          spdlog::warn("{}: mission command '{}' #{} from '{}' ignored: sent {:.1f} s ago", name, to_string(wanted->command),
                       wanted->id, wanted->sender, age);
          rejected.add("mission_command", fmt::format("sent {:.1f} s ago", age));
          continue;
        }
        const CommandRecord r = mission.command(
            {wanted->id, wanted->command, wanted->drone, wanted->sender, wanted->person, wanted->x, wanted->y}, mission_in);
        mission_records.push_back(record_of(r));
        const auto level = r.accepted ? spdlog::level::info : spdlog::level::warn;
        spdlog::log(level, "{}: t {:.2f} s: mission command '{}'{} #{} from '{}': {}: {}", name, tick->time,
                    to_string(r.command.kind), names_a_drone(r.command.kind) ? fmt::format(" {}", r.command.drone) : "",
                    r.command.id, r.command.sender, r.accepted ? "accepted" : "refused", r.outcome);
      }
      if (!follows) mission.update(mission_in);
      // The operator picked the actor in one drone's image: her track starts again from its sightings.
      if (const ActorSelection& picked = mission.selection(); picked.number != selection_applied) {
        selection_applied = picked.number;
        fusion.select(picked.drone, picked.stamp);
        spdlog::info("{}: t {:.2f} s: the actor picked in drone {}'s camera at ({:.0f}, {:.0f}): her track starts again from it",
                     name, tick->time, picked.drone, picked.x, picked.y);
      }
      for (std::size_t k = phases_before; k < mission.phases().size(); ++k) {
        const PhaseChange& change = mission.phases()[k];
        spdlog::info("{}: t {:.2f} s: mission: {} ({}, decided by {})", name, change.time, to_string(change.phase),
                     change.reason, change.decided_by);
      }
      if (mission.phases().size() != phases_before || mission_records.size() != mission_commands_written ||
          mission.shoot_armed() != armed_written || mission.selection() != selection_written ||
          mission.orders() != mission_orders_written || tick->time - mission_written_at >= kMissionPeriod - 1e-9) {
        const std::vector<PreflightCheck> checks = mission.preflight(mission_in);
        std::string no_go;
        for (const PreflightCheck& c : checks) {
          if (!c.ok) no_go += (no_go.empty() ? "" : "; ") + c.name + ": " + c.detail;
        }
        mission_counter = static_cast<std::uint32_t>(tick->tick + 1);
        const msg::MissionState state{planner_id,
                                      mission_counter,
                                      tick->time,
                                      mission.phase(),
                                      mission.phase_start(),
                                      mission.phases().back().reason,
                                      msg::planner_named(mission.phases().back().decided_by).value_or(planner_id),
                                      mission.shoot_start(),
                                      mission_config.shoot_duration,
                                      mission.shoot_armed(),
                                      mission.orders(),
                                      MissionController::go(checks),
                                      no_go.substr(0, 255),
                                      mission_records,
                                      mission.selection(),
                                      msg::wall_seconds()};
        mission_writer.write(msg::MissionStateMessage(state).get());
        if (!first_mission_wall) first_mission_wall = state.wall_stamp;
        mission_written_at = tick->time;
        mission_commands_written = mission_records.size();
        mission_orders_written = mission.orders();
        armed_written = mission.shoot_armed();
        selection_written = mission.selection();
      }
      // The director, on every camera's newest frame as its drone scored it: from the shoot to its end.
      const bool directing = mission.phase() == MissionPhase::Shoot || mission.phase() == MissionPhase::Hold;
      if (directing && !director) director.emplace(scenario.director);
      if (director) {
        const int pinned = applied.settings.pinned_camera;
        director->pin(pinned >= 0 && pinned < n ? std::optional<int>(pinned) : std::nullopt);
        if (directing) {
          std::vector<CameraView> views;
          for (int i = 0; i < n; ++i) {
            const msg::ActorObservation* o = lost.count(i) != 0 ? nullptr : sighting_before(i);
            if (o == nullptr || o->frame_stamp < 0.0) continue;
            // Quality 0: the shot does not show her (unseen, or hidden behind a mapped obstacle).
            views.push_back({i, o->quality, o->seen && o->quality > 0.0,
                             o->clear_ahead_s < 0.0 ? std::numeric_limits<double>::infinity() : o->clear_ahead_s,
                             shot_type(o->shot_type)});
          }
          director->update(tick->time, views);
        } else {
          director->finish(tick->time);
        }
        // A following standby's director runs on, so that one taking over goes on with the film.
        if (const std::optional<CutEvent> cut = director->take_cut(); cut && !follows) {
          cut_counter = static_cast<std::uint32_t>(tick->tick + 1);
          cut_writer.write(msg::to_message(msg::DirectorCut{planner_id, cut_counter, cut->t, cut->camera.value_or(-1), cut->score,
                                                            cut->type ? cut->type->code() : -1,
                                                            static_cast<int>(cut->ended_by), cut->ended_score,
                                                            cut->ended_pinned}));
          spdlog::info("{}: t {:.2f} s: {}{}", name, tick->time,
                       cut->camera ? fmt::format("cut to camera {}, {}", *cut->camera, cut->type ? to_string(*cut->type) : "unknown")
                                   : std::string("the film is over"),
                       cut->ended_by != CutReason::None ? fmt::format(" ({})", to_string(cut->ended_by)) : std::string());
        }
        if (!directing) director.reset();
      }
      // The drones planned for, in planning order: those the bench has not lost whose
      // newest state is at most kStateLease old (a drone that falls silent drops out
      // within it; a restarted one is back with its first state).
      std::vector<int> team;
      for (int i = 0; i < n; ++i) {
        const DroneReport& report = mission_in.drones[static_cast<std::size_t>(i)];
        if (mission.orders()[static_cast<std::size_t>(i)] == DroneOrder::Fly && report.reporting && report.position_fix) {
          team.push_back(i);
        }
      }
      bool planned = false;
      if (plan_due && !team.empty()) {
        next_plan = tick->time + plan_period;
        planned = true;
        PlanningInput input;
        input.actor = from_cameras ? fusion.forecast(tick->time, scenario.planner.lattice.step_dt,
                                                     scenario.planner.lattice.steps + 1, call_sheet)
                                   : actor_forecast(script, mission.shoot_time(tick->time), scenario.planner.lattice.steps,
                                                    scenario.planner.lattice.step_dt);
        for (int i : team) input.drones.push_back(state_before(i)->position);
        input.t = tick->time;
        const auto planning_started = Clock::now();
        const Plan plan = planner->plan(input);
        planning_ms.push_back(milliseconds_since(planning_started));
        plan_costs.push_back(plan.costs.total());
        refine_rounds.push_back(plan.refine_rounds);
        counter = static_cast<std::uint32_t>(tick->tick + 1);
        ++plans_written;
        msg::Plan out{0, planner_id, counter, tick->time, scenario.planner.lattice.step_dt, plan.costs.total(), {}, 0.0};
        for (const DronePlan& d : plan.drones) out.drones[team[static_cast<std::size_t>(d.id)]] = d.positions;
        out.wall_stamp = msg::wall_seconds();
        out.settings_version = applied.version;
        const msg::PlanMessage plan_message(out);
        plans.write(plan_message.get());
      }
      // The actor's forecast for the local planners, every 0.5 s over 10 s: with each plan and,
      // on the wall clock, in the shoot, after each new frame set fused (the drones follow her
      // within a frame). In lock-step only with the plans: the master groups sightings by the
      // tick they arrive in, which can differ under load, and lock-step runs must be alike.
      if (planned || (!tick->simulated && from_cameras && fused_new_frames && plan_due_phase && !team.empty())) {
        forecast_counter = static_cast<std::uint32_t>(tick->tick + 1);
        // When the actor was observed: the newest frame fused arrived onboard (the script: now).
        const double observed = from_cameras ? newest_sighting_wall : msg::wall_seconds();
        std::vector<ActorState> ahead;
        if (from_cameras) {
          ahead = fusion.forecast(tick->time, 0.5, 21, call_sheet);
        } else {
          for (int k = 0; k <= 20; ++k) ahead.push_back(script.state_at(mission.shoot_time(tick->time) + 0.5 * k));
        }
        msg::TimedPoints forecast{-1, forecast_counter, tick->time, 0.5, ahead.front().heading, {}, observed,
                                  from_cameras ? fusion.seen_by() : -1};
        for (const ActorState& a : ahead) forecast.points.push_back(a.position);
        const msg::ForecastMessage forecast_message(forecast);
        forecasts.write(forecast_message.get());
      }
      last_answer = cinemesh_msg_TickDone{.drone = dds::kMasterTickId,
                                          .tick = tick->tick,
                                          .published = counter,
                                          .link_sent = 0,
                                          .mission = mission_counter,
                                          .forecast = forecast_counter,
                                          .state = 0,
                                          .cut = cut_counter};
      if (!standby && tick->simulated) done.write(last_answer);
      if (mission.phase() == MissionPhase::Done) break;
    }
    if (g_stop != 0) spdlog::info("{}: stopped by a signal", name);
    // The mission's end reaches everyone before this writer goes (else a follower's copy would be the last word).
    if (!mission_writer.wait_for_acks(std::chrono::milliseconds(1000))) {
      spdlog::warn("{}: the mission's last state was not acknowledged by every reader", name);
    }
    // Its other last samples too (the recorder's reader among those waited for).
    constexpr std::chrono::milliseconds kLastWords{500};
    if (!(plans.wait_for_acks(kLastWords) && forecasts.wait_for_acks(kLastWords) && cut_writer.wait_for_acks(kLastWords) &&
          done.wait_for_acks(kLastWords))) {
      spdlog::warn("{}: some of its last samples were not acknowledged by every reader", name);
    }
    spdlog::info("{}: done after {} plans; {} rejected samples", name, plans_written, rejected.total());
    spdlog::info("{}: samples sent: {}", name, dds::describe_samples_sent());
    if (from_cameras) {
      spdlog::info("{}: actor fixes: {}", name, describe(fusion.counts()));
    }
    for (const auto& [kind, count] : rejected.counts()) {
      spdlog::warn("{}: rejected {} x {} (first: {})", name, count, kind, rejected.examples().at(kind));
    }
    if (!report_file.empty()) {
      std::ofstream out(report_file);
      out << nlohmann::json{{"planner", name},
                            {"first_mission_wall", first_mission_wall ? nlohmann::json(*first_mission_wall) : nlohmann::json()},
                            {"refine", scenario.planner.refine},
                            {"planning_ms", planning_ms},
                            {"plan_cost", plan_costs},
                            {"refine_rounds", refine_rounds}};
      if (!out) spdlog::warn("{}: could not write its report to {}", name, report_file);
    }
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", name, e.what());
    return 1;
  }
}
