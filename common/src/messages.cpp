#include "cinemesh/common/messages.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <charconv>
#include <cmath>
#include <cstring>

namespace cinemesh::msg {
namespace {

constexpr std::size_t kMaxTimedPoints = 64;    // the IDL's bounds
constexpr std::size_t kMaxPlanWaypoints = 32;
constexpr std::size_t kMaxPlanDrones = 16;

// Each check sets `why` and returns false on the first problem found.
class Gate {
 public:
  Gate(double now, const Limits& limits, std::string& why) : now_(now), limits_(limits), why_(why) {}

  bool finite(double v, const char* field) { return ok(std::isfinite(v), std::string(field) + " is not finite"); }
  bool point(const cinemesh_msg_Vector3& v, const std::string& field) {
    const bool finite_values = std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
    if (!ok(finite_values, field + " is not finite")) return false;
    const double m = limits_.max_coordinate;
    return ok(std::abs(v.x) <= m && std::abs(v.y) <= m && std::abs(v.z) <= m, field + " is out of range");
  }
  bool drone_id(long id, const char* field) {
    return ok(id >= 0 && id < limits_.max_drones,
              std::string(field) + " " + std::to_string(id) + " is not in 0.." + std::to_string(limits_.max_drones - 1));
  }
  bool stamp(double stamp) {
    if (!finite(stamp, "stamp")) return false;
    if (!ok(stamp >= now_ - limits_.max_age, "stale stamp (" + std::to_string(now_ - stamp) + " s old)")) return false;
    return ok(stamp <= now_ + limits_.max_future, "stamp " + std::to_string(stamp - now_) + " s in the future");
  }
  bool step(double dt, const char* field) {
    return ok(std::isfinite(dt) && dt > 0.0 && dt <= 10.0, std::string(field) + " must be in (0, 10] s");
  }
  bool count(std::size_t n, std::size_t low, std::size_t high, const char* field) {
    return ok(n >= low && n <= high, std::string(field) + " has " + std::to_string(n) + " entries, expected " +
                                         std::to_string(low) + ".." + std::to_string(high));
  }

