// libFuzzer target: the DDS message validators on arbitrary field values (any bits in
// every number, sequence lengths up to past the IDL's bounds, strings terminated or
// not). A sample is accepted or refused with a reason; an accepted one survives the
// trip back through its C struct.

#include "cinemesh/common/messages.hpp"

#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using namespace cinemesh;

double any_double(FuzzedDataProvider& in) {
  // Mostly ordinary numbers, sometimes any bit pattern (NaN, infinities, denormals).
  if (in.ConsumeBool()) return std::bit_cast<double>(in.ConsumeIntegral<std::uint64_t>());
  return in.ConsumeFloatingPointInRange<double>(-1.0e3, 1.0e3);
}

std::vector<cinemesh_msg_Vector3> points(FuzzedDataProvider& in, std::size_t most) {
  std::vector<cinemesh_msg_Vector3> out(in.ConsumeIntegralInRange<std::size_t>(0, most));
  for (auto& p : out) p = {any_double(in), any_double(in), any_double(in)};
  return out;
}

template <typename Sequence>
void point_at(std::vector<cinemesh_msg_Vector3>& storage, Sequence& sequence) {
  sequence._buffer = storage.data();
  sequence._length = sequence._maximum = static_cast<std::uint32_t>(storage.size());
}

void check(bool condition) {
  if (!condition) std::abort();
}

/// Any 32-bit number, mostly near the valid range [low, high] (enumerations, drone ids).
int any_int(FuzzedDataProvider& in, int low, int high) {
  if (in.ConsumeBool()) return in.ConsumeIntegral<int>();
  return in.ConsumeIntegralInRange<int>(low - 2, high + 2);
}

/// A bounded IDL string (char[N], zeroed): any bytes or printable ASCII, of any length
/// up to N, so that it is sometimes not terminated.
template <std::size_t N>
void any_string(FuzzedDataProvider& in, char (&field)[N]) {
  std::string text;
  if (in.ConsumeBool()) {
    text = in.ConsumeBytesAsString(in.ConsumeIntegralInRange<std::size_t>(0, N));
  } else {
    text.resize(in.ConsumeIntegralInRange<std::size_t>(0, N));
    for (char& c : text) c = in.ConsumeIntegralInRange<char>(0x20, 0x7e);
  }
  std::copy(text.begin(), text.end(), field);
}

/// An accepted string fits its IDL field (and so its terminator) and is printable ASCII.
template <std::size_t N>
bool fits(const std::string& text, const char (&)[N]) {
  return text.size() < N && std::all_of(text.begin(), text.end(), [](char c) { return c >= 0x20 && c <= 0x7e; });
}

bool same(const msg::MissionRecord& a, const msg::MissionRecord& b) {
  return a.id == b.id && a.command == b.command && a.drone == b.drone && a.sender == b.sender &&
         a.accepted == b.accepted && a.outcome == b.outcome && a.stamp == b.stamp;
}

bool same(const msg::MissionState& a, const msg::MissionState& b) {
  return a.planner == b.planner && a.counter == b.counter && a.stamp == b.stamp && a.phase == b.phase &&
         a.phase_start == b.phase_start && a.phase_reason == b.phase_reason && a.phase_decided_by == b.phase_decided_by &&
         a.shoot_start == b.shoot_start &&
         a.shoot_duration == b.shoot_duration && a.orders == b.orders && a.go == b.go && a.no_go == b.no_go &&
         a.wall_stamp == b.wall_stamp && a.commands.size() == b.commands.size() &&
         std::equal(a.commands.begin(), a.commands.end(), b.commands.begin(),
                    [](const msg::MissionRecord& x, const msg::MissionRecord& y) { return same(x, y); });
}

bool same(const msg::MissionCommand& a, const msg::MissionCommand& b) {
  return a.id == b.id && a.command == b.command && a.drone == b.drone && a.sender == b.sender && a.wall_stamp == b.wall_stamp;
}

