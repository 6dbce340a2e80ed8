#pragma once
/// @file
/// The shoot's timeline, run by the bench from the drones' ground truth: take-off,
/// climb to the start positions, the shoot (the actor's script runs), return to
/// launch, landing, done. A phase that does not finish in time is cut short, so a
/// stuck drone never hangs a run.

#include "cinemesh/hil/bench.hpp"

namespace cinemesh::hil {

enum class Phase { TakeOff = 0, Climb = 1, Shoot = 2, Return = 3, Land = 4, Done = 5 };

/// A printable name ("shoot").
const char* to_string(Phase phase);

class Mission {
 public:
  /// @p starts: each drone's hover position before the shoot; @p shoot_duration: seconds of script.
  Mission(std::vector<Vec3> starts, double shoot_duration, double phase_timeout = 20.0);

  /// Moves to the next phase when the drones are there (starting and stopping the
  /// bench's shoot); true when the phase changed.
  bool update(Bench& bench);
  Phase phase() const { return phase_; }
  /// Ends the shoot early (Ctrl-C): the drones land where they are.
  void land_now(Bench& bench);
  const std::vector<Vec3>& starts() const { return starts_; }
  /// Every drone landed at the end (not crashed, not cut short).
  bool all_landed() const { return all_landed_; }

 private:
  void enter(Phase next, double time);

  std::vector<Vec3> starts_;
  double shoot_duration_;
  double phase_timeout_;
  Phase phase_ = Phase::TakeOff;
  double phase_start_ = 0.0;
  bool all_landed_ = false;
};

}  // namespace cinemesh::hil
