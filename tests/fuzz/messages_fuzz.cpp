// libFuzzer target: the DDS message validators on arbitrary field values (any bits in
// every number, sequence lengths up to past the IDL's bounds). A sample is accepted or
// refused with a reason; an accepted one survives the trip back through its C struct.

#include "cinemesh/common/messages.hpp"

#include <fuzzer/FuzzedDataProvider.h>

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
  switch (in.ConsumeIntegralInRange<int>(0, 6)) {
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
      if (const auto observation = msg::accept(m, now, limits, why)) {
        check(!observation->seen || std::abs(observation->ray.direction.norm() - 1.0) < 1e-9);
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
