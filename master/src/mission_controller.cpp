#include "cinemesh/master/mission_controller.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>

namespace cinemesh {
namespace {

// ARSDK3 flying states (onboard/arsdk_codec.hpp's FlyingState; the controller keeps to numbers).
constexpr int kLanded = 0;
constexpr int kHovering = 2;
constexpr int kFlying = 3;
constexpr int kEmergency = 5;

bool up(const DroneReport& d, DroneOrder order) {
  return order != DroneOrder::Fly || (d.reporting && (d.flying_state == kHovering || d.flying_state == kFlying));
}

bool down(const DroneReport& d, DroneOrder order) {
  return order == DroneOrder::Emergency || (d.reporting && (d.flying_state == kLanded || d.flying_state == kEmergency));
}

bool landed(const DroneReport& d, DroneOrder /*order*/) { return d.reporting && d.flying_state == kLanded; }

std::string joined(const std::vector<std::string>& parts) {
  std::string out;
  for (const std::string& part : parts) out += (out.empty() ? "" : ", ") + part;
  return out;
}

}  // namespace

MissionController::MissionController(MissionConfig config, std::string name)
    : config_(std::move(config)),
      name_(std::move(name)),
      orders_(config_.starts.size(), DroneOrder::Fly),
      homes_(config_.starts.size()) {
  phases_.push_back({MissionPhase::Preflight, 0.0, name_, "started"});
}

void MissionController::enter(MissionPhase next, double time, std::string reason) {
  phase_ = next;
  phase_start_ = time;
  if (next == MissionPhase::Shoot && !shoot_start_) shoot_start_ = time;
  if (next == MissionPhase::Shoot) shoot_armed_ = false;
  phases_.push_back({next, time, name_, std::move(reason)});
}

double MissionController::shoot_time(double time) const { return shoot_start_ ? std::max(0.0, time - *shoot_start_) : 0.0; }

bool MissionController::every(const MissionInputs& in, bool (*test)(const DroneReport&, DroneOrder)) const {
  for (std::size_t i = 0; i < orders_.size(); ++i) {
    const DroneReport none;
    if (!test(i < in.drones.size() ? in.drones[i] : none, orders_[i])) return false;
  }
  return true;
}

bool MissionController::at_starts(const MissionInputs& in, double height_tolerance) const {
  for (std::size_t i = 0; i < orders_.size(); ++i) {
    if (orders_[i] != DroneOrder::Fly) continue;
    if (i >= in.drones.size() || !in.drones[i].reporting) return false;
    const Vec3 off = in.drones[i].position - config_.starts[i];
    if (off.head<2>().norm() > config_.at_start_tolerance || std::abs(off.z()) > height_tolerance) return false;
  }
  return true;
}

std::vector<PreflightCheck> MissionController::preflight(const MissionInputs& in) const {
  std::vector<std::string> silent, unfixed, low, homeless;
  for (std::size_t i = 0; i < orders_.size(); ++i) {
    const std::string drone = fmt::format("drone {}", i);
    if (i >= in.drones.size() || !in.drones[i].reporting) {
      silent.push_back(drone);
      continue;
    }
    const DroneReport& d = in.drones[i];
    if (!d.position_fix) unfixed.push_back(drone);
    if (d.battery_percent < config_.min_battery_percent) {
      low.push_back(fmt::format("{} at {} % (needs {} %)", drone, d.battery_percent, config_.min_battery_percent));
    }
    if (!homes_[i]) homeless.push_back(drone);
  }
  const auto check = [](std::string name, const std::vector<std::string>& failing, const std::string& what) {
    return PreflightCheck{std::move(name), failing.empty(), failing.empty() ? "" : joined(failing) + what};
  };
  return {check("drones reporting", silent, ": no state on DDS (node down, or its Bebop not answering)"),
          check("position fix", unfixed, ": no position fix"),
          check("battery", low, ""),
          check("home recorded", homeless, ": no landed position with a fix yet"),
          PreflightCheck{"actor seen", in.actor_seen, in.actor_seen ? "" : "no camera sees the actor"}};
}

bool MissionController::go(const std::vector<PreflightCheck>& checks) {
  for (const PreflightCheck& c : checks) {
    if (!c.ok) return false;
  }
  return true;
}

bool MissionController::update(const MissionInputs& in) {
  if (!started_) {  // the preflight starts with the first look at the team (the wall clock's time, or a bench's)
    started_ = true;
    phase_start_ = in.time;
    phases_.front().time = in.time;
  }
  for (std::size_t i = 0; i < homes_.size() && i < in.drones.size(); ++i) {
    const DroneReport& d = in.drones[i];
    if (!homes_[i] && d.reporting && d.position_fix && d.flying_state == kLanded) homes_[i] = d.position;
  }
  const double t = in.time;
  const double in_phase = t - phase_start_;
  const MissionPhase before = phase_;
  switch (phase_) {
    case MissionPhase::Preflight:
      // An automatic take-off waits for go to hold half a second, then goes on the next whole
      // second: a flickering check takes no one up, and runs on a bench's clock are alike.
      if (const std::vector<PreflightCheck> checks = preflight(in); config_.automatic && go(checks)) {
        if (!go_since_) go_since_ = t;
        if (t + 1e-9 >= std::ceil(*go_since_ + 0.5)) enter(MissionPhase::TakeOff, t, "preflight go (automatic)");
      } else if (config_.preflight_timeout > 0.0 && in_phase > config_.preflight_timeout) {
        std::vector<std::string> failing;
        for (const PreflightCheck& c : checks) {
          if (!c.ok) failing.push_back(c.name + ": " + c.detail);
        }
        enter(MissionPhase::Done, t,
              fmt::format("no take-off within {:.0f} s, nothing took off{}{}", config_.preflight_timeout,
                          failing.empty() ? "" : ": ", joined(failing)));
      }
      if (phase_ == MissionPhase::Preflight && !(config_.automatic && go(preflight(in)))) go_since_.reset();
      break;
    case MissionPhase::TakeOff:
      if (every(in, up)) {
        enter(MissionPhase::Climb, t, "every drone in the air");
      } else if (in_phase > config_.phase_timeout) {
        enter(MissionPhase::Climb, t, fmt::format("take-off cut short after {:.0f} s", config_.phase_timeout));
      }
      break;
    case MissionPhase::Climb:
      if (!config_.automatic && !shoot_armed_) break;  // the operator starts the shoot
      if (at_starts(in)) {
        enter(MissionPhase::Shoot, t, shoot_armed_ ? "every drone at its start (shoot armed by the operator)"
                                                   : "every drone at its start (automatic)");
      } else if (in_phase > config_.phase_timeout) {
        enter(MissionPhase::Shoot, t, fmt::format("climb cut short after {:.0f} s", config_.phase_timeout));
      }
      break;
    case MissionPhase::Shoot:
    case MissionPhase::Hold:
      if (shoot_time(t) + 1e-9 >= config_.shoot_duration) enter(MissionPhase::Return, t, "the script is over");
      break;
    case MissionPhase::Return:
      // Over the take-off spot is enough to land: a drone kept a little higher by a crown beside it is there.
      if (at_starts(in, config_.above_home_tolerance)) {
        enter(MissionPhase::Land, t, "every drone above its take-off spot");
      } else if (in_phase > config_.return_timeout) {
        enter(MissionPhase::Land, t, fmt::format("return cut short after {:.0f} s", config_.return_timeout));
      }
      break;
    case MissionPhase::Land:
      if (every(in, down)) {
        all_landed_ = every(in, landed);
        enter(MissionPhase::Done, t, all_landed_ ? "every drone landed" : "every drone down (not all landed)");
      } else if (in_phase > config_.phase_timeout) {
        enter(MissionPhase::Done, t, fmt::format("landing cut short after {:.0f} s", config_.phase_timeout));
      }
      break;
    case MissionPhase::Done:
      break;
  }
  return phase_ != before;
}

std::string MissionController::refusal(const MissionCommand& c, const MissionInputs& in) const {
  const int n = static_cast<int>(orders_.size());
  const std::string now = fmt::format("the mission is in {}", to_string(phase_));
  if (names_a_drone(c.kind)) {
    if (c.drone < 0 || c.drone >= n) return fmt::format("drone {} is not in the team (drones 0..{})", c.drone, n - 1);
    if (c.kind == MissionCommandKind::Select) {
      if (c.x < 0.0 || c.y < 0.0) return fmt::format("select: the click ({:.0f}, {:.0f}) is outside the image", c.x, c.y);
      return phase_ == MissionPhase::Done ? "select: " + now + " (the flight is over)" : std::string();
    }
    const DroneOrder order = orders_[static_cast<std::size_t>(c.drone)];
    if (order == DroneOrder::Emergency) return fmt::format("drone {}'s motors are already stopped", c.drone);
    if (!airborne(phase_)) return fmt::format("drone {} is not flying: {}", c.drone, now);
    if (c.kind == MissionCommandKind::Land && order == DroneOrder::Land) return fmt::format("drone {} is already landing", c.drone);
    return {};
  }
  switch (c.kind) {
    case MissionCommandKind::TakeOff: {
      if (phase_ != MissionPhase::Preflight) return "take-off: " + now + " (the team took off already)";
      std::vector<std::string> failing;
      for (const PreflightCheck& check : preflight(in)) {
        if (!check.ok) failing.push_back(check.name + ": " + check.detail);
      }
      return failing.empty() ? std::string() : "preflight is no-go: " + joined(failing);
    }
    case MissionCommandKind::Shoot:
      if (phase_ == MissionPhase::Hold) return {};
      if (phase_ != MissionPhase::Climb && phase_ != MissionPhase::TakeOff) {
        return "shoot: " + now + " (the shoot starts from the start positions, after take-off)";
      }
      return shoot_armed_ ? "shoot: armed already (it starts once every drone is at its start)" : std::string();
    case MissionCommandKind::Stop:
      if (phase_ != MissionPhase::Climb && phase_ != MissionPhase::Shoot && phase_ != MissionPhase::Hold) {
        return "stop: " + now + " (there is no shoot to stop)";
      }
      return {};
    case MissionCommandKind::Hold:
      return phase_ == MissionPhase::Shoot ? std::string() : "hold: " + now + " (only a shoot can be held)";
    case MissionCommandKind::LandAll:
      if (phase_ == MissionPhase::Land) return "land-all: the team is landing already";
      return airborne(phase_) ? std::string() : "land-all: " + now + " (nothing is in the air)";
    default:
      return "unknown command";
  }
}

CommandRecord MissionController::command(const MissionCommand& c, const MissionInputs& in) {
  CommandRecord record{c, in.time, false, refusal(c, in)};
  if (record.outcome.empty()) {
    record.accepted = true;
    const std::string by = fmt::format("{} from {}", to_string(c.kind), c.sender);
    switch (c.kind) {
      case MissionCommandKind::TakeOff: enter(MissionPhase::TakeOff, in.time, by); break;
      case MissionCommandKind::Shoot:
        if (phase_ == MissionPhase::TakeOff || (phase_ == MissionPhase::Climb && !at_starts(in))) {
          shoot_armed_ = true;
        } else {
          enter(MissionPhase::Shoot, in.time, by);
        }
        break;
      case MissionCommandKind::Stop: enter(MissionPhase::Return, in.time, by); break;
      case MissionCommandKind::Hold: enter(MissionPhase::Hold, in.time, by); break;
      case MissionCommandKind::LandAll: enter(MissionPhase::Land, in.time, by); break;
      case MissionCommandKind::Land: orders_[static_cast<std::size_t>(c.drone)] = DroneOrder::Land; break;
      case MissionCommandKind::Emergency: orders_[static_cast<std::size_t>(c.drone)] = DroneOrder::Emergency; break;
      case MissionCommandKind::Select:
        selection_ = {selection_.number + 1, c.drone, c.person, c.x, c.y, in.time};
        break;
    }
    record.outcome = c.kind == MissionCommandKind::Select
                         ? fmt::format("the actor is the person at ({:.0f}, {:.0f}) in drone {}'s camera{}", c.x, c.y, c.drone,
                                       c.person >= 0 ? fmt::format(" (its person {})", c.person) : std::string())
                     : names_a_drone(c.kind)
                         ? fmt::format("drone {} ordered to {}", c.drone, to_string(orders_[static_cast<std::size_t>(c.drone)]))
                     : c.kind == MissionCommandKind::Shoot && shoot_armed_
                         ? std::string("shoot armed: it starts once every drone is at its start")
                         : fmt::format("mission now in {}", to_string(phase_));
  }
  commands_.push_back(record);
  return record;
}

void MissionController::adopt(const MissionSnapshot& s, double time) {
  if (s.orders.size() == orders_.size()) orders_ = s.orders;
  if (s.shoot_start) shoot_start_ = s.shoot_start;
  shoot_armed_ = s.shoot_armed;
  selection_ = s.selection;
  if (s.phase == phase_ && std::abs(s.phase_start - phase_start_) < 1e-9) return;
  const bool changed = s.phase != phase_;
  phase_ = s.phase;
  phase_start_ = s.phase_start;
  if (changed) phases_.push_back({s.phase, time, s.decided_by, s.reason});
}

}  // namespace cinemesh