 private:
  bool ok(bool condition, const std::string& reason) {
    if (!condition) why_ = reason;
    return condition;
  }
  double now_;
  const Limits& limits_;
  std::string& why_;
};

Vec3 vec(const cinemesh_msg_Vector3& v) { return {v.x, v.y, v.z}; }
cinemesh_msg_Vector3 vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

template <typename Sequence>
bool points(Gate& gate, const Sequence& sequence, std::size_t low, std::size_t high, const char* field,
            std::vector<Vec3>& out) {
  if (!gate.count(sequence._length, low, high, field)) return false;
  for (std::uint32_t i = 0; i < sequence._length; ++i) {
    if (!gate.point(sequence._buffer[i], std::string(field) + "[" + std::to_string(i) + "]")) return false;
    out.push_back(vec(sequence._buffer[i]));
  }
  return true;
}

// Copies @p points into @p buffer and points the C @p sequence at it.
template <typename Sequence>
void point_sequence_at(const std::vector<Vec3>& points, std::vector<cinemesh_msg_Vector3>& buffer, Sequence& sequence) {
  buffer.clear();
  for (const Vec3& p : points) buffer.push_back(vec(p));
  sequence._buffer = buffer.data();
  sequence._length = sequence._maximum = static_cast<std::uint32_t>(buffer.size());
}

}  // namespace

std::optional<DroneState> accept(const cinemesh_msg_DroneState& m, double now, const Limits& limits, std::string& why) {
  Gate gate(now, limits, why);
  if (!gate.drone_id(m.drone, "drone") || !gate.stamp(m.stamp) || !gate.point(m.position, "position") ||
      !gate.point(m.velocity, "velocity") || !gate.finite(m.yaw, "yaw")) {
    return std::nullopt;
  }
  if (m.flying_state < 0 || m.flying_state > 8) {
    why = "flying_state " + std::to_string(m.flying_state) + " is not an ARSDK3 flying state";
    return std::nullopt;
  }
  if (m.failsafe < 0 || m.failsafe > 4) {
    why = "failsafe " + std::to_string(m.failsafe) + " is not a failsafe mode (0..4)";
    return std::nullopt;
  }
  return DroneState{m.drone,         m.stamp, vec(m.position), vec(m.velocity), m.yaw, m.flying_state, m.battery_percent,
                    m.failsafe,    m.position_fix};
}

std::optional<Plan> accept(const cinemesh_msg_Plan& m, double now, const Limits& limits, std::string& why) {
  Gate gate(now, limits, why);
  if (!gate.stamp(m.stamp) || !gate.step(m.step_dt, "step_dt") || !gate.finite(m.total_cost, "total_cost") ||
      !gate.count(m.drones._length, 1, kMaxPlanDrones, "drones")) {
    return std::nullopt;
  }
  if (!gate.finite(m.wall_stamp, "wall_stamp")) return std::nullopt;
  if (m.planner < 0 || m.planner > static_cast<int>(kMaxPlanDrones)) {
    why = "planner " + std::to_string(m.planner) + " is neither the master (0) nor a drone's standby (1.." +
          std::to_string(kMaxPlanDrones) + ")";
    return std::nullopt;
  }
  Plan plan{m.master, m.planner, m.counter, m.stamp, m.step_dt, m.total_cost, {}, m.wall_stamp, m.settings_version};
  for (std::uint32_t i = 0; i < m.drones._length; ++i) {
    const cinemesh_msg_DroneWaypoints& d = m.drones._buffer[i];
    std::vector<Vec3> waypoints;
    if (!gate.drone_id(d.drone, "drones[].drone") || !points(gate, d.waypoints, 1, kMaxPlanWaypoints, "waypoints", waypoints)) {
      return std::nullopt;
    }
    if (!plan.drones.emplace(d.drone, std::move(waypoints)).second) {
      why = "drone " + std::to_string(d.drone) + " appears twice";
      return std::nullopt;
    }
  }
  return plan;
}

std::optional<TimedPoints> accept(const cinemesh_msg_ExpectedTrajectory& m, double now, const Limits& limits,
                                  std::string& why) {
  Gate gate(now, limits, why);
  TimedPoints out{m.drone, m.counter, m.stamp, m.dt, 0.0, {}, m.wall_stamp};
  if (!gate.drone_id(m.drone, "drone") || !gate.stamp(m.stamp) || !gate.step(m.dt, "dt") ||
      !gate.finite(m.wall_stamp, "wall_stamp") ||
      !points(gate, m.waypoints, 1, kMaxTimedPoints, "waypoints", out.points)) {
    return std::nullopt;
  }
  return out;
}

std::optional<TimedPoints> accept(const cinemesh_msg_ActorForecast& m, double now, const Limits& limits,
                                  std::string& why) {
  Gate gate(now, limits, why);
  TimedPoints out{m.source, m.counter, m.stamp, m.dt, m.heading, {}, m.wall_stamp, m.seen_by};
  if (m.seen_by < -1 || m.seen_by > limits.max_drones) {
    why = "seen_by " + std::to_string(m.seen_by) + " is not -1 (the script) or a number of cameras";
    return std::nullopt;
  }
  if (m.source < -1 || m.source >= limits.max_drones) {
    why = "source " + std::to_string(m.source) + " is neither -1 (fusion) nor a camera id";
    return std::nullopt;
  }
  if (!gate.stamp(m.stamp) || !gate.step(m.dt, "dt") || !gate.finite(m.heading, "heading") ||
      !gate.finite(m.wall_stamp, "wall_stamp") || !points(gate, m.positions, 1, kMaxTimedPoints, "positions", out.points)) {
    return std::nullopt;
  }
  return out;
}

std::optional<ActorObservation> accept(const cinemesh_msg_ActorObservation& m, double now, const Limits& limits,
                                       std::string& why) {
  Gate gate(now, limits, why);
  if (!gate.drone_id(m.drone, "drone") || !gate.stamp(m.stamp) || !gate.finite(m.frame_stamp, "frame_stamp") ||
      !gate.finite(m.wall_stamp, "wall_stamp")) {
    return std::nullopt;
  }
  if (m.frame_stamp > m.stamp + 1e-9) {
    why = "frame_stamp is after the stamp: a frame from the future";
    return std::nullopt;
  }
  if (!gate.finite(m.quality, "quality") || !gate.finite(m.clear_ahead_s, "clear_ahead_s")) return std::nullopt;
  if (m.quality < 0.0 || m.quality > 1.0) {
    why = "quality " + std::to_string(m.quality) + " is not in [0, 1]";
    return std::nullopt;
  }
  if (m.shot_type < -1 || m.shot_type > kLastShotType) {
    why = "shot_type " + std::to_string(m.shot_type) + " is not in -1.." + std::to_string(kLastShotType);
    return std::nullopt;
  }
  ActorObservation out{m.drone, m.stamp, m.frame_stamp, m.seen, {}, m.wall_stamp, m.quality, m.clear_ahead_s, m.shot_type};
  if (!m.seen) return out;
  if (!gate.point(m.origin, "origin") || !gate.point(m.direction, "direction") ||
      !gate.finite(m.angular_height, "angular_height") || !gate.finite(m.confidence, "confidence")) {
    return std::nullopt;
  }
  const Vec3 direction = vec(m.direction);
  if (direction.norm() < 1e-6) {
    why = "direction is not a direction (zero length)";
    return std::nullopt;
  }
  if (m.angular_height <= 0.0 || m.angular_height >= 3.1) {
    why = "angular_height " + std::to_string(m.angular_height) + " rad is not in (0, 3.1)";
    return std::nullopt;
  }
  if (m.confidence < 0.0 || m.confidence > 1.0) {
    why = "confidence " + std::to_string(m.confidence) + " is not in [0, 1]";
    return std::nullopt;
  }
  out.ray = ActorRay{vec(m.origin), direction.normalized(), m.angular_height, m.confidence, m.drone};
  return out;
}

std::optional<DirectorCut> accept(const cinemesh_msg_DirectorCut& m, const Limits& limits, std::string& why) {
  Gate gate(0.0, limits, why);
  // Any age: a console that joins late is given the live shot's cut, however long ago it came.
  if (!gate.finite(m.stamp, "stamp") || !gate.finite(m.score, "score") || !gate.finite(m.ended_score, "ended_score")) {
    return std::nullopt;
  }
  if (m.director != 0) {
    why = "director " + std::to_string(m.director) + " is not the film (0)";
  } else if (m.planner < 0 || m.planner > limits.max_drones) {
    why = "planner " + std::to_string(m.planner) + " is not in 0.." + std::to_string(limits.max_drones);
  } else if (m.camera < -1 || m.camera >= limits.max_drones) {
    why = "camera " + std::to_string(m.camera) + " is not in -1.." + std::to_string(limits.max_drones - 1);
  } else if (m.score < 0.0 || m.score > 1.0 || m.ended_score < 0.0 || m.ended_score > 1.0) {
    why = "a score is not in [0, 1]";
  } else if (m.shot_type < -1 || m.shot_type > kLastShotType) {
    why = "shot_type " + std::to_string(m.shot_type) + " is not in -1.." + std::to_string(kLastShotType);
  } else if (m.reason < 0 || m.reason > kLastCutReason) {
    why = "reason " + std::to_string(m.reason) + " is not in 0.." + std::to_string(kLastCutReason);
  } else {
    return DirectorCut{m.planner, m.counter, m.stamp, m.camera, m.score, m.shot_type, m.reason, m.ended_score, m.ended_pinned};
  }
  return std::nullopt;
}

namespace {

// A bounded IDL string: printable ASCII only (it reaches logs and the web console).
bool printable(const char* text, std::size_t capacity, const char* field, std::string& why, std::string& out) {
  const std::size_t length = strnlen(text, capacity);
  if (length == capacity) {
    why = std::string(field) + " is not terminated";
    return false;
  }
  out.assign(text, length);
  if (std::any_of(out.begin(), out.end(), [](char c) { return c < 0x20 || c > 0x7e; })) {
    why = std::string(field) + " holds characters other than printable ASCII";
    return false;
  }
  return true;
}

void copy_string(const std::string& text, char* buffer, std::size_t capacity) {
  const std::size_t length = std::min(text.size(), capacity - 1);
  std::copy_n(text.data(), length, buffer);
  buffer[length] = '\0';
}

bool planner_id(long planner, std::string& why) {
  if (planner >= 0 && planner <= static_cast<long>(kMaxPlanDrones)) return true;
  why = "planner " + std::to_string(planner) + " is neither the master (0) nor a drone's standby";
  return false;
}

ShotSettings settings_from(const cinemesh_msg_CostWeights& w, const cinemesh_msg_ShotRules& r, long pinned) {
  ShotSettings s;
  s.weights = {w.diversity, w.collision, w.visibility, w.obstacle, w.occlusion, w.prior};
  s.rules = {r.no_overhead, r.no_overhead_max_phi, r.action_line, static_cast<int>(r.action_line_side), r.preferred_distance,
             r.distance};
  s.pinned_camera = static_cast<int>(pinned);
  return s;
}

// The settings' fields, which OperatorSettings and PlannerSettings share.
template <typename Message>
void put_settings(const ShotSettings& s, Message& m) {
  const CostWeights& w = s.weights;
  const ShotRules& r = s.rules;
  m.weights = {w.diversity, w.collision, w.visibility, w.obstacle, w.occlusion, w.prior};
  m.rules = {r.no_overhead, r.no_overhead_max_phi, r.action_line, r.action_line_side, r.preferred_distance, r.distance};
  m.pinned_camera = s.pinned_camera;
}

// Every number finite (the ranges are check_shot_settings()'s).
bool finite_settings(const ShotSettings& s, std::string& why) {
  const CostWeights& w = s.weights;
  const ShotRules& r = s.rules;
  for (double v : {w.diversity, w.collision, w.visibility, w.obstacle, w.occlusion, w.prior, r.no_overhead,
                   r.no_overhead_max_phi, r.action_line, r.preferred_distance, r.distance}) {
    if (!std::isfinite(v)) {
      why = "a weight or rule is not finite";
      return false;
    }
  }
  return true;
}

}  // namespace

std::optional<OperatorSettings> accept(const cinemesh_msg_OperatorSettings& m, std::string& why) {
  OperatorSettings out;
  out.counter = m.counter;
  out.wall_stamp = m.wall_stamp;
  out.settings = settings_from(m.weights, m.rules, m.pinned_camera);
  if (!printable(m.operator_name, sizeof m.operator_name, "operator_name", why, out.operator_name)) return std::nullopt;
  if (!finite_settings(out.settings, why)) return std::nullopt;
  if (!std::isfinite(m.wall_stamp)) {
    why = "wall_stamp is not finite";
    return std::nullopt;
  }
  return out;
}

std::optional<PlannerSettings> accept(const cinemesh_msg_PlannerSettings& m, std::string& why) {
  PlannerSettings out;
  out.planner = m.planner;
  out.version = m.version;
  out.operator_counter = m.operator_counter;
  out.stamp = m.stamp;
  out.settings = settings_from(m.weights, m.rules, m.pinned_camera);
  if (!printable(m.changed_by, sizeof m.changed_by, "changed_by", why, out.changed_by)) return std::nullopt;
  if (!finite_settings(out.settings, why)) return std::nullopt;
  if (!std::isfinite(m.stamp)) {
    why = "stamp is not finite";
    return std::nullopt;
  }
  if (!planner_id(m.planner, why)) return std::nullopt;
  return out;
}

std::string planner_name(int planner) { return planner == 0 ? std::string("master") : "standby-" + std::to_string(planner - 1); }

std::optional<int> planner_named(std::string_view name) {
  if (name == "master") return 0;
  constexpr std::string_view kStandby = "standby-";
  if (!name.starts_with(kStandby)) return std::nullopt;
  const std::string_view digits = name.substr(kStandby.size());
  int drone = -1;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), drone);
  if (error != std::errc() || end != digits.data() + digits.size() || digits.empty() || drone < 0 ||
      drone >= static_cast<int>(kMaxPlanDrones)) {
    return std::nullopt;
  }
  return 1 + drone;
}

