#include "cinemesh/ground/console.hpp"

#include "cinemesh/common/image_box.hpp"
#include "cinemesh/ground/requests.hpp"

#include <cmath>
#include <limits>
#include <variant>

namespace cinemesh::ground {
namespace {

using Json = nlohmann::json;

constexpr std::size_t kLogEntries = 100;  // the newest kept

Json point(const Vec3& p) { return Json::array({p.x(), p.y(), p.z()}); }

Json points(const std::vector<Vec3>& list) {
  Json out = Json::array();
  for (const Vec3& p : list) out.push_back(point(p));
  return out;
}

/// ARSDK3's FlyingState names.
const char* flying_state_name(int state) {
  static const char* const names[] = {"landed", "taking off", "hovering", "flying", "landing",
                                      "emergency", "user take-off", "motor ramping", "emergency landing"};
  return state >= 0 && state < 9 ? names[state] : "unknown";
}

/// The onboard failsafe's modes (onboard::FailsafeMode).
const char* failsafe_name(int mode) {
  static const char* const names[] = {"nominal", "last shot", "hold", "land", "link lost"};
  return mode >= 0 && mode < 5 ? names[mode] : "unknown";
}

Json obstacle_part(const ConvexPart& part, double occupancy) {
  return std::visit(
      [&](const auto& p) -> Json {
        using Part = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<Part, OrientedBox>) {
          return {{"shape", "box"}, {"x", p.center.x()}, {"y", p.center.y()}, {"hx", p.half_size.x()}, {"hy", p.half_size.y()},
                  {"yaw", p.yaw}, {"top", p.center.z() + p.half_size.z()}, {"occupancy", occupancy}};
        } else if constexpr (std::is_same_v<Part, VerticalCylinder>) {
          return {{"shape", "circle"}, {"x", p.base.x()}, {"y", p.base.y()}, {"r", p.radius},
                  {"top", p.base.z() + p.height}, {"occupancy", occupancy}};
        } else {
          return {{"shape", "circle"}, {"x", p.center.x()}, {"y", p.center.y()}, {"r", p.radius},
                  {"top", p.center.z() + p.radius}, {"occupancy", occupancy}};
        }
      },
      part);
}

}  // namespace

Console::Console(const Scenario& scenario, int drones)
    : scenario_(scenario), drones_(drones), launches_(drone_start_positions(scenario, drones)) {}

void Console::on_clock(double time) { time_ = std::max(time_, time); }

void Console::on_mission(const msg::MissionState& mission) {
  on_clock(mission.stamp);
  mission_ = mission;
}

void Console::on_state(const msg::DroneState& state) { states_[state.drone] = state; }

void Console::on_plan(const msg::Plan& plan) {
  plan_ = plan;
  ++plans_;
}

void Console::on_forecast(const msg::TimedPoints& forecast) { forecast_ = forecast; }

void Console::on_trajectory(const msg::TimedPoints& trajectory) { trajectories_[trajectory.id] = trajectory; }

bool Console::on_cut(const msg::DirectorCut& cut) {
  const std::pair<int, std::uint32_t> id{cut.planner, cut.counter};
  if (last_cut_ == id) return false;
  last_cut_ = id;
  live_camera_ = cut.camera >= 0 ? std::optional<int>(cut.camera) : std::nullopt;
  live_since_ = cut.stamp;
  live_score_ = cut.score;
  if (live_camera_) ++cuts_;
  return true;
}

void Console::on_settings(const msg::PlannerSettings& settings) { settings_ = settings; }

void Console::on_camera(msg::CameraImage image) {
  Camera& camera = cameras_[image.drone];
  camera.stamp = image.stamp;
  camera.jpeg = std::make_shared<const std::vector<std::uint8_t>>(std::move(image.jpeg));
  camera.people = std::move(image.people);
  ++camera.count;
}

std::optional<int> Console::person_at(int drone, double x, double y) const {
  const auto found = cameras_.find(drone);
  if (found == cameras_.end()) return std::nullopt;
  const std::vector<msg::PersonBox>& people = found->second.people;
  std::vector<ImageBox> boxes;
  boxes.reserve(people.size());
  for (const msg::PersonBox& b : people) boxes.push_back({b.x, b.y, b.width, b.height});
  const std::optional<std::size_t> clicked = box_under_click(boxes, x, y);
  if (!clicked) return std::nullopt;
  return people[*clicked].id;
}

void Console::log(double wall, std::string level, std::string text) {
  log_.push_back({wall, std::move(level), std::move(text)});
  while (log_.size() > kLogEntries) log_.pop_front();
}

nlohmann::json Console::world() const {
  const AlignedBox& bounds = scenario_.world.bounds;
  Json obstacles = Json::array();
  for (const Obstacle& o : scenario_.obstacles) {
    for (const ConvexPart& part : o.parts) obstacles.push_back(obstacle_part(part, o.occupancy));
  }
  return {{"scenario", scenario_.name},
          {"description", scenario_.description},
          {"drones", drones_},
          {"bounds", {{"min", point(bounds.min)}, {"max", point(bounds.max)}}},
          {"obstacles", obstacles},
          {"launches", points(launches_)},
          {"actor_start", Json::array({scenario_.actor.start.x(), scenario_.actor.start.y()})},
          {"duration_s", scenario_.duration},
          // The 180-degree rule needs a heading-aligned lattice: the page says so where it is not.
          {"lattice_follows_heading", scenario_.planner.lattice.follow_heading}};
}

