// cinemesh-ground: the ground station. It joins the DDS network like any node, keeps
// the newest of everything the team publishes (ground::Console) and serves the web
// console on --listen (127.0.0.1 only unless told otherwise): the map, every camera,
// the live cut, each drone's flying and failsafe state, the mission and its preflight,
// the key figures. The operator's changes (cost weights, priors, a pinned camera) go
// out as OperatorSettings to the planners, which apply them and publish what they plan
// with; the operator's mission commands (take-off, shoot, land-all, ...) go out as
// MissionCommands, which the mission controller carries out or refuses. Every change,
// every command's outcome and every refused request is logged.

#include "cinemesh/common/cli_help.hpp"
#include "cinemesh/common/messages.hpp"
#include "cinemesh/common/node_options.hpp"
#include "cinemesh/common/scenario.hpp"
#include "cinemesh/common/topics.hpp"
#include "cinemesh/ground/console.hpp"
#include "cinemesh/ground/requests.hpp"
#include "cinemesh/ground/web_assets.hpp"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <csignal>
#include <random>
#include <iostream>
#include <mutex>
#include <thread>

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

/// @p body as JSON; text from the request (a path, a field name) may be any bytes:
/// invalid UTF-8 is replaced, never thrown on (a throw here would end the process).
std::string json_text(const nlohmann::json& body) { return body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }

void send_json(httplib::Response& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_content(json_text(body), "application/json");
}

