#include "cinemesh/hil/mission.hpp"

namespace cinemesh::hil {
namespace {

using arsdk::FlyingState;

bool every(const Bench& bench, std::initializer_list<FlyingState> states) {
  for (int i = 0; i < bench.drone_count(); ++i) {
    const FlyingState s = bench.airframe(i).state().flying_state;
    if (std::find(states.begin(), states.end(), s) == states.end()) return false;
  }
  return true;
}

}  // namespace

const char* to_string(Phase phase) {
  switch (phase) {
    case Phase::TakeOff: return "take-off";
    case Phase::Climb: return "climb";
    case Phase::Shoot: return "shoot";
    case Phase::Return: return "return";
    case Phase::Land: return "land";
    case Phase::Done: return "done";
  }
  return "unknown";
}

Mission::Mission(std::vector<Vec3> starts, double shoot_duration, double phase_timeout)
    : starts_(std::move(starts)), shoot_duration_(shoot_duration), phase_timeout_(phase_timeout) {}

void Mission::enter(Phase next, double time) {
  phase_ = next;
  phase_start_ = time;
}

void Mission::land_now(Bench& bench) {
  if (phase_ == Phase::Land || phase_ == Phase::Done) return;
  bench.stop_shoot();
  enter(Phase::Land, bench.time());
}

bool Mission::update(Bench& bench) {
  const double t = bench.time();
  const bool late = t - phase_start_ > phase_timeout_;
  const auto at_starts = [&] {
    for (int i = 0; i < bench.drone_count(); ++i) {
      if ((bench.airframe(i).state().position - starts_[static_cast<std::size_t>(i)]).norm() > 0.5) return false;
    }
    return true;
  };
  const Phase before = phase_;
  switch (phase_) {
    case Phase::TakeOff:
      if (every(bench, {FlyingState::Hovering, FlyingState::Flying}) || late) enter(Phase::Climb, t);
      break;
    case Phase::Climb:
      if (at_starts() || late) {
        bench.start_shoot();
        enter(Phase::Shoot, t);
      }
      break;
    case Phase::Shoot:
      if (bench.script_time() >= shoot_duration_) {
        bench.stop_shoot();
        enter(Phase::Return, t);
      }
      break;
    case Phase::Return:
      // Climbing over the obstacles and back takes longer than the other phases.
      if (at_starts() || t - phase_start_ > 3.0 * phase_timeout_) enter(Phase::Land, t);
      break;
    case Phase::Land:
      all_landed_ = every(bench, {FlyingState::Landed});
      if (all_landed_ || every(bench, {FlyingState::Landed, FlyingState::Emergency}) || late) enter(Phase::Done, t);
      break;
    case Phase::Done:
      break;
  }
  return phase_ != before;
}

}  // namespace cinemesh::hil