/// An accepted sample, written back through its outgoing holder, is accepted again; a
/// refused one says why.
template <typename Holder, typename Raw>
void round_trips(const Raw& m, double now, const msg::Limits& limits) {
  std::string why;
  if (const auto value = msg::accept(m, now, limits, why)) {
    const Holder again(*value);
    check(msg::accept(again.get(), now, limits, why).has_value());
  } else {
    check(!why.empty());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const double now = in.ConsumeFloatingPointInRange<double>(0.0, 1.0e4);
  const msg::Limits limits;
  std::string why;
  switch (in.ConsumeIntegralInRange<int>(0, 9)) {
    case 0: {
      std::vector<std::vector<cinemesh_msg_Vector3>> storage(in.ConsumeIntegralInRange<std::size_t>(0, 20));
      std::vector<cinemesh_msg_DroneWaypoints> drones(storage.size());
      for (std::size_t i = 0; i < storage.size(); ++i) {
        drones[i].drone = in.ConsumeIntegralInRange<int>(-2, 20);
        storage[i] = points(in, 40);
        point_at(storage[i], drones[i].waypoints);
      }
      cinemesh_msg_Plan m{};
      m.master = in.ConsumeIntegral<int>();
      m.planner = in.ConsumeIntegralInRange<int>(-2, 20);
      m.counter = in.ConsumeIntegral<std::uint32_t>();
      m.stamp = any_double(in);
      m.step_dt = any_double(in);
      m.total_cost = any_double(in);
      m.wall_stamp = any_double(in);
      m.drones._buffer = drones.data();
      m.drones._length = m.drones._maximum = static_cast<std::uint32_t>(drones.size());
      if (const auto plan = msg::accept(m, now, limits, why)) {
        const msg::PlanMessage again(*plan);
        const auto back = msg::accept(again.get(), now, limits, why);
        check(back && back->drones == plan->drones && back->counter == plan->counter);
      } else {
        check(!why.empty());
      }
      break;
    }
    case 1: {
      cinemesh_msg_DroneState m{};
      m.drone = in.ConsumeIntegralInRange<int>(-2, 20);
      m.stamp = any_double(in);
      m.position = {any_double(in), any_double(in), any_double(in)};
      m.velocity = {any_double(in), any_double(in), any_double(in)};
      m.yaw = any_double(in);
      m.flying_state = in.ConsumeIntegral<int>();
      m.battery_percent = in.ConsumeIntegral<int>();
      m.failsafe = in.ConsumeIntegral<int>();
      m.position_fix = in.ConsumeBool();
      if (const auto state = msg::accept(m, now, limits, why)) {
        check(msg::accept(msg::to_message(*state), now, limits, why).has_value());
      } else {
        check(!why.empty());
      }
      break;
    }
    case 2: {
      std::vector<cinemesh_msg_Vector3> storage = points(in, 80);
      cinemesh_msg_ExpectedTrajectory m{};
      m.drone = in.ConsumeIntegralInRange<int>(-2, 20);
      m.counter = in.ConsumeIntegral<std::uint32_t>();
      m.stamp = any_double(in);
      m.dt = any_double(in);
      m.wall_stamp = any_double(in);
      point_at(storage, m.waypoints);
      round_trips<msg::TrajectoryMessage>(m, now, limits);
      break;
    }
    case 3: {
      cinemesh_msg_ActorObservation m{};
      m.drone = in.ConsumeIntegralInRange<int>(-2, 20);
      m.stamp = any_double(in);
      m.frame_stamp = any_double(in);
      m.seen = in.ConsumeBool();
      m.origin = {any_double(in), any_double(in), any_double(in)};
      m.direction = {any_double(in), any_double(in), any_double(in)};
      m.angular_height = any_double(in);
      m.confidence = any_double(in);
      m.wall_stamp = any_double(in);
      m.quality = any_double(in);
      m.clear_ahead_s = any_double(in);
      m.shot_type = any_int(in, -2, 12);
      if (const auto observation = msg::accept(m, now, limits, why)) {
        check(!observation->seen || std::abs(observation->ray.direction.norm() - 1.0) < 1e-9);
        check(observation->quality >= 0.0 && observation->quality <= 1.0 && std::isfinite(observation->clear_ahead_s));
        check(msg::accept(msg::to_message(*observation), now, limits, why).has_value());
      } else {
        check(!why.empty());
      }
      break;
    }
    case 4: {
      // The operator's settings: any bytes in the name (terminated or not), any numbers.
      cinemesh_msg_OperatorSettings m{};
      const std::string name = in.ConsumeBytesAsString(sizeof m.operator_name);
      std::copy(name.begin(), name.end(), m.operator_name);
      m.counter = in.ConsumeIntegral<std::uint32_t>();
      m.weights = {any_double(in), any_double(in), any_double(in), any_double(in), any_double(in), any_double(in)};
      m.rules = {any_double(in), any_double(in), any_double(in), in.ConsumeIntegral<int>(), any_double(in), any_double(in)};
      m.pinned_camera = in.ConsumeIntegral<int>();
      m.wall_stamp = any_double(in);
      if (const auto settings = msg::accept(m, why)) {
        check(settings->operator_name.size() < sizeof m.operator_name);
        const msg::OperatorSettings copy = *settings;
        const auto back = msg::accept(msg::to_message(copy), why);
        check(back && back->settings == settings->settings && back->operator_name == settings->operator_name);
        PlannerConfig config;
        (void)check_shot_settings(settings->settings, 3, config);  // any verdict, no crash
      } else {
        check(!why.empty());
      }
      break;
    }
    case 5: {
      std::vector<std::uint8_t> bytes = in.ConsumeBytes<std::uint8_t>(in.ConsumeIntegralInRange<std::size_t>(0, 64));
      cinemesh_msg_CameraImage m{};
      m.drone = in.ConsumeIntegralInRange<int>(-2, 20);
      m.stamp = any_double(in);
      m.jpeg._buffer = bytes.data();
      m.jpeg._length = m.jpeg._maximum = static_cast<std::uint32_t>(bytes.size());
      if (const auto image = msg::accept(m, now, limits, why)) {
        check(image->jpeg == bytes);
      } else {
        check(!why.empty());
      }
      break;
    }
    case 6: {
      // The mission's state: any phase, orders and command records up to past the IDL's
      // bounds (16, 8), any strings.
      std::vector<std::int32_t> orders(in.ConsumeIntegralInRange<std::size_t>(0, 20));
      for (auto& o : orders) o = any_int(in, 0, 2);
      std::vector<cinemesh_msg_MissionCommandRecord> records(in.ConsumeIntegralInRange<std::size_t>(0, 10));
      for (auto& r : records) {
        r.id = in.ConsumeIntegral<std::uint32_t>();
        r.command = any_int(in, 0, kMissionCommandCount - 1);
        r.drone = any_int(in, -1, 15);
        any_string(in, r.sender);
        r.accepted = in.ConsumeBool();
        any_string(in, r.outcome);
        r.stamp = any_double(in);
      }
      cinemesh_msg_MissionState m{};
      m.master = in.ConsumeIntegral<int>();
      m.planner = any_int(in, 0, 16);
      m.counter = in.ConsumeIntegral<std::uint32_t>();
      m.stamp = any_double(in);
      m.phase = any_int(in, 0, kMissionPhaseCount - 1);
      m.phase_start = any_double(in);
      any_string(in, m.phase_reason);
      m.phase_decided_by = any_int(in, -1, 17);
      m.shoot_start = any_double(in);
      m.shoot_duration = any_double(in);
      m.orders._buffer = orders.data();
      m.orders._length = m.orders._maximum = static_cast<std::uint32_t>(orders.size());
      m.go = in.ConsumeBool();
      any_string(in, m.no_go);
      m.commands._buffer = records.data();
      m.commands._length = m.commands._maximum = static_cast<std::uint32_t>(records.size());
      m.wall_stamp = any_double(in);
      if (const auto state = msg::accept(m, why)) {
        check(state->orders.size() == orders.size() && state->orders.size() <= 16);
        check(state->commands.size() == records.size() && state->commands.size() <= msg::kMaxMissionRecords);
        check(static_cast<int>(state->phase) == m.phase && state->planner == m.planner &&
              state->phase_decided_by == m.phase_decided_by);
        check(fits(state->phase_reason, m.phase_reason) && fits(state->no_go, m.no_go));
        for (std::size_t i = 0; i < records.size(); ++i) {
          check(fits(state->commands[i].sender, records[i].sender) && fits(state->commands[i].outcome, records[i].outcome));
        }
        const msg::MissionStateMessage again(*state);
        const auto back = msg::accept(again.get(), why);
        check(back && same(*back, *state));
      } else {
        check(!why.empty());
      }
      break;
    }
    case 7: {
      // An operator's mission command: any command, drone, sender and stamp.
      cinemesh_msg_MissionCommand m{};
      m.id = in.ConsumeIntegral<std::uint32_t>();
      m.command = any_int(in, 0, kMissionCommandCount - 1);
      m.drone = any_int(in, -1, 15);
      any_string(in, m.sender);
      m.wall_stamp = any_double(in);
      if (const auto command = msg::accept(m, why)) {
        check(static_cast<int>(command->command) == m.command && command->drone == m.drone && command->id == m.id);
        check(fits(command->sender, m.sender));
        const auto back = msg::accept(msg::to_message(*command), why);
        check(back && same(*back, *command));
      } else {
        check(!why.empty());
      }
      break;
    }
    case 8: {
      // A director's cut: any camera, reason, planner and scores.
      cinemesh_msg_DirectorCut m{};
      m.director = any_int(in, -1, 1);
      m.planner = any_int(in, -1, 17);
      m.counter = in.ConsumeIntegral<std::uint32_t>();
      m.stamp = any_double(in);
      m.camera = any_int(in, -2, 17);
      m.score = any_double(in);
      m.shot_type = any_int(in, -2, 12);
      m.reason = any_int(in, -1, 8);
      m.ended_score = any_double(in);
      m.ended_pinned = in.ConsumeBool();
      if (const auto cut = msg::accept(m, limits, why)) {
        check(cut->camera >= -1 && cut->camera < limits.max_drones && cut->reason >= 0 && cut->reason <= msg::kLastCutReason);
        const auto back = msg::accept(msg::to_message(*cut), limits, why);
        check(back && back->camera == cut->camera && back->counter == cut->counter && back->reason == cut->reason);
      } else {
        check(!why.empty());
      }
      break;
    }
    default: {
      std::vector<cinemesh_msg_Vector3> storage = points(in, 80);
      cinemesh_msg_ActorForecast m{};
      m.seen_by = in.ConsumeIntegralInRange<int>(-3, 20);
      m.source = in.ConsumeIntegralInRange<int>(-3, 20);
      m.counter = in.ConsumeIntegral<std::uint32_t>();
      m.stamp = any_double(in);
      m.dt = any_double(in);
      m.heading = any_double(in);
      m.wall_stamp = any_double(in);
      point_at(storage, m.positions);
      round_trips<msg::ForecastMessage>(m, now, limits);
      break;
    }
  }
  return 0;
}
