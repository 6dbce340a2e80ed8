// cinemesh-hil: the HIL bench as a process: the hardware and the world, never the
// conductor. It serves one emulated Bebop 2 per drone on loopback (discovery port
// --port-base + i), offers simulated time (the clock over DDS; in lock-step it advances
// only when the master and every drone answered the tick), and watches the mission the
// stack runs: the actor's walk starts when the shoot does (she hears "action"), and the
// run ends when the mission is done. It judges the flight (the master's actor forecasts
// against her true walk too), films the cuts the master's director makes, and writes
// metrics.json (with the mission's log), topdown.png, the camera videos and the film.

#include "cinemesh/common/command_line.hpp"
#include "cinemesh/common/messages.hpp"
#include "cinemesh/common/node_options.hpp"
#include "cinemesh/common/scenario.hpp"
#include "cinemesh/common/tick_source.hpp"
#include "cinemesh/common/topics.hpp"
#include "cinemesh/hil/bench.hpp"
#include "cinemesh/hil/forecast_judge.hpp"
#include "cinemesh/onboard/tracker.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <deque>
#include <fstream>
#include <iostream>
#include <set>
#include <thread>

using namespace cinemesh;

namespace {

// Ctrl-C or SIGTERM: stop at once (landing is the mission's: `cinemesh mission land-all`).
volatile std::sig_atomic_t g_interrupts = 0;

/// The bench ends a run whose mission fell silent (no planner left) once every drone is
/// down for this long [s].
constexpr double kSilentMissionEnd = 10.0;
/// After an operator's pick, the fused track is not judged until it is on whom was picked,
/// or this long [s]: until then it follows whom the cameras took for her before.
constexpr double kPickSettle = 5.0;

}  // namespace