namespace {

// A command's number and the drone it names (-1: none; else a drone id).
bool command_fields(long command, long drone, std::string& why, MissionCommandKind& kind) {
  const std::optional<MissionCommandKind> known = mission_command_of(static_cast<int>(command));
  if (!known) {
    why = "command " + std::to_string(command) + " is not a mission command (0.." + std::to_string(kMissionCommandCount - 1) + ")";
    return false;
  }
  if (drone < -1 || drone >= static_cast<long>(kMaxPlanDrones)) {
    why = "drone " + std::to_string(drone) + " is neither -1 nor a drone id";
    return false;
  }
  kind = *known;
  return true;
}

}  // namespace

std::optional<MissionState> accept(const cinemesh_msg_MissionState& m, std::string& why) {
  MissionState out;
  if (!planner_id(m.planner, why) || !planner_id(m.phase_decided_by, why)) return std::nullopt;
  const std::optional<MissionPhase> phase = mission_phase_of(m.phase);
  if (!phase) {
    why = "phase " + std::to_string(m.phase) + " is not a mission phase (0.." + std::to_string(kMissionPhaseCount - 1) + ")";
    return std::nullopt;
  }
  for (double v : {m.stamp, m.phase_start, m.shoot_start, m.shoot_duration, m.wall_stamp}) {
    if (!std::isfinite(v)) {
      why = "a time is not finite";
      return std::nullopt;
    }
  }
  if (m.orders._length > kMaxPlanDrones || m.commands._length > kMaxMissionRecords) {
    why = "more orders or command records than the IDL bounds";
    return std::nullopt;
  }
  for (std::uint32_t i = 0; i < m.orders._length; ++i) {
    const std::optional<DroneOrder> order = drone_order_of(m.orders._buffer[i]);
    if (!order) {
      why = "orders[" + std::to_string(i) + "] " + std::to_string(m.orders._buffer[i]) + " is not a drone order (0..2)";
      return std::nullopt;
    }
    out.orders.push_back(*order);
  }
  if (!printable(m.no_go, sizeof m.no_go, "no_go", why, out.no_go) ||
      !printable(m.phase_reason, sizeof m.phase_reason, "phase_reason", why, out.phase_reason)) {
    return std::nullopt;
  }
  for (std::uint32_t i = 0; i < m.commands._length; ++i) {
    const cinemesh_msg_MissionCommandRecord& r = m.commands._buffer[i];
    MissionRecord record{r.id, {}, static_cast<int>(r.drone), {}, r.accepted, {}, r.stamp};
    if (!command_fields(r.command, r.drone, why, record.command) ||
        !printable(r.sender, sizeof r.sender, "commands.sender", why, record.sender) ||
        !printable(r.outcome, sizeof r.outcome, "commands.outcome", why, record.outcome)) {
      return std::nullopt;
    }
    if (!std::isfinite(r.stamp)) {
      why = "commands.stamp is not finite";
      return std::nullopt;
    }
    out.commands.push_back(std::move(record));
  }
  const cinemesh_msg_ActorSelection& picked = m.selection;
  if (picked.number > 0 && (picked.drone < 0 || picked.drone >= static_cast<long>(kMaxPlanDrones))) {
    why = "selection.drone " + std::to_string(picked.drone) + " is not a drone id";
    return std::nullopt;
  }
  if (!std::isfinite(picked.x) || !std::isfinite(picked.y) || !std::isfinite(picked.stamp)) {
    why = "selection: the click or its stamp is not finite";
    return std::nullopt;
  }
  out.selection = {picked.number, static_cast<int>(picked.drone), static_cast<int>(picked.person), picked.x, picked.y,
                   picked.stamp};
  out.planner = m.planner;
  out.counter = m.counter;
  out.stamp = m.stamp;
  out.phase = *phase;
  out.phase_start = m.phase_start;
  out.phase_decided_by = static_cast<int>(m.phase_decided_by);
  if (m.shoot_start >= 0.0) out.shoot_start = m.shoot_start;
  out.shoot_duration = m.shoot_duration;
  out.shoot_armed = m.shoot_armed;
  out.go = m.go;
  out.wall_stamp = m.wall_stamp;
  return out;
}

