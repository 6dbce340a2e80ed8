// cinemesh-ground: the ground station. It joins the DDS network like any node, keeps
// the newest of everything the team publishes (ground::Console) and serves the web
// console on --listen (127.0.0.1 only unless told otherwise): the map, every camera,
// the live cut, each drone's flying and failsafe state, the mission and its preflight,
// the key figures. The operator's changes (cost weights, priors, a pinned camera) go
// out as OperatorSettings to the planners, which apply them and publish what they plan
// with; the operator's mission commands (take-off, shoot, land-all, ...) go out as
// MissionCommands, which the mission controller carries out or refuses. Every change,
// every command's outcome and every refused request is logged. A recording replayed onto
// its domain (`cinemesh replay`) shows as a flight, with a replay bar that pauses it,
// steps it and changes its rate (ReplayControl).

#include "cinemesh/common/command_line.hpp"
#include "cinemesh/common/messages.hpp"
#include "cinemesh/common/node_options.hpp"
#include "cinemesh/common/planner_watch.hpp"
#include "cinemesh/common/scenario.hpp"
#include "cinemesh/common/topics.hpp"
#include "cinemesh/ground/console.hpp"
#include "cinemesh/ground/http_server.hpp"
#include "cinemesh/ground/requests.hpp"
#include "cinemesh/ground/web_assets.hpp"
#include "cinemesh/master/director.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <csignal>
#include <cstring>
#include <random>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>

using namespace cinemesh;

namespace {

volatile std::sig_atomic_t g_stop = 0;

/// HOST:PORT, the port in 0..65535 (0: any free one).
std::pair<std::string, int> parse_listen(const std::string& text) {
  const auto colon = text.rfind(':');
  const std::string port = colon == std::string::npos ? "" : text.substr(colon + 1);
  if (colon == std::string::npos || colon == 0 || port.empty() || port.size() > 5 ||
      port.find_first_not_of("0123456789") != std::string::npos || std::stoi(port) > 65535) {
    throw std::invalid_argument("--listen " + text + ": expected HOST:PORT, e.g. 127.0.0.1:8080");
  }
  return {text.substr(0, colon), std::stoi(port)};
}

/// A JSON answer; text from the request (a path, a field name) may be any bytes:
/// invalid UTF-8 is replaced, never thrown on.
ground::HttpResponse json_response(int status, const nlohmann::json& body) {
  return {status, "application/json", body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), {}};
}