// Outside the try/catch(std::exception) below only the command line's set-up can throw: on a
// programming error or out of memory, where std::terminate is right.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  CommandLine app{"cinemesh-hil: the HIL bench (Bebop 2 emulators, world, actor, cameras, judge) over DDS"};
  NodeOptions node;
  node.add_to(app);
  std::string out = "out/run";
  int port_base = 44500;
  std::string listen = "127.0.0.1";
  bool realtime = false;
  bool video = true;
  double tick_timeout = 5.0;
  app.add_option("--out", out, "Output folder")->capture_default_str();
  app.add_option("--port-base", port_base, "Drone i's emulator listens on LISTEN:(port-base + i)")
      ->check(Check::range(1024, 65000))
      ->capture_default_str();
  app.add_option("--listen", listen, "IPv4 address the emulators listen on (a mesh test's bench address)")
      ->check(Check::ipv4())
      ->capture_default_str();
  auto* realtime_flag = app.add_flag("--realtime", realtime, "Free-running real time (default: lock-step)");
  bool field = false;
  app.add_flag("--field", field,
               "A field rehearsal: hardware and world on the wall clock, no clock published (the nodes keep their own)")
      ->excludes(realtime_flag);
  double pace = 0.0;
  app.add_option("--pace", pace,
                 "Lock-step no faster than this many times real time (1: a watchable flight; 0, the default: as fast as it goes)")
      ->check(Check::range(0.0, 100.0))
      ->excludes(realtime_flag);
  app.add_flag("!--no-video", video, "Do not write the camera videos");
  app.add_option("--tick-timeout", tick_timeout, "Lock-step: wait this long for late answers, then go on [s]")
      ->check(Check::positive_number());
  std::vector<std::string> battery_specs;
  app.add_option("--battery", battery_specs, "Fault (repeatable): drone I's battery starts at P %, as I:P");
  std::vector<int> no_fix;
  app.add_option("--no-fix", no_fix, "Fault (repeatable): drone I's Bebop has no GPS fix")->check(Check::range(0, 15));
  double video_loss = 0.0;
  app.add_option("--video-loss", video_loss, "Fault: every Bebop drops this fraction of its RTP video packets (seeded)")
      ->check(Check::range(0.0, 0.99));
  std::vector<std::string> freeze_specs;
  app.add_option("--freeze-telemetry", freeze_specs,
                 "Fault (repeatable): drone I's Bebop sends no telemetry from T s for D s, as I@T+D");
  app.add_version_flag("cinemesh-hil");
  app.set_example("cinemesh-hil --scenario scenarios/soccer.yaml --drones 3 --domain 7 --field --out out/bench");
  if (const std::optional<int> stop = app.parse(argc, argv)) return *stop;
  std::signal(SIGINT, [](int) { g_interrupts = 1; });
  std::signal(SIGTERM, [](int) { g_interrupts = 1; });
  const auto stopped = [] { return g_interrupts >= 1; };
  try {
    realtime = realtime || field;  // the world runs on the wall clock either way
    node.apply();
    const Scenario scenario = load_scenario(node.scenario);
    const int n = node.drones > 0 ? node.drones : scenario.drones.count;
    const std::vector<Vec3> starts = drone_start_positions(scenario, n);
    const Vec3 actor_start(scenario.actor.start.x(), scenario.actor.start.y(), 0.0);
    std::vector<DroneWindow> freezes;
    for (const std::string& spec : freeze_specs) {
      const std::optional<DroneWindow> window = parse_drone_window(spec);
      if (!window || window->drone >= n) {
        throw std::invalid_argument("--freeze-telemetry " + spec + ": expected I@T+D with I a drone of the " +
                                    std::to_string(n) + ", T >= 0 and D > 0 seconds");
      }
      freezes.push_back(*window);
    }

    std::vector<std::unique_ptr<hil::Airframe>> airframes;
    std::vector<hil::BebopEmulator*> emulators;
    // The Bebops stream at the scenario's frame rate.
    hil::H264EncoderConfig video_config;
    video_config.frame_rate = scenario.camera.frame_rate;
    for (int i = 0; i < n; ++i) {
      hil::BebopLinkConfig link;
      link.address = listen;
      link.discovery_port = static_cast<std::uint16_t>(port_base + i);
      link.paced = !realtime;  // lock-step: acknowledged events move only with the bench's steps
      const Vec3 to_actor = actor_start - starts[static_cast<std::size_t>(i)];
      auto emulator = std::make_unique<hil::BebopEmulator>(hil::bebop_model_for(scenario.drones.dynamics),
                                                           starts[static_cast<std::size_t>(i)],
                                                           std::atan2(to_actor.y(), to_actor.x()), scenario.world.origin, link,
                                                           video_config);
      if (video_loss > 0.0) emulator->set_video_filter(hil::BebopLinkServer::drop_fraction(video_loss, 1000 + static_cast<std::uint64_t>(i)));
      emulators.push_back(emulator.get());
      airframes.push_back(std::move(emulator));
    }
    for (const std::string& spec : battery_specs) {
      const auto colon = spec.find(':');
      int drone = -1;
      double percent = -1.0;
      try {
        std::size_t used_drone = 0, used_percent = 0;
        drone = std::stoi(spec.substr(0, colon), &used_drone);
        percent = std::stod(spec.substr(colon + 1), &used_percent);
        if (colon == std::string::npos || used_drone != colon || used_percent != spec.size() - colon - 1) drone = -1;
      } catch (const std::exception&) {
        drone = -1;
      }
      if (drone < 0 || drone >= n || !(percent >= 0.0 && percent <= 100.0)) {
        throw std::invalid_argument("--battery " + spec + ": expected I:P with I a drone of the " + std::to_string(n) +
                                    " and P a charge in 0..100 %");
      }
      emulators[static_cast<std::size_t>(drone)]->set_battery(percent);
    }
    for (int drone : no_fix) {
      if (drone >= n) throw std::invalid_argument("--no-fix " + std::to_string(drone) + ": not a drone of the " + std::to_string(n));
      emulators[static_cast<std::size_t>(drone)]->set_gps_fix(false);
    }
    hil::BenchConfig config;
    if (video) config.video_dir = out;
    hil::Bench bench(scenario, std::move(airframes), config);

    dds::Topics topics(static_cast<dds_domainid_t>(node.domain), dds::credentials_in(node.keys, "bench"), node.team);
    const dds::Writer<cinemesh_msg_SimClock> clock(topics.participant, topics.clock, topics.clock_qos);
    // The ground truth, for a recording of the flight (no node reads it).
    const dds::Writer<cinemesh_msg_BenchTruth> truth(topics.participant, topics.truth, topics.truth_qos);
    std::vector<cinemesh_msg_Vector3> true_positions(static_cast<std::size_t>(n));
    // The cuts of the stack's director (the strongest planner's), which the film follows.
    const dds::Reader<cinemesh_msg_DirectorCut> cuts(topics.participant, topics.cut, topics.cut_qos);
    std::map<std::uint32_t, msg::DirectorCut> pending_cuts;  // taken, not yet filmed, by counter
    std::uint32_t filmed_cut = 0;  // the newest cut filmed
    std::uint32_t master_cut = 0;  // the newest cut the master answered with
    std::uint64_t cuts_received = 0;
    const dds::Reader<cinemesh_msg_TickDone> answers(topics.participant, topics.tick_done, topics.tick_qos);
    dds::Qos every_drone(topics.trajectory_qos);
    every_drone.partition(dds::kEveryDronePartition);
    const dds::Reader<cinemesh_msg_ExpectedTrajectory> trajectories(topics.participant, topics.trajectory, every_drone);
    dds::WriterPartitions trajectory_writers;
    // Each drone's sightings of her (one per camera frame), judged against the truth of its newest frame.
    dds::Qos sightings_qos(topics.observation_qos);
    sightings_qos.partition(dds::kEveryDronePartition);
    const dds::Reader<cinemesh_msg_ActorObservation> sightings(topics.participant, topics.observation, sightings_qos);
    dds::WriterPartitions sighting_writers;
    hil::SightingJudge sighting_judge;
    std::map<int, double> sighting_frames;  // the frame stamp each drone's last judged sighting was of
    // The truth at each recent tick (bench time, each camera's newest frame, the middle of
    // whom the cameras are judged on: her, or whom the operator picked): a sighting is
    // judged against its own tick's, whenever it arrives (lock-step stays exact).
    struct TickTruth {
      double t;
      std::vector<hil::FrameTruth> frames;
      Vec3 judged;
    };
    std::deque<TickTruth> recent_truth;
    std::vector<msg::ActorObservation> pending_sightings;  // taken, their tick's truth not yet recorded
    // The master's actor forecasts, judged against her true walk (the strongest planner's, as the drones take them).
    dds::Qos forecast_qos(topics.actor_qos);
    forecast_qos.keep_last(8);
    const dds::Reader<cinemesh_msg_ActorForecast> forecasts(topics.participant, topics.actor, forecast_qos);
    hil::ForecastJudge judge;
    // The mission as the stack runs it (the strongest planner's): watched, never decided here.
    const dds::Reader<cinemesh_msg_MissionState> missions(topics.participant, topics.mission, topics.mission_qos);
    std::map<std::uint32_t, msg::MissionState> mission_by_counter;
    MissionPhase mission_phase = MissionPhase::Preflight;
    std::optional<int> mission_planner;
    nlohmann::json mission_phases = nlohmann::json::array(), mission_commands = nlohmann::json::array();
    nlohmann::json mission_planners = nlohmann::json::array();  // who wrote the mission, from when (the bench's clock)
    std::set<std::uint32_t> commands_logged;
    double mission_heard_at = 0.0;  // when a new mission state last came
    std::uint32_t mission_seen = 0;  // the newest mission counter taken
    bool all_landed = false;
    std::uint32_t master_mission = 0;  // the newest mission counter the master answered with
    std::uint32_t master_forecast = 0;  // and forecast counter
    double shoot = 0.0;                // the mission's length of shoot [s], for the progress line
    std::optional<std::string> actor_source;  // "cameras" or "script", from the first forecast
    std::uint32_t judged_counter = 0;
    Vec3 actor_at_last_tick = bench.actor().position;  // where she was at the previous tick's clock
    std::vector<Vec3> bystanders_at_last_tick = bench.bystanders();
    // Whom the stack should follow is the bench's judged person (the operator's last pick):
    // since when, and whether the fused track has reached them.
    double wanted_since = -1e9;
    bool wanted_followed = true;
    std::uint32_t selection_seen = 0;
    bool fused_on_another = false;  // the fused track was on someone else at the last judged forecast
    nlohmann::json selections = nlohmann::json::array();  // each pick: whom, and how soon the fused track was on them
    bool shooting_at_last_tick = false;
    std::map<std::uint32_t, msg::TimedPoints> forecast_by_counter;
    dds::WaitSet waitset(topics.participant);
    waitset.attach(answers);
    std::cout << "bench ready: " << n << " emulators on " << listen << ":" << port_base << ".." << port_base + n - 1
              << ", domain " << node.domain << std::endl;

    const double dt = 0.02;  // the onboard tick
    // The stack's clock against the bench's: in a field rehearsal the nodes keep the mission
    // clock (the wall's), which the bench's time (0 at its start) is offset from.
    const double stack_offset = field ? mission_time() : 0.0;
    const auto stack_time = [&] { return bench.time() + stack_offset; };
    const int physics_per_tick = static_cast<int>(std::lround(dt / config.physics_dt));
    std::set<int> expected;
    for (int i = 0; i < n; ++i) expected.insert(i);
    expected.insert(dds::kMasterTickId);
    std::map<int, Trajectory> references;
    // The lock-step data barrier: samples each node had written at its last answer ([0] master, [1 + i] drone i).
    std::vector<std::uint32_t> published(static_cast<std::size_t>(n) + 1, 0);
    std::vector<std::uint32_t> sent(static_cast<std::size_t>(n), 0);  // each emulator's own datagrams so far
    std::vector<std::uint32_t> state_ticks(static_cast<std::size_t>(n), 0);  // each drone's newest state: its tick + 1
    // The datagrams each drone said it had sent its Bebop, and those that never came.
    std::vector<std::uint64_t> link_sent(static_cast<std::size_t>(n), 0), controller_lost(static_cast<std::size_t>(n), 0);
    std::map<int, std::uint32_t> reference_counters;
    std::uint64_t late_ticks = 0;
    // A node silent for 3 ticks in a row is lost: the flight goes on without it (the
    // others' failsafes and planners deal with its absence) until it answers again.
    std::map<int, int> missed;
    nlohmann::json lost_nodes = nlohmann::json::array();
    const auto node_name = [](int id) { return id == dds::kMasterTickId ? std::string("master") : "drone " + std::to_string(id); };
    std::map<int, std::uint64_t> lost;  // lost node -> the tick it was lost at
    // While a drone is lost, lock-step runs no faster than the wall clock: what brings it
    // back (its link, DDS's discovery and heartbeats) takes wall time, which a bench racing
    // on without it would turn into any number of simulated seconds. (A lost master is
    // replaced by a standby, not waited for: the bench does not slow down for it.)
    // --pace F holds lock-step to F times the wall clock throughout.
    struct Pace {
      std::chrono::steady_clock::time_point wall;  // when this pace began
      double time = 0.0;                           // the bench's clock then
      double speed = 0.0;                          // x real time; 0: not paced
    };
    Pace paced{std::chrono::steady_clock::now(), 0.0, 0.0};
    const auto wall_start = std::chrono::steady_clock::now();
    double next_progress = 1.0;
    for (std::uint64_t tick = 0; !stopped(); ++tick) {
      for (const DroneWindow& freeze : freezes) {
        const bool frozen = bench.time() >= freeze.from && bench.time() < freeze.from + freeze.duration;
        if (frozen == emulators[static_cast<std::size_t>(freeze.drone)]->telemetry_frozen()) continue;
        emulators[static_cast<std::size_t>(freeze.drone)]->freeze_telemetry(frozen);
        spdlog::warn("bench: t {:.2f} s: drone {}'s telemetry {}", bench.time(), freeze.drone, frozen ? "frozen" : "flows again");
      }
      cinemesh_msg_SimClock now{tick, bench.time(), dt, false, master_mission, master_forecast, {}, {}, {}};
      now.states._buffer = state_ticks.data();
      now.states._length = now.states._maximum = static_cast<std::uint32_t>(state_ticks.size());
      now.published._buffer = published.data();
      now.published._length = now.published._maximum = static_cast<std::uint32_t>(published.size());
      for (int i = 0; i < n; ++i) {
        sent[static_cast<std::size_t>(i)] =
            static_cast<std::uint32_t>(emulators[static_cast<std::size_t>(i)]->datagrams_sent());
      }
      now.sent._buffer = sent.data();
      now.sent._length = now.sent._maximum = static_cast<std::uint32_t>(sent.size());
      if (!field) clock.write(now);
      cinemesh_msg_BenchTruth seen{};
      seen.stamp = bench.time();
      const Vec3 her = bench.actor().position;
      seen.actor = {her.x(), her.y(), her.z()};
      for (int i = 0; i < n; ++i) {
        const Vec3 p = bench.airframe(i).state().position;
        true_positions[static_cast<std::size_t>(i)] = {p.x(), p.y(), p.z()};
      }
      seen.drones._buffer = true_positions.data();
      seen.drones._length = seen.drones._maximum = static_cast<std::uint32_t>(true_positions.size());
      truth.write(seen);
      // Lock-step: wait for every answer to this tick (the first tick also waits for the nodes to start).
      std::set<int> answered;
      const auto deadline = std::chrono::steady_clock::now() +
                            std::chrono::duration<double>(tick == 0 ? 60.0 : tick_timeout);
      auto resend = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
      while (!realtime && answered.size() < expected.size() && !stopped()) {
        if (std::chrono::steady_clock::now() > deadline) {
          ++late_ticks;
          spdlog::warn("bench: tick {}: {} of {} answers, going on", tick, answered.size(), expected.size());
          for (int id : std::set<int>(expected)) {
            if (answered.count(id) != 0) continue;
            published[static_cast<std::size_t>(id) + 1] = dds::kLateNode;  // nobody waits for its samples
            if (++missed[id] < 3) continue;
            spdlog::error("bench: t {:.2f} s: {} lost (3 ticks without an answer): going on without it", bench.time(),
                          node_name(id));
            expected.erase(id);
            lost[id] = tick;
            published[static_cast<std::size_t>(id) + 1] = dds::kLostNode;
            lost_nodes.push_back({{"node", node_name(id)}, {"at_s", bench.time()}});
          }
          break;
        }
        waitset.wait(std::chrono::milliseconds(20));
        answers.take([&](const cinemesh_msg_TickDone& m) {
          // A lost node that answers any tick after its loss is back (it heard the bench
          // again): wait for it from now on. It cannot be asked to hit the current tick,
          // which a bench running without it may leave in a fraction of a millisecond.
          if (const auto was_lost = lost.find(m.drone); was_lost != lost.end() && m.tick > was_lost->second) {
            lost.erase(was_lost);
            missed[m.drone] = 0;
            spdlog::warn("bench: t {:.2f} s: {} answers again", bench.time(), node_name(m.drone));
            expected.insert(m.drone);
            for (auto& entry : lost_nodes) {
              if (entry["node"] == node_name(m.drone) && !entry.contains("back_at_s")) entry["back_at_s"] = bench.time();
            }
          }
          if (m.tick != tick) return;
          if (expected.count(m.drone) == 0) return;
          answered.insert(m.drone);
          missed[m.drone] = 0;
          published[static_cast<std::size_t>(m.drone) + 1] = m.published;
          if (m.drone == dds::kMasterTickId) {
            master_mission = m.mission;
            master_forecast = m.forecast;
            master_cut = m.cut;
          }
          if (m.drone >= 0 && m.drone < n) {
            link_sent[static_cast<std::size_t>(m.drone)] = m.link_sent;
            state_ticks[static_cast<std::size_t>(m.drone)] = m.state;
          }
        });
        if (std::chrono::steady_clock::now() > resend) {  // a node that joined late gets the tick again
          if (!field) clock.write(now);
          resend = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
        }
      }
      if (expected.empty()) {
        spdlog::error("bench: every node is lost: ending the run");
        break;
      }
      // The drones' trajectories of this tick (the tracking references), up to what they said they wrote.
      const auto take_trajectories = [&] {
        trajectories.take_from([&](const cinemesh_msg_ExpectedTrajectory& m, dds_instance_handle_t writer) {
          std::string why;
          if (!dds::from_drone_partition(m.drone, trajectory_writers, trajectories.get(), writer, why)) {
            spdlog::warn("bench: trajectory rejected: {}", why);
          } else if (auto t = msg::accept(m, stack_time(), msg::Limits{}, why)) {
            reference_counters[t->id] = std::max(reference_counters[t->id], t->counter);
            references.insert_or_assign(t->id, Trajectory(t->stamp, t->dt, t->points));
          }
        });
      };
      const auto have_trajectories = [&] {
        for (int i = 0; i < n; ++i) {
          const std::uint32_t wanted = published[static_cast<std::size_t>(i) + 1];
          if (dds::barrier_waits_for(wanted) && reference_counters[i] < wanted) return false;
        }
        return true;
      };
      // The master's forecast of its last answer: planned on the previous tick's clock.
      const auto take_forecasts = [&] {
        forecasts.take([&](const cinemesh_msg_ActorForecast& m) {
          std::string why;
          if (auto f = msg::accept(m, stack_time(), msg::Limits{}, why); f && f->id == -1) {
            forecast_by_counter.insert_or_assign(f->counter, *f);
            while (forecast_by_counter.size() > 16) forecast_by_counter.erase(forecast_by_counter.begin());
          }
        });
      };
      // The mission state the master wrote before its last answer (lock-step), else the newest.
      const auto take_missions = [&] {
        missions.take([&](const cinemesh_msg_MissionState& m) {
          std::string why;
          std::optional<msg::MissionState> state = msg::accept(m, why);
          if (!state) return spdlog::warn("bench: mission state rejected: {}", why);
          const std::uint32_t key = state->counter;
          mission_by_counter.insert_or_assign(key, std::move(*state));
          while (mission_by_counter.size() > 16) mission_by_counter.erase(mission_by_counter.begin());
        });
      };
      const bool master_in_barrier = answered.count(dds::kMasterTickId) != 0;
      const bool master_in = master_in_barrier && master_mission != 0;
      const auto have_mission = [&] { return !master_in || mission_by_counter.count(master_mission) != 0; };
      const std::uint32_t master_wrote = master_forecast;
      const bool new_forecast = master_in_barrier && master_wrote > judged_counter;
      const auto have_forecast = [&] { return !new_forecast || forecast_by_counter.count(master_wrote) != 0; };
      // The director's cuts: lock-step films the one the master wrote before its answer on this very tick.
      const auto take_cuts = [&] {
        cuts.take([&](const cinemesh_msg_DirectorCut& m) {
          std::string why;
          const std::optional<msg::DirectorCut> cut = msg::accept(m, msg::Limits{.max_drones = n}, why);
          if (!cut) return spdlog::warn("bench: director's cut rejected: {}", why);
          if (cut->counter > filmed_cut) pending_cuts.insert_or_assign(cut->counter, *cut);
        });
      };
      const auto have_cut = [&] { return !master_in_barrier || master_cut <= filmed_cut || pending_cuts.count(master_cut) != 0; };
      take_trajectories();
      take_forecasts();
      take_missions();
      take_cuts();
      sightings.take_from([&](const cinemesh_msg_ActorObservation& m, dds_instance_handle_t writer) {
        std::string why;
        if (!dds::from_drone_partition(m.drone, sighting_writers, sightings.get(), writer, why)) return;
        const auto o = msg::accept(m, stack_time(), msg::Limits{}, why);
        if (!o || o->frame_stamp < 0.0 || o->drone >= n) return;
        auto [last, first] = sighting_frames.try_emplace(o->drone, -1.0);
        if (!first && o->frame_stamp <= last->second) return;  // the same frame's sighting, sent again
        last->second = o->frame_stamp;
        pending_sightings.push_back(*o);
      });
      const auto data_deadline = std::chrono::steady_clock::now() + dds::kBarrierTimeout;
      while (!realtime && (!have_trajectories() || !have_forecast() || !have_mission() || !have_cut()) &&
             std::chrono::steady_clock::now() < data_deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        take_trajectories();
        take_forecasts();
        take_missions();
        take_cuts();
      }
      // The film follows the director: its cuts before the mission's change (the shoot's
      // first cut opens the film, its last closes it).
      for (const auto& [counter, c] : pending_cuts) {
        const std::optional<int> camera = c.camera >= 0 ? std::optional<int>(c.camera) : std::nullopt;
        bench.direct(CutEvent{c.stamp - stack_offset, camera, c.score, shot_type(c.shot_type), cut_reason(c.reason).value_or(CutReason::None),
                              c.ended_score, c.ended_pinned});
        filmed_cut = counter;
        ++cuts_received;
      }
      pending_cuts.clear();
      // What the mission decided: the actor walks from the shoot's start; its log goes into metrics.json.
      if (!mission_by_counter.empty()) {
        const auto chosen = master_in && mission_by_counter.count(master_mission) != 0 ? mission_by_counter.find(master_mission)
                                                                                        : std::prev(mission_by_counter.end());
        const msg::MissionState& state = chosen->second;
        if (chosen->first > mission_seen) mission_heard_at = bench.time();
        mission_seen = std::max(mission_seen, chosen->first);
        shoot = state.shoot_duration;
        if (state.phase != mission_phase || mission_planner != state.planner) {
          if (state.phase != mission_phase) {
            spdlog::info("bench: t {:.2f} s: mission {} (decided by {}: {})", bench.time(), to_string(state.phase),
                         msg::planner_name(state.phase_decided_by), state.phase_reason);
            mission_phases.push_back({{"phase", to_string(state.phase)},
                                      {"at_s", state.phase_start - stack_offset},
                                      {"decided_by", msg::planner_name(state.phase_decided_by)},
                                      {"reason", state.phase_reason}});
          }
          if (mission_planner != state.planner) {
            mission_planners.push_back({{"planner", msg::planner_name(state.planner)}, {"at_s", bench.time()}});
          }
          mission_phase = state.phase;
          mission_planner = state.planner;
        }
        for (const msg::MissionRecord& r : state.commands) {
          if (!commands_logged.insert(r.id).second) continue;
          mission_commands.push_back({{"command", to_string(r.command)},
                                      {"drone", r.drone},
                                      {"sender", r.sender},
                                      {"at_s", r.stamp - stack_offset},
                                      {"accepted", r.accepted},
                                      {"outcome", r.outcome}});
        }
        // The operator picked someone in a drone's image: whom the click is on, from the truth; the
        // stack's actor is that person from now on.
        if (const ActorSelection& picked = state.selection; picked.number > selection_seen) {
          selection_seen = picked.number;
          std::vector<hil::PersonInScene> people{{bench.actor().position, scenario.actor.height}};
          const std::vector<Vec3> others = bench.bystanders();
          for (std::size_t b = 0; b < others.size(); ++b) people.push_back({others[b], scenario.bystanders[b].height});
          // Nobody under the click: people.size().
          const std::size_t whom =
              picked.drone < n
                  ? hil::person_clicked(config.camera, bench.camera_pose(picked.drone), people, cv::Point2d(picked.x, picked.y))
                        .value_or(people.size())
                  : people.size();
          const std::string name = whom == people.size() ? "nobody" : whom == 0 ? "actor" : fmt::format("bystander {}", whom - 1);
          spdlog::info("bench: t {:.2f} s: the operator picked {} in drone {}'s camera at ({:.0f}, {:.0f})", bench.time(), name,
                       picked.drone, picked.x, picked.y);
          selections.push_back({{"at_s", bench.time()}, {"drone", picked.drone}, {"x", picked.x}, {"y", picked.y},
                                {"picked", name}, {"followed_after_s", nullptr}});
          if (whom < people.size()) {
            bench.judge_person(whom);
            wanted_since = bench.time();
            wanted_followed = false;
          }
        }
        if (mission_phase == MissionPhase::Shoot) bench.start_shoot();
        if (mission_phase != MissionPhase::Shoot && mission_phase != MissionPhase::Hold) bench.stop_shoot();
      }
      const auto all_drones = [&](auto test) {
        for (int i = 0; i < n; ++i) {
          if (!test(bench.airframe(i).state().flying_state)) return false;
        }
        return true;
      };
      all_landed = all_drones([](arsdk::FlyingState s) { return s == arsdk::FlyingState::Landed; });
      if (mission_phase == MissionPhase::Done) break;
      if (bench.time() - mission_heard_at > kSilentMissionEnd) {
        if (all_drones([](arsdk::FlyingState s) { return s == arsdk::FlyingState::Landed || s == arsdk::FlyingState::Emergency; })) {
          spdlog::error("bench: t {:.2f} s: no mission for {:.0f} s and every drone down: ending the run", bench.time(),
                        kSilentMissionEnd);
          break;
        }
      }
      // Lock-step: the forecast the master wrote before its last answer; real time: the newest.
      const auto judged = realtime ? (forecast_by_counter.empty() || forecast_by_counter.rbegin()->first <= judged_counter
                                          ? forecast_by_counter.end()
                                          : std::prev(forecast_by_counter.end()))
                                   : (new_forecast ? forecast_by_counter.find(master_wrote) : forecast_by_counter.end());
      if (judged != forecast_by_counter.end()) {
        const msg::TimedPoints& f = judged->second;
        judged_counter = judged->first;
        if (!actor_source) actor_source = f.seen_by < 0 ? "script" : "cameras";
        const std::size_t ahead = static_cast<std::size_t>(std::lround(hil::kJudgedForecastAhead / f.dt));
        // The person the stack should follow (whom the operator picked last), and everyone else.
        std::vector<Vec3> everyone{actor_at_last_tick};
        everyone.insert(everyone.end(), bystanders_at_last_tick.begin(), bystanders_at_last_tick.end());
        const Vec3 wanted = everyone[bench.judged_person()];
        everyone.erase(everyone.begin() + static_cast<std::ptrdiff_t>(bench.judged_person()));
        if (!wanted_followed && (f.points.front() - wanted).head<2>().norm() < hil::kFollowedSomeoneElse) {
          wanted_followed = true;
          if (!selections.empty()) selections.back()["followed_after_s"] = bench.time() - wanted_since;
        }
        // Just after a pick the track is still on whom the cameras took for her before: not judged.
        const bool settling = !wanted_followed && bench.time() - wanted_since < kPickSettle;
        if (f.seen_by >= 0 && shooting_at_last_tick && ahead < f.points.size() && !settling) {
          const bool on_another = judge.add(f.stamp - stack_offset, f.points.front(), f.seen_by, f.points[ahead], wanted, everyone);
          // The crew hears when the fused track goes to someone else, and when it comes back.
          if (on_another != fused_on_another) {
            fused_on_another = on_another;
            spdlog::log(on_another ? spdlog::level::warn : spdlog::level::info, "bench: t {:.2f} s: the fused track {}", bench.time(),
                        on_another ? fmt::format("follows someone else ({:.1f} m from whom it should)",
                                                 (f.points.front() - wanted).head<2>().norm())
                                   : std::string("is back on whom it should follow"));
          }
        }
      }
      actor_at_last_tick = bench.actor().position;
      if (bench.shooting()) recent_truth.push_back({bench.time(), bench.frame_truth(), bench.judged_position()});
      while (recent_truth.size() > 250) recent_truth.pop_front();  // 5 s of ticks
      // Each sighting against its own tick's truth, once that is recorded (this very tick's comes last).
      std::erase_if(pending_sightings, [&](const msg::ActorObservation& o) {
        const double at = o.frame_stamp - stack_offset;
        if (!recent_truth.empty() && at > recent_truth.back().t + 1e-6) return false;  // its tick is yet to come
        const auto then = std::find_if(recent_truth.begin(), recent_truth.end(), [&](const TickTruth& r) { return std::abs(r.t - at) < 1e-6; });
        // Just after a pick a camera may still be on whom it took for her before: not judged.
        const bool settling = at >= wanted_since && at < wanted_since + kPickSettle;
        if (then != recent_truth.end() && static_cast<std::size_t>(o.drone) < then->frames.size() && !settling) {
          sighting_judge.add(o.drone, o.seen, o.ray, then->judged, then->frames[static_cast<std::size_t>(o.drone)].actor_visible);
        }
        return true;
      });
      bystanders_at_last_tick = bench.bystanders();
      shooting_at_last_tick = bench.shooting();
      // This tick's PCMDs: every datagram each drone says it sent its Bebop (one can lag
      // its answer on a busy machine); those lost on the way are waited for once.
      for (int i = 0; i < n; ++i) {
        hil::BebopLinkServer& link = emulators[static_cast<std::size_t>(i)]->link();
        if (realtime) {
          link.drain();
        } else {
          dds::take_in_link(link_sent[static_cast<std::size_t>(i)], controller_lost[static_cast<std::size_t>(i)],
                            [&] { return link.statistics().controller_datagrams; }, [&] { link.drain(); });
        }
      }
      for (int i = 0; i < n; ++i) {
        const auto found = references.find(i);
        bench.set_reference(i, found != references.end() && mission_phase == MissionPhase::Shoot
                                   ? std::optional<Vec3>(found->second.position(stack_time()))
                                   : std::nullopt);
      }
      for (int k = 0; k < physics_per_tick; ++k) bench.step();
      // Lock-step's pace [x real time; 0: none]: --pace, and at most real time while a drone is lost.
      const bool drone_lost = lost.upper_bound(dds::kMasterTickId) != lost.end();
      const double speed = drone_lost ? std::min(pace > 0.0 ? pace : 1.0, 1.0) : pace;
      if (realtime) {
        std::this_thread::sleep_until(wall_start + std::chrono::duration<double>(bench.time()));
      } else if (speed <= 0.0) {
        paced.speed = 0.0;
      } else {
        if (paced.speed != speed) paced = Pace{std::chrono::steady_clock::now(), bench.time(), speed};
        std::this_thread::sleep_until(paced.wall + std::chrono::duration<double>((bench.time() - paced.time) / speed));
      }
      if (bench.time() >= next_progress) {
        const hil::BenchMetrics m = bench.metrics();
        std::cout << fmt::format("t {:6.1f} s  {:<8} shoot {:5.1f}/{:.1f} s  in frame {:5.1f}%  collisions {}  {:4.1f}x",
                                 bench.time(), to_string(mission_phase), bench.script_time(), shoot,
                                 m.actor_in_frame_pct, m.collisions.size(), m.sim_speed)
                  << std::endl;
        next_progress += 1.0;
      }
    }
    // Tell everyone it is over, a few times (a node may be between waits).
    for (int k = 0; k < 5 && !field; ++k) {
      clock.write(cinemesh_msg_SimClock{1000000000ULL + static_cast<unsigned long long>(k), bench.time(), dt, true,
                                        master_mission, master_forecast, {}, {}, {}});
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    bench.write_outputs(out);
    nlohmann::json metrics = hil::to_json(bench.metrics());
    metrics["drones"] = n;
    metrics["scenario"] = scenario.name;
    metrics["mode"] = field ? "field" : realtime ? "realtime" : "lockstep";
    metrics["stack_clock_offset_s"] = stack_offset;  // the nodes' clock minus the bench's (a field rehearsal's)
    metrics["late_ticks"] = late_ticks;
    metrics["all_landed"] = all_landed;
    metrics["lost_nodes"] = lost_nodes;
    metrics["actor_source"] = actor_source.value_or("none");
    metrics["cuts_received"] = cuts_received;
    bool operator_land_all = false;
    for (const auto& c : mission_commands) operator_land_all = operator_land_all || (c["command"] == "land-all" && c["accepted"] == true);
    metrics["operator_land_all"] = operator_land_all;
    metrics["mission"] = {{"phases", mission_phases}, {"commands", mission_commands}, {"planners", mission_planners}};
    if (actor_source == "cameras") {
      const hil::PerceptionFigures figures = judge.figures();
      metrics["actor_position_rms_m"] = figures.actor_position_rms_m;
      metrics["forecast_2s_error_m"] = figures.forecast_2s_error_m;
      metrics["forecast_2s_rms_m"] = figures.forecast_2s_rms_m;
      metrics["forecasts_judged"] = figures.judged;
      metrics["actor_identity_switches"] = figures.identity_switches;
      metrics["selections"] = selections;
      // Each camera's sightings against the truth: how often the ray was on her, and she missed.
      const auto& per_camera = sighting_judge.per_camera();
      for (std::size_t i = 0; i < per_camera.size() && i < metrics["per_camera"].size(); ++i) {
        metrics["per_camera"][i]["detection_precision"] = per_camera[i].precision();
        metrics["per_camera"][i]["detection_recall"] = per_camera[i].recall();
        metrics["per_camera"][i]["sightings_judged"] =
            per_camera[i].true_positives + per_camera[i].false_positives + per_camera[i].false_negatives;
      }
    }
    std::ofstream(std::filesystem::path(out) / "metrics.json") << metrics.dump(2) << "\n";
    spdlog::info("bench: done at t {:.2f} s; {} late ticks; wrote {}", bench.time(), late_ticks, out);
    // Its last clock and truth reach every reader (the recorder's too) before the writers go.
    if (!(clock.wait_for_acks(std::chrono::milliseconds(500)) && truth.wait_for_acks(std::chrono::milliseconds(500)))) {
      spdlog::warn("bench: some of its last samples were not acknowledged by every reader");
    }
    spdlog::info("bench: samples sent: {}", dds::describe_samples_sent());
    if (expected.empty()) return 4;
    return g_interrupts > 0 ? 130 : 0;
  } catch (const std::exception& e) {
    spdlog::error("bench: {}", e.what());
    return 1;
  }
}