std::optional<MissionCommand> accept(const cinemesh_msg_MissionCommand& m, std::string& why) {
  MissionCommand out{m.id, {}, static_cast<int>(m.drone), {}, m.wall_stamp, static_cast<int>(m.person), m.x, m.y};
  if (!command_fields(m.command, m.drone, why, out.command)) return std::nullopt;
  if (!printable(m.sender, sizeof m.sender, "sender", why, out.sender)) return std::nullopt;
  if (!std::isfinite(m.wall_stamp)) {
    why = "wall_stamp is not finite";
    return std::nullopt;
  }
  if (!std::isfinite(m.x) || !std::isfinite(m.y)) {
    why = "the click (x, y) is not finite";
    return std::nullopt;
  }
  return out;
}

namespace {

// The fields a command and its record share.
template <typename Value, typename Message>
void put_command(const Value& v, Message& m) {
  m.id = v.id;
  m.command = static_cast<int>(v.command);
  m.drone = v.drone;
  copy_string(v.sender, m.sender, sizeof m.sender);
}

}  // namespace

cinemesh_msg_MissionCommand to_message(const MissionCommand& v) {
  cinemesh_msg_MissionCommand m{};
  put_command(v, m);
  m.wall_stamp = v.wall_stamp;
  m.person = v.person;
  m.x = static_cast<float>(v.x);
  m.y = static_cast<float>(v.y);
  return m;
}