/// N of "/api/camera/N.jpg" (one or two digits).
std::optional<int> camera_in_path(const std::string& path) {
  const std::string prefix = "/api/camera/", suffix = ".jpg";
  if (path.size() <= prefix.size() + suffix.size() || path.rfind(prefix, 0) != 0 ||
      path.compare(path.size() - suffix.size(), suffix.size(), suffix) != 0) {
    return std::nullopt;
  }
  const std::string digits = path.substr(prefix.size(), path.size() - prefix.size() - suffix.size());
  if (digits.size() > 2 || digits.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  return std::stoi(digits);
}

/// Control characters of @p text (a request's words) as '?': one log line per entry.
std::string printable(std::string text) {
  for (char& c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  return text;
}

/// Logs what the console's server refused since the last time, at most every 5 s:
/// a flood shows as one line, not one per connection.
class ConnectionReport {
 public:
  explicit ConnectionReport(const ground::HttpLimits& limits) : limits_(limits) {}
  void update(const ground::HttpCounts& now) {
    const bool news = now.closed_for_room != last_.closed_for_room || now.timed_out != last_.timed_out ||
                      now.bad_requests != last_.bad_requests;
    if (!news || std::chrono::steady_clock::now() < next_) return;
    spdlog::warn("ground: console connections so far: {} accepted, {} closed to make room (at most {} per address, {} in all), "
                 "{} timed out (a request within {} ms), {} bad requests",
                 now.accepted, now.closed_for_room, limits_.max_per_client, limits_.max_connections, now.timed_out,
                 limits_.request_deadline.count(), now.bad_requests);
    last_ = now;
    next_ = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  }

 private:
  ground::HttpLimits limits_;
  ground::HttpCounts last_;
  std::chrono::steady_clock::time_point next_;
};

/// A name --allow-host takes: a DNS name or an IPv4 address (letters, digits, '.', '-'),
/// or an IPv6 address in brackets.
std::string check_host_name(const std::string& name) {
  const bool bracketed = name.size() > 2 && name.front() == '[' && name.back() == ']' &&
                         name.find_first_not_of("0123456789abcdefABCDEF:.", 1) == name.size() - 1;
  const bool plain = !name.empty() && name.size() <= 253 &&
                     name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789.-") == std::string::npos;
  return bracketed || plain ? std::string() : "a host name (letters, digits, '.', '-'; no port) or an IPv6 address in brackets";
}

}  // namespace

// Outside the try/catch(std::exception) below only the command line's set-up can throw: on a
// programming error or out of memory, where std::terminate is right.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  CommandLine app{"cinemesh-ground: the ground station's web console, over DDS"};
  NodeOptions node;
  node.add_to(app);
  std::string listen = "127.0.0.1:8080";
  std::string operator_name = "operator";
  bool stay = false;
  std::vector<std::string> allowed_hosts;
  app.add_option("--listen", listen, "Serve the console on HOST:PORT (port 0: any free one)")->capture_default_str();
  app.add_option("--operator", operator_name, "The operator's name in the planners' logs")
      ->check([](const std::string& name) {
        const bool printable = std::all_of(name.begin(), name.end(), [](char c) { return c >= 0x20 && c <= 0x7e; });
        return !name.empty() && name.size() <= 32 && printable ? std::string() : std::string("1..32 printable ASCII characters");
      })
      ->capture_default_str();
  app.add_option("--allow-host", allowed_hosts,
                 "Another name the console answers to, e.g. a DNS name of this machine (repeatable; the --listen address "
                 "always, every address of this machine when it listens on 0.0.0.0, localhost on a loopback address)")
      ->check(check_host_name);
  app.add_flag("--stay", stay, "Keep serving after the flight has ended (until interrupted)");
  app.add_version_flag("cinemesh-ground");
  app.set_example("cinemesh-ground --scenario scenarios/soccer.yaml --domain 7 --listen 0.0.0.0:8080 --operator ana");
  if (const std::optional<int> stop = app.parse(argc, argv)) return *stop;
  std::signal(SIGINT, [](int) { g_stop = 1; });
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  try {
    const auto [host, port] = parse_listen(listen);
    node.apply();
    const Scenario scenario = load_scenario(node.scenario);
    const int n = node.drones > 0 ? node.drones : scenario.drones.count;
    const ground::RequestContext context{n, scenario.planner};
    // The address first: a busy port or a foreign address stops the station before it joins the team.
    ground::HttpLimits http_limits;
    http_limits.max_body_bytes = ground::kMaxRequestBody;
    ground::HttpServer http(host, port, http_limits);
    const std::vector<std::string> hosts = ground::console_hosts(host, http.port(), allowed_hosts);
    dds::Topics topics(static_cast<dds_domainid_t>(node.domain), dds::credentials_in(node.keys, "ground"), node.team);
    dds::Qos every_state(topics.state_qos), every_trajectory(topics.trajectory_qos), every_camera(topics.camera_qos);
    every_state.partition(dds::kEveryDronePartition);
    every_trajectory.partition(dds::kEveryDronePartition);
    every_camera.partition(dds::kEveryDronePartition);
    const dds::Reader<cinemesh_msg_SimClock> clock(topics.participant, topics.clock, topics.clock_qos);
    const dds::Reader<cinemesh_msg_DroneState> states(topics.participant, topics.drone_state, every_state);
    const dds::Reader<cinemesh_msg_Plan> plans(topics.participant, topics.plan, topics.plan_qos);
    const dds::Reader<cinemesh_msg_ActorForecast> forecasts(topics.participant, topics.actor, topics.actor_qos);
    const dds::Reader<cinemesh_msg_ExpectedTrajectory> trajectories(topics.participant, topics.trajectory, every_trajectory);
    const dds::Reader<cinemesh_msg_DirectorCut> cuts(topics.participant, topics.cut, topics.cut_qos);
    const dds::Reader<cinemesh_msg_PlannerSettings> settings(topics.participant, topics.settings, topics.settings_qos);
    const dds::Reader<cinemesh_msg_CameraImage> cameras(topics.participant, topics.camera, every_camera);
    const dds::Writer<cinemesh_msg_OperatorSettings> operator_writer(topics.participant, topics.operator_settings,
                                                                     topics.operator_qos);
    const dds::Reader<cinemesh_msg_MissionState> missions(topics.participant, topics.mission, topics.mission_qos);
    const dds::Writer<cinemesh_msg_MissionCommand> command_writer(topics.participant, topics.mission_command, topics.command_qos);
    // A replay (`cinemesh replay`) runs only on a domain of its own, never a secure team's.
    std::optional<dds::Reader<cinemesh_msg_ReplayStatus>> replays;
    std::optional<dds::Writer<cinemesh_msg_ReplayControl>> replay_writer;
    if (node.keys.empty()) {
      replays.emplace(topics.participant, topics.replay, topics.replay_qos);
      replay_writer.emplace(topics.participant, topics.replay_control, topics.replay_control_qos);
    }
    ground::ReplaySteering steering;  // what the operator last asked the replay for
    std::uint32_t replay_counter = 0;
    std::mt19937 command_ids{std::random_device{}()};
    std::map<std::uint32_t, std::string> commands_sent;  // id -> what, until the mission answers it
    dds::WriterPartitions state_writers, trajectory_writers, camera_writers;

    std::mutex mutex;  // guards console, wanted, counter
    ground::Console console(scenario, n);
    std::optional<ShotSettings> wanted;  // what the operator last asked for (from the planners' settings at first)
    std::uint32_t counter = 0;
    // To the process's log and the console's log panel (the caller holds the mutex).
    const auto log = [&](const std::string& level, const std::string& words) {
      const std::string text = printable(words);
      if (level == "warn") {
        spdlog::warn("ground: {}", text);
      } else {
        spdlog::info("ground: {}", text);
      }
      console.log(msg::wall_seconds(), level, text);
    };

    // The operator's requests: checked, then the whole of the new settings goes out.
    using ground::HttpRequest;
    using ground::HttpResponse;
    const auto operator_request = [&](const HttpRequest& req, const char* what, auto parse) {
      const std::lock_guard lock(mutex);
      if (!wanted) return json_response(503, {{"error", "no planner has published its settings yet: is the master running?"}});
      const ground::RequestResult result = parse(req.body, *wanted);
      if (const auto* error = std::get_if<ground::RequestError>(&result)) {
        log("warn", fmt::format("refused {} from {}: {} ({})", what, req.client, error->message, error->status));
        return json_response(error->status, {{"error", error->message}});
      }
      const ShotSettings& next = std::get<ShotSettings>(result);
      const std::string change = describe_change(*wanted, next);
      if (next != *wanted) {
        wanted = next;
        const msg::OperatorSettings sample{++counter, operator_name, next, msg::wall_seconds()};
        operator_writer.write(msg::to_message(sample));
        log("info", fmt::format("change #{} by {}: {}", counter, operator_name, change));
      }
      return json_response(200, {{"change", counter}, {"changed", change.empty() ? "nothing" : change},
                                 {"settings", ground::settings_json(next)}});
    };
    // The operator's mission commands: checked, then sent; the mission's answer is logged when it comes.
    const auto mission_request = [&](const HttpRequest& req, const char* what, const ground::MissionRequestResult& result) {
      const std::lock_guard lock(mutex);
      if (const auto* error = std::get_if<ground::RequestError>(&result)) {
        log("warn", fmt::format("refused {} from {}: {} ({})", what, req.client, error->message, error->status));
        return json_response(error->status, {{"error", error->message}});
      }
      if (command_writer.matched() == 0) {
        return json_response(503, {{"error", "no planner is listening for mission commands: is the master running?"}});
      }
      const ground::MissionRequest& request = std::get<ground::MissionRequest>(result);
      const std::uint32_t id = std::uniform_int_distribution<std::uint32_t>(1, 0xFFFFFFFEU)(command_ids);
      // A click names the person under it in the image the console showed (the drone's track id), when one is.
      const int person =
          request.command == MissionCommandKind::Select ? console.person_at(request.drone, request.x, request.y).value_or(-1) : -1;
      command_writer.write(msg::to_message(
          msg::MissionCommand{id, request.command, request.drone, operator_name, msg::wall_seconds(), person, request.x, request.y}));
      std::string named = names_a_drone(request.command) ? fmt::format("{} {}", to_string(request.command), request.drone)
                                                        : std::string(to_string(request.command));
      if (request.command == MissionCommandKind::Select) {
        named += fmt::format(" at ({:.0f}, {:.0f}){}", request.x, request.y,
                             person >= 0 ? fmt::format(", person {}", person) : std::string(", nobody's box"));
      }
      commands_sent[id] = named;
      log("info", fmt::format("sent mission command {} (#{}) by {}", named, id, operator_name));
      return json_response(200, {{"sent", named}, {"id", id}});
    };
    // The operator's steering of a replay: checked, then the whole of it goes out.
    const auto replay_request = [&](const HttpRequest& req) {
      const std::lock_guard lock(mutex);
      if (!replay_writer || replay_writer->matched() == 0) {
        return json_response(503, {{"error", "no replay is running on this domain (`cinemesh replay FILE.mcap`)"}});
      }
      const ground::ReplayRequestResult result = ground::replay_request(req.body, steering);
      if (const auto* error = std::get_if<ground::RequestError>(&result)) {
        log("warn", fmt::format("refused replay from {}: {} ({})", req.client, error->message, error->status));
        return json_response(error->status, {{"error", error->message}});
      }
      steering = std::get<ground::ReplaySteering>(result);
      cinemesh_msg_ReplayControl c{};
      c.counter = ++replay_counter;
      c.paused = steering.paused;
      c.step_s = steering.step_s;
      c.rate = steering.rate;
      replay_writer->write(c);
      log("info", fmt::format("replay: {} x{:.2f}{} by {}", steering.paused ? "pause" : "play", steering.rate,
                              steering.step_s > 0.0 ? fmt::format(", step {:.1f} s", steering.step_s) : "", operator_name));
      return json_response(200, {{"paused", steering.paused}, {"rate", steering.rate}, {"step_s", steering.step_s}});
    };
    const auto route = [&](const HttpRequest& req) -> HttpResponse {
      if (req.method == "GET") {
        if (const std::optional<ground::WebAsset> asset = ground::web_asset(req.path == "/" ? "/index.html" : req.path)) {
          return {200, std::string(asset->content_type), std::string(asset->body), {{"Cache-Control", "no-store"}}};
        }
        if (req.path == "/api/world") {
          const std::lock_guard lock(mutex);
          return json_response(200, console.world());
        }
        if (req.path == "/api/state") {
          const std::lock_guard lock(mutex);
          return json_response(200, console.state(msg::wall_seconds()));
        }
        if (const std::optional<int> drone = camera_in_path(req.path)) {
          std::shared_ptr<const std::vector<std::uint8_t>> jpeg;
          {
            const std::lock_guard lock(mutex);
            jpeg = console.camera(*drone);
          }
          if (!jpeg) return json_response(404, {{"error", fmt::format("no image from camera {} yet", *drone)}});
          return {200, "image/jpeg", std::string(jpeg->begin(), jpeg->end()), {{"Cache-Control", "no-store"}}};
        }
      } else if (req.method == "POST") {
        if (req.path == "/api/settings") {
          return operator_request(req, "settings", [&](const std::string& body, const ShotSettings& current) {
            return ground::settings_request(body, current, context);
          });
        }
        if (req.path == "/api/pin") {
          return operator_request(req, "pin", [&](const std::string& body, const ShotSettings& current) {
            return ground::pin_request(body, current, context);
          });
        }
        if (req.path == "/api/land-all") return mission_request(req, "land-all", ground::land_all_request(req.body));
        if (req.path == "/api/replay") return replay_request(req);
        if (req.path == "/api/mission") return mission_request(req, "mission", ground::mission_request(req.body, context));
      }
      const std::string page = req.method == "GET" ? req.path : req.method + " " + req.path;
      return json_response(404, {{"error", "no such page: " + page}});
    };
    // Every request names this console (a page reached through DNS rebinding names
    // its own site); a POST's body is JSON (a cross-site form or no-cors fetch cannot
    // send that without a preflight, which is never answered).
    const auto checked = [&](const HttpRequest& req) -> HttpResponse {
      std::optional<ground::RequestError> refusal = ground::check_host_and_origin(req.header("host"), req.header("origin"), hosts);
      const std::string* type = req.header("content-type");
      if (!refusal && req.method == "POST" && (type == nullptr || type->rfind("application/json", 0) != 0)) {
        refusal = ground::RequestError{415, "a POST's body must be sent as Content-Type: application/json"};
      }
      if (!refusal) return route(req);
      spdlog::warn("ground: refused {} {} from {}: {}", printable(req.method), printable(req.target.substr(0, 64)), req.client,
                   printable(refusal->message));
      return json_response(refusal->status, {{"error", refusal->message}});
    };
    http.start(checked);
    // The handlers use everything above: the server stops before any of it goes.
    const std::unique_ptr<ground::HttpServer, void (*)(ground::HttpServer*)> stop_serving(&http, [](ground::HttpServer* s) { s->stop(); });
    std::cout << fmt::format("ground: console at http://{}:{}/ for {} drones on domain {}", host, http.port(), n, node.domain)
              << std::endl;

    dds::WaitSet waitset(topics.participant);
    waitset.attach(clock);
    waitset.attach(states);
    waitset.attach(plans);
    waitset.attach(forecasts);
    waitset.attach(trajectories);
    waitset.attach(cuts);
    waitset.attach(settings);
    waitset.attach(cameras);
    waitset.attach(missions);
    if (replays) waitset.attach(*replays);
    msg::Limits limits;
    limits.max_age = 10.0;  // the console shows what is late too
    limits.max_future = 5.0;  // the clock may lag the team by a few ticks here
    msg::Rejections rejected;
    ConnectionReport connections(http_limits);
    dds::PlannerWatch planner_watch(topics, node.team);
    bool done = false;
    while (g_stop == 0 && (!done || stay)) {
      waitset.wait(std::chrono::milliseconds(100));
      connections.update(http.counts());
      const std::lock_guard lock(mutex);
      for (const dds::ReportedPlanner& r : planner_watch.poll()) log("warn", r.describe());
      clock.take([&](const cinemesh_msg_SimClock& c) {
        console.on_clock(c.time);
        done = done || c.over;
      });
      missions.take_from([&](const cinemesh_msg_MissionState& m, dds_instance_handle_t writer) {
        if (planner_watch.from_reported(missions.get(), writer)) return rejected.add("mission", "from a reported planner");
        std::string refused;
        const std::optional<msg::MissionState> mission = msg::accept(m, refused);
        if (!mission) return rejected.add("mission", refused);
        for (const msg::MissionRecord& r : mission->commands) {
          const auto sent = commands_sent.find(r.id);
          if (sent == commands_sent.end()) continue;
          log(r.accepted ? "info" : "warn", fmt::format("mission command {} (#{}) {} by {}: {}", sent->second, r.id,
                                                        r.accepted ? "carried out" : "refused", msg::planner_name(mission->planner),
                                                        r.outcome));
          commands_sent.erase(sent);
        }
        console.on_mission(*mission);
        done = done || mission->phase == MissionPhase::Done;
      });
      if (replays) {
        replays->take([&](const cinemesh_msg_ReplayStatus& r) {
          const bool sane = std::isfinite(r.length_s) && r.length_s >= 0.0 && std::isfinite(r.position_s) && r.position_s >= 0.0 &&
                            r.position_s <= r.length_s + 1e-6 && r.rate >= 0.1 && r.rate <= 20.0;
          if (!sane) return rejected.add("replay", "position, length or rate out of bounds");
          const std::size_t length = ::strnlen(r.file, sizeof r.file);
          steering.paused = r.paused && !r.ended;
          steering.rate = r.rate;
          console.on_replay({r.position_s, r.length_s, r.paused, r.ended, r.rate, printable(std::string(r.file, length))});
        });
      }
      const double now = console.time();
      std::string why;
      // A drone topic's samples: from the drone's own partition and through the receive gate.
      const auto take_from_drones = [&](const auto& reader, dds::WriterPartitions& writers, const char* topic, auto show) {
        reader.take_from([&](const auto& m, dds_instance_handle_t writer) {
          if (!dds::from_drone_partition(m.drone, writers, reader.get(), writer, why)) return rejected.add(topic, why);
          if (auto value = msg::accept(m, now, limits, why)) return show(std::move(*value));
          rejected.add(topic, why);
        });
      };
      take_from_drones(states, state_writers, "drone_state", [&](const msg::DroneState& s) { console.on_state(s); });
      take_from_drones(trajectories, trajectory_writers, "trajectory", [&](const msg::TimedPoints& t) { console.on_trajectory(t); });
      take_from_drones(cameras, camera_writers, "camera", [&](msg::CameraImage image) { console.on_camera(std::move(image)); });
      plans.take_from([&](const cinemesh_msg_Plan& m, dds_instance_handle_t writer) {
        if (planner_watch.from_reported(plans.get(), writer)) return rejected.add("plan", "from a reported planner");
        if (auto p = msg::accept(m, now, limits, why)) return console.on_plan(*p);
        rejected.add("plan", why);
      });
      forecasts.take([&](const cinemesh_msg_ActorForecast& m) {
        if (auto f = msg::accept(m, now, limits, why)) return console.on_forecast(*f);
        rejected.add("actor", why);
      });
      cuts.take_from([&](const cinemesh_msg_DirectorCut& m, dds_instance_handle_t writer) {
        if (planner_watch.from_reported(cuts.get(), writer)) return rejected.add("cut", "from a reported planner");
        const std::optional<msg::DirectorCut> cut = msg::accept(m, msg::Limits{.max_drones = n}, why);
        if (!cut) return rejected.add("cut", why);
        if (!console.on_cut(*cut)) return;
        const std::optional<CutReason> reason = cut_reason(cut->reason);
        const std::string ended = reason && *reason != CutReason::None ? fmt::format(" ({})", to_string(*reason)) : "";
        const std::optional<ShotType> type = shot_type(cut->shot_type);
        log("info", cut->camera >= 0 ? fmt::format("{} cut to camera {}, {}{}", msg::planner_name(cut->planner), cut->camera,
                                                   type ? to_string(*type) : "unknown", ended)
                                     : fmt::format("{}: the film is over", msg::planner_name(cut->planner)));
      });
      settings.take_from([&](const cinemesh_msg_PlannerSettings& m, dds_instance_handle_t writer) {
        if (planner_watch.from_reported(settings.get(), writer)) return rejected.add("settings", "from a reported planner");
        std::optional<msg::PlannerSettings> s = msg::accept(m, why);
        if (s) why = check_shot_settings(s->settings, n, scenario.planner);
        if (!s || !why.empty()) return rejected.add("settings", why);
        const std::optional<msg::PlannerSettings>& before = console.settings();
        if (!before || before->version != s->version || before->planner != s->planner) {
          log("info", fmt::format("{} plans with settings v{} ({})", msg::planner_name(s->planner), s->version,
                                  s->changed_by));
        }
        if (!wanted) wanted = s->settings;
        counter = std::max(counter, s->operator_counter);
        console.on_settings(*s);
      });
    }
    spdlog::info("ground: stopped; {} rejected samples", rejected.total());
    spdlog::info("ground: samples sent: {}", dds::describe_samples_sent());
    for (const auto& [kind, count] : rejected.counts()) {
      spdlog::warn("ground: rejected {} x {} (first: {})", count, kind, rejected.examples().at(kind));
    }
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("ground: {}", e.what());
    return 1;
  }
}