/// Control characters of @p text (a request's words) as '?': one log line per entry.
std::string printable(std::string text) {
  for (char& c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  return text;
}

/// Stops the console's HTTP thread however the process leaves main.
class ServerThread {
 public:
  explicit ServerThread(httplib::Server& server)
      : server_(server), thread_([this] {
          server_.listen_after_bind();
          ended_ = true;
        }) {
    // stop() only takes effect once the server runs.
    while (!server_.is_running() && !ended_) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ServerThread(const ServerThread&) = delete;
  ServerThread& operator=(const ServerThread&) = delete;
  ~ServerThread() {
    server_.stop();
    thread_.join();
  }

 private:
  httplib::Server& server_;
  std::atomic<bool> ended_{false};  // before thread_: the thread sets it
  std::thread thread_;
};

}  // namespace

// Outside the try/catch(std::exception) below only the CLI11 set-up can throw: on a
// programming error or out of memory, where std::terminate is right.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  CLI::App app{"cinemesh-ground: the ground station's web console, over DDS"};
  NodeOptions node;
  node.add_to(app);
  std::string listen = "127.0.0.1:8080";
  std::string operator_name = "operator";
  bool stay = false;
  app.add_option("--listen", listen, "Serve the console on HOST:PORT (port 0: any free one)")->capture_default_str();
  app.add_option("--operator", operator_name, "The operator's name in the planners' logs")
      ->check([](const std::string& name) {
        const bool printable = std::all_of(name.begin(), name.end(), [](char c) { return c >= 0x20 && c <= 0x7e; });
        return !name.empty() && name.size() <= 32 && printable ? std::string() : std::string("1..32 printable ASCII characters");
      })
      ->capture_default_str();
  app.add_flag("--stay", stay, "Keep serving after the flight has ended (until interrupted)");
  add_version_flag(app, "cinemesh-ground");
  set_example(&app, "cinemesh-ground --scenario scenarios/soccer.yaml --domain 7 --listen 0.0.0.0:8080 --operator ana");
  if (const std::optional<int> stop = parse_command_line(app, argc, argv)) return *stop;
  std::signal(SIGINT, [](int) { g_stop = 1; });
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  try {
    const auto [host, port] = parse_listen(listen);
    node.apply();
    const Scenario scenario = load_scenario(node.scenario);
    const int n = node.drones > 0 ? node.drones : scenario.drones.count;
    const ground::RequestContext context{n, scenario.planner};
    // The address first: a busy port or a foreign address stops the station before it joins the team.
    httplib::Server server;
    server.set_payload_max_length(ground::kMaxRequestBody);
    const int bound = port == 0 ? server.bind_to_any_port(host) : (server.bind_to_port(host, port) ? port : -1);
    if (bound < 0) throw std::runtime_error(fmt::format("cannot listen on {}: is the address this host's, the port free?", listen));

    dds::Topics topics(static_cast<dds_domainid_t>(node.domain), dds::credentials_in(node.keys, "ground"));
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

    // Before a POST's body is read: a known length (at most kMaxRequestBody, else 413
    // from httplib), JSON (a cross-site form or no-cors fetch cannot send that without
    // a preflight, which is never answered) and, from a browser, this console's own origin.
    server.set_pre_routing_handler([](const httplib::Request& req, httplib::Response& res) {
      if (req.method != "POST") return httplib::Server::HandlerResponse::Unhandled;
      std::optional<std::pair<int, std::string>> refusal;
      if (req.get_header_value("Transfer-Encoding").find("chunked") != std::string::npos || !req.has_header("Content-Length")) {
        refusal = {411, "a POST needs a JSON body with its Content-Length ({} for land-all)"};
      } else if (req.get_header_value("Content-Type").rfind("application/json", 0) != 0) {
        refusal = {415, "a POST's body must be sent as Content-Type: application/json"};
      } else if (req.has_header("Origin") && req.get_header_value("Origin") != "http://" + req.get_header_value("Host")) {
        refusal = {403, "a request from another site's page (Origin " + req.get_header_value("Origin") + ")"};
      }
      if (!refusal) return httplib::Server::HandlerResponse::Unhandled;
      spdlog::warn("ground: refused {} {} from {}: {}", req.method, printable(req.path), req.remote_addr, printable(refusal->second));
      send_json(res, refusal->first, {{"error", refusal->second}});
      return httplib::Server::HandlerResponse::Handled;
    });

    server.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
      if (!res.body.empty()) return;  // a handler's own answer
      if (res.status == 413) spdlog::warn("ground: refused a body over {} bytes from {}", ground::kMaxRequestBody, req.remote_addr);
      const std::string why = res.status == 413 ? fmt::format("the body is larger than {} bytes", ground::kMaxRequestBody)
                              : res.status == 404 ? "no such page: " + req.path
                                                  : fmt::format("HTTP {} for {} {}", res.status, req.method, req.path);
      res.set_content(json_text({{"error", why}}), "application/json");
    });
    server.Get(R"(/(|index\.html|console\.js|console\.css))", [](const httplib::Request& req, httplib::Response& res) {
      const std::optional<ground::WebAsset> asset = ground::web_asset(req.path == "/" ? "/index.html" : req.path);
      if (!asset) return send_json(res, 404, {{"error", "no such page: " + req.path}});
      res.set_header("Cache-Control", "no-store");
      res.set_content(std::string(asset->body), std::string(asset->content_type));
    });
    server.Get("/api/world", [&](const httplib::Request&, httplib::Response& res) {
      const std::lock_guard lock(mutex);
      send_json(res, 200, console.world());
    });
    server.Get("/api/state", [&](const httplib::Request&, httplib::Response& res) {
      const std::lock_guard lock(mutex);
      send_json(res, 200, console.state(msg::wall_seconds()));
    });
    server.Get(R"(/api/camera/(\d{1,2})\.jpg)", [&](const httplib::Request& req, httplib::Response& res) {
      const int drone = std::stoi(req.matches[1]);
      std::shared_ptr<const std::vector<std::uint8_t>> jpeg;
      {
        const std::lock_guard lock(mutex);
        jpeg = console.camera(drone);
      }
      if (!jpeg) return send_json(res, 404, {{"error", fmt::format("no image from camera {} yet", drone)}});
      res.set_header("Cache-Control", "no-store");
      res.set_content(reinterpret_cast<const char*>(jpeg->data()), jpeg->size(), "image/jpeg");
    });
    // The operator's requests: checked, then the whole of the new settings goes out.
    const auto operator_request = [&](const char* what, auto parse) {
      return [&, what, parse](const httplib::Request& req, httplib::Response& res) {
        const std::lock_guard lock(mutex);
        if (!wanted) {
          return send_json(res, 503, {{"error", "no planner has published its settings yet: is the master running?"}});
        }
        const ground::RequestResult result = parse(req.body, *wanted);
        if (const auto* error = std::get_if<ground::RequestError>(&result)) {
          log("warn", fmt::format("refused {} from {}: {} ({})", what, req.remote_addr, error->message, error->status));
          return send_json(res, error->status, {{"error", error->message}});
        }
        const ShotSettings& next = std::get<ShotSettings>(result);
        const std::string change = describe_change(*wanted, next);
        if (next != *wanted) {
          wanted = next;
          const msg::OperatorSettings sample{++counter, operator_name, next, msg::wall_seconds()};
          operator_writer.write(msg::to_message(sample));
          log("info", fmt::format("change #{} by {}: {}", counter, operator_name, change));
        }
        send_json(res, 200, {{"change", counter}, {"changed", change.empty() ? "nothing" : change},
                             {"settings", ground::settings_json(next)}});
      };
    };
    server.Post("/api/settings", operator_request("settings", [&](const std::string& body, const ShotSettings& current) {
                  return ground::settings_request(body, current, context);
                }));
    server.Post("/api/pin", operator_request("pin", [&](const std::string& body, const ShotSettings& current) {
                  return ground::pin_request(body, current, context);
                }));
    // The operator's mission commands: checked, then sent; the mission's answer is logged when it comes.
    const auto mission_request = [&](const char* what, auto parse) {
      return [&, what, parse](const httplib::Request& req, httplib::Response& res) {
        const std::lock_guard lock(mutex);
        const ground::MissionRequestResult result = parse(req.body);
        if (const auto* error = std::get_if<ground::RequestError>(&result)) {
          log("warn", fmt::format("refused {} from {}: {} ({})", what, req.remote_addr, error->message, error->status));
          return send_json(res, error->status, {{"error", error->message}});
        }
        if (command_writer.matched() == 0) {
          return send_json(res, 503, {{"error", "no planner is listening for mission commands: is the master running?"}});
        }
        const ground::MissionRequest& request = std::get<ground::MissionRequest>(result);
        const std::uint32_t id = std::uniform_int_distribution<std::uint32_t>(1, 0xFFFFFFFEU)(command_ids);
        command_writer.write(msg::to_message(msg::MissionCommand{id, request.command, request.drone, operator_name, msg::wall_seconds()}));
        const std::string named = names_a_drone(request.command) ? fmt::format("{} {}", to_string(request.command), request.drone)
                                                                : std::string(to_string(request.command));
        commands_sent[id] = named;
        log("info", fmt::format("sent mission command {} (#{}) by {}", named, id, operator_name));
        send_json(res, 200, {{"sent", named}, {"id", id}});
      };
    };
    server.Post("/api/land-all", mission_request("land-all", [](const std::string& body) { return ground::land_all_request(body); }));
    server.Post("/api/mission", mission_request("mission", [&](const std::string& body) {
                  return ground::mission_request(body, context);
                }));
    const ServerThread http(server);
    std::cout << fmt::format("ground: console at http://{}:{}/ for {} drones on domain {}", host, bound, n, node.domain)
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
    msg::Limits limits;
    limits.max_age = 10.0;  // the console shows what is late too
    limits.max_future = 5.0;  // the clock may lag the team by a few ticks here
    msg::Rejections rejected;
    bool done = false;
    while (g_stop == 0 && (!done || stay)) {
      waitset.wait(std::chrono::milliseconds(100));
      const std::lock_guard lock(mutex);
      clock.take([&](const cinemesh_msg_SimClock& c) {
        console.on_clock(c.time);
        done = done || c.over;
      });
      missions.take([&](const cinemesh_msg_MissionState& m) {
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
      plans.take([&](const cinemesh_msg_Plan& m) {
        if (auto p = msg::accept(m, now, limits, why)) return console.on_plan(*p);
        rejected.add("plan", why);
      });
      forecasts.take([&](const cinemesh_msg_ActorForecast& m) {
        if (auto f = msg::accept(m, now, limits, why)) return console.on_forecast(*f);
        rejected.add("actor", why);
      });
      cuts.take([&](const cinemesh_msg_DirectorCut& m) {
        if (m.camera < 0 || m.camera >= n || !std::isfinite(m.score)) return rejected.add("cut", "camera or score out of range");
        console.on_cut(m.camera, m.score, m.stamp);
      });
      settings.take([&](const cinemesh_msg_PlannerSettings& m) {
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
    for (const auto& [kind, count] : rejected.counts()) {
      spdlog::warn("ground: rejected {} x {} (first: {})", count, kind, rejected.examples().at(kind));
    }
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("ground: {}", e.what());
    return 1;
  }
}
