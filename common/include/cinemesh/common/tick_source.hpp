#pragma once
/// @file
/// The ticks a node's loop runs on. By default the wall clock: a tick every dt on the
/// mission clock (mission_time()), the same numbers on every machine of a mesh whose
/// clocks agree (NTP). With --sim-time, the bench's simulated time, the way ROS nodes
/// follow /clock under use_sim_time: its ticks also carry the lock-step barrier's counts.

#include "cinemesh/common/topics.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace cinemesh {

/// The mission clock's epoch: 2026-01-01T00:00:00Z [Unix s]. Times on the wall clock are
/// seconds since it, so that tick numbers (and the counters made from them, 32 bits at
/// 50 Hz) last until 2028-09.
inline constexpr double kMissionEpoch = 1767225600.0;

/// The wall clock as the mission clock: seconds since kMissionEpoch.
double mission_time();

/// One tick of a node's loop.
struct Tick {
  std::uint64_t tick = 0;
  double time = 0.0;  ///< [s]: simulated, or the mission clock.
  double dt = 0.02;
  bool simulated = false;  ///< From the bench's SimClock (lock-step barrier counts below), not the wall clock.
  bool over = false;       ///< The bench closed its clock: a node following it ends.
  std::uint32_t mission = 0;   ///< SimClock::mission (0 on the wall clock: nobody to wait for).
  std::uint32_t forecast = 0;  ///< SimClock::forecast (likewise).
  std::vector<std::uint32_t> published, sent, states;  ///< SimClock's barrier counts (empty on the wall clock).
};

class TickSource {
 public:
  /// Follows the bench's clock on @p topics when @p sim_time, else ticks every @p dt of the wall
  /// clock, each tick @p lead seconds before its time (the master wakes before the drones, so
  /// that its plan of tick k is in before they take tick k's data).
  TickSource(const dds::Topics& topics, bool sim_time, double dt = 0.02, double lead = 0.0);

  /// The next tick: the bench's newest (nullopt when none came within half a second; a
  /// tick may come again when the bench resends it), or the wall clock's next one.
  std::optional<Tick> next();
  bool simulated() const { return clock_.has_value(); }

 private:
  std::optional<dds::Reader<cinemesh_msg_SimClock>> clock_;
  std::optional<dds::WaitSet> waitset_;
  double dt_;
  double lead_;
  std::optional<std::uint64_t> last_wall_tick_;
};

}  // namespace cinemesh