MissionStateMessage::MissionStateMessage(const MissionState& v) {
  message_.master = 0;
  message_.planner = v.planner;
  message_.counter = v.counter;
  message_.stamp = v.stamp;
  message_.phase = static_cast<int>(v.phase);
  message_.phase_start = v.phase_start;
  copy_string(v.phase_reason, message_.phase_reason, sizeof message_.phase_reason);
  message_.phase_decided_by = v.phase_decided_by;
  message_.shoot_start = v.shoot_start.value_or(-1.0);
  message_.shoot_duration = v.shoot_duration;
  message_.shoot_armed = v.shoot_armed;
  for (DroneOrder order : v.orders) orders_.push_back(static_cast<std::int32_t>(order));
  message_.orders._buffer = orders_.data();
  message_.orders._length = message_.orders._maximum = static_cast<std::uint32_t>(orders_.size());
  message_.go = v.go;
  copy_string(v.no_go, message_.no_go, sizeof message_.no_go);
  const std::size_t first = v.commands.size() > kMaxMissionRecords ? v.commands.size() - kMaxMissionRecords : 0;
  for (std::size_t i = first; i < v.commands.size(); ++i) {
    const MissionRecord& r = v.commands[i];
    cinemesh_msg_MissionCommandRecord out{};
    put_command(r, out);
    out.accepted = r.accepted;
    copy_string(r.outcome, out.outcome, sizeof out.outcome);
    out.stamp = r.stamp;
    records_.push_back(out);
  }
  message_.commands._buffer = records_.data();
  message_.commands._length = message_.commands._maximum = static_cast<std::uint32_t>(records_.size());
  message_.selection = {v.selection.number, v.selection.drone, v.selection.person, static_cast<float>(v.selection.x),
                        static_cast<float>(v.selection.y), v.selection.stamp};
  message_.wall_stamp = v.wall_stamp;
}