nlohmann::json Console::state(double wall_now) const {
  Json drones = Json::array();
  double closest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < drones_; ++i) {
    Json d{{"id", i}};
    if (const auto s = states_.find(i); s != states_.end()) {
      const msg::DroneState& state = s->second;
      d["position"] = point(state.position);
      d["yaw"] = state.yaw;
      d["speed"] = state.velocity.norm();
      d["flying_state"] = flying_state_name(state.flying_state);
      d["failsafe"] = failsafe_name(state.failsafe);
      d["battery_percent"] = state.battery_percent;
      d["age_s"] = time_ - state.stamp;
      for (const auto& [other, other_state] : states_) {
        if (other > i) closest = std::min(closest, (other_state.position - state.position).norm());
      }
    }
    if (plan_) {
      if (const auto mine = plan_->drones.find(i); mine != plan_->drones.end()) d["viewpoints"] = points(mine->second);
    }
    if (const auto t = trajectories_.find(i); t != trajectories_.end()) d["trajectory"] = points(t->second.points);
    if (const auto c = cameras_.find(i); c != cameras_.end()) {
      Json people = Json::array();
      for (const msg::PersonBox& b : c->second.people) {
        people.push_back({{"id", b.id}, {"box", {b.x, b.y, b.width, b.height}}, {"actor", b.actor}});
      }
      d["camera"] = {{"stamp", c->second.stamp}, {"frames", c->second.count}, {"people", people}};
    }
    drones.push_back(d);
  }
  const double script_time = mission_ && mission_->shoot_start ? std::max(0.0, time_ - *mission_->shoot_start) : 0.0;
  Json out{{"time", time_},
           {"phase", mission_ ? to_string(mission_->phase) : "waiting for the mission"},
           {"script_time", mission_ ? std::min(script_time, mission_->shoot_duration) : 0.0},
           {"drones", drones}};
  if (mission_) {
    Json orders = Json::array(), commands = Json::array();
    for (DroneOrder o : mission_->orders) orders.push_back(to_string(o));
    for (const msg::MissionRecord& r : mission_->commands) {
      commands.push_back({{"command", to_string(r.command)}, {"drone", r.drone}, {"sender", r.sender},
                          {"accepted", r.accepted}, {"outcome", r.outcome}, {"at", r.stamp}});
    }
    out["mission"] = {{"phase", to_string(mission_->phase)}, {"since", mission_->phase_start}, {"reason", mission_->phase_reason},
                      {"decided_by", msg::planner_name(mission_->phase_decided_by)},
                      {"written_by", msg::planner_name(mission_->planner)}, {"go", mission_->go},
                      {"no_go", mission_->no_go}, {"orders", orders}, {"commands", commands}};
    if (const ActorSelection& picked = mission_->selection; picked.number > 0) {
      out["mission"]["selection"] = {{"number", picked.number}, {"drone", picked.drone}, {"person", picked.person},
                                     {"x", picked.x}, {"y", picked.y}, {"at", picked.stamp}};
    }
  }
  if (plan_) {
    out["plan"] = {{"planner", msg::planner_name(plan_->planner)},
                   {"stamp", plan_->stamp},
                   {"total_cost", plan_->total_cost},
                   {"settings_version", plan_->settings_version},
                   {"age_ms", plan_->wall_stamp > 0.0 ? 1000.0 * (wall_now - plan_->wall_stamp) : 0.0},
                   {"received", plans_}};
  }
  if (forecast_) {
    out["actor"] = {{"position", point(forecast_->points.front())},
                    {"heading", forecast_->heading},
                    {"seen_by", forecast_->seen_by},
                    {"forecast", points(forecast_->points)},
                    {"forecast_dt", forecast_->dt}};
  }
  if (live_camera_) {
    out["live"] = {{"camera", *live_camera_}, {"score", live_score_}, {"since", live_since_}, {"cuts", cuts_}};
  }
  if (settings_) {
    out["settings"] = settings_json(settings_->settings);
    out["settings"]["version"] = settings_->version;
    out["settings"]["changed_by"] = settings_->changed_by;
    out["settings"]["operator_change"] = settings_->operator_counter;
  }
  out["figures"] = {{"closest_drones_m", std::isfinite(closest) ? Json(closest) : Json()},
                    {"actor_seen_by", forecast_ ? Json(forecast_->seen_by) : Json()},
                    {"plan_cost", plan_ ? Json(plan_->total_cost) : Json()},
                    {"live_score", live_camera_ ? Json(live_score_) : Json()}};
  if (replay_) {
    out["replay"] = {{"position_s", replay_->position_s}, {"length_s", replay_->length_s}, {"paused", replay_->paused},
                     {"ended", replay_->ended}, {"rate", replay_->rate}, {"file", replay_->file}};
  }
  Json log = Json::array();
  for (const LogEntry& e : log_) log.push_back({{"wall", e.wall}, {"level", e.level}, {"text", e.text}});
  out["log"] = log;
  return out;
}

void Console::on_replay(ReplayPosition replay) { replay_ = std::move(replay); }

std::shared_ptr<const std::vector<std::uint8_t>> Console::camera(int drone) const {
  const auto found = cameras_.find(drone);
  return found == cameras_.end() ? nullptr : found->second.jpeg;
}

}  // namespace cinemesh::ground