std::optional<CameraImage> accept(const cinemesh_msg_CameraImage& m, double now, const Limits& limits, std::string& why) {
  Gate gate(now, limits, why);
  if (!gate.drone_id(m.drone, "drone") || !gate.stamp(m.stamp)) return std::nullopt;
  if (m.jpeg._length < 4 || m.jpeg._buffer[0] != 0xFF || m.jpeg._buffer[1] != 0xD8) {
    why = "jpeg does not start with a JPEG start-of-image marker";
    return std::nullopt;
  }
  if (m.people._length > kMaxCameraPeople) {
    why = "more people than the IDL's bound";
    return std::nullopt;
  }
  CameraImage out{m.drone, m.stamp, std::vector<std::uint8_t>(m.jpeg._buffer, m.jpeg._buffer + m.jpeg._length), {}};
  for (std::uint32_t i = 0; i < m.people._length; ++i) {
    const cinemesh_msg_PersonBox& b = m.people._buffer[i];
    if (!std::isfinite(b.x) || !std::isfinite(b.y) || !(b.width > 0.0F) || !(b.height > 0.0F) || !std::isfinite(b.width) ||
        !std::isfinite(b.height)) {
      why = "people[" + std::to_string(i) + "]: a box is finite, its width and height positive";
      return std::nullopt;
    }
    out.people.push_back({b.id, b.x, b.y, b.width, b.height, b.actor});
  }
  return out;
}

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

cinemesh_msg_DroneState to_message(const DroneState& v) {
  return {v.drone,        v.stamp,           vec(v.position), vec(v.velocity), v.yaw, v.flying_state, v.battery_percent,
          v.failsafe,     v.position_fix};
}

cinemesh_msg_OperatorSettings to_message(const OperatorSettings& v) {
  cinemesh_msg_OperatorSettings m{};
  m.station = 0;
  m.counter = v.counter;
  copy_string(v.operator_name, m.operator_name, sizeof m.operator_name);
  put_settings(v.settings, m);
  m.wall_stamp = v.wall_stamp;
  return m;
}

cinemesh_msg_PlannerSettings to_message(const PlannerSettings& v) {
  cinemesh_msg_PlannerSettings m{};
  m.master = 0;
  m.planner = v.planner;
  m.version = v.version;
  m.operator_counter = v.operator_counter;
  copy_string(v.changed_by, m.changed_by, sizeof m.changed_by);
  put_settings(v.settings, m);
  m.stamp = v.stamp;
  return m;
}

CameraImageMessage::CameraImageMessage(const CameraImage& v) {
  message_.drone = v.drone;
  message_.stamp = v.stamp;
  const std::size_t count = std::min(v.people.size(), kMaxCameraPeople);
  for (std::size_t i = 0; i < count; ++i) {
    const PersonBox& b = v.people[i];
    people_.push_back({b.id, static_cast<float>(b.x), static_cast<float>(b.y), static_cast<float>(b.width),
                       static_cast<float>(b.height), b.actor});
  }
  message_.people._buffer = people_.data();
  message_.people._length = message_.people._maximum = static_cast<std::uint32_t>(people_.size());
  // Cyclone only reads a sequence it is given to write.
  message_.jpeg._buffer = const_cast<std::uint8_t*>(v.jpeg.data());  // NOLINT(cppcoreguidelines-pro-type-const-cast)
  message_.jpeg._length = message_.jpeg._maximum = static_cast<std::uint32_t>(v.jpeg.size());
}

cinemesh_msg_ActorObservation to_message(const ActorObservation& v) {
  return {v.drone, v.stamp, v.frame_stamp, v.seen, vec(v.ray.origin), vec(v.ray.direction), v.ray.angular_height,
          v.ray.confidence, v.wall_stamp, v.quality, v.clear_ahead_s, v.shot_type};
}

cinemesh_msg_DirectorCut to_message(const DirectorCut& v) {
  return {0, v.planner, v.counter, v.stamp, v.camera, v.score, v.shot_type, v.reason, v.ended_score, v.ended_pinned};
}

PlanMessage::PlanMessage(const Plan& plan) {
  points_.reserve(plan.drones.size());
  for (const auto& [drone, waypoints] : plan.drones) {
    cinemesh_msg_DroneWaypoints d{};
    d.drone = drone;
    point_sequence_at(waypoints, points_.emplace_back(), d.waypoints);
    drones_.push_back(d);
  }
  message_.master = plan.master;
  message_.planner = plan.planner;
  message_.counter = plan.counter;
  message_.stamp = plan.stamp;
  message_.step_dt = plan.step_dt;
  message_.total_cost = plan.total_cost;
  message_.wall_stamp = plan.wall_stamp;
  message_.settings_version = plan.settings_version;
  message_.drones._buffer = drones_.data();
  message_.drones._length = message_.drones._maximum = static_cast<std::uint32_t>(drones_.size());
}

TrajectoryMessage::TrajectoryMessage(const TimedPoints& trajectory) {
  message_.drone = trajectory.id;
  message_.counter = trajectory.counter;
  message_.stamp = trajectory.stamp;
  message_.dt = trajectory.dt;
  message_.wall_stamp = trajectory.wall_stamp;
  point_sequence_at(trajectory.points, points_, message_.waypoints);
}

ForecastMessage::ForecastMessage(const TimedPoints& forecast) {
  message_.source = forecast.id;
  message_.counter = forecast.counter;
  message_.stamp = forecast.stamp;
  message_.dt = forecast.dt;
  message_.heading = forecast.heading;
  message_.wall_stamp = forecast.wall_stamp;
  message_.seen_by = forecast.seen_by;
  point_sequence_at(forecast.points, points_, message_.positions);
}

void Rejections::add(const std::string& topic, const std::string& reason) {
  std::string kind;
  for (std::size_t i = 0; i < reason.size();) {
    const bool number_start = std::isdigit(static_cast<unsigned char>(reason[i])) ||
                              (reason[i] == '-' && i + 1 < reason.size() && std::isdigit(static_cast<unsigned char>(reason[i + 1])));
    if (!number_start) {
      kind += reason[i++];
      continue;
    }
    ++i;
    for (; i < reason.size(); ++i) {
      const char c = reason[i];
      const bool exponent_sign = (c == '-' || c == '+') && reason[i - 1] == 'e';
      if (!std::isdigit(static_cast<unsigned char>(c)) && c != '.' && c != 'e' && !exponent_sign) break;
    }
    kind += 'N';
  }
  const std::string key = topic + ": " + kind;
  if (++counts_[key] == 1) examples_[key] = reason;
  ++by_topic_[topic];
  ++total_;
}

}  // namespace cinemesh::msg
