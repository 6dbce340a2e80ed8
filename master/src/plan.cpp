#include "cinemesh/master/plan.hpp"

namespace cinemesh {

std::vector<ActorState> actor_forecast(const ActorScript& script, double t, int steps, double dt) {
  std::vector<ActorState> states;
  states.reserve(static_cast<std::size_t>(steps) + 1);
  for (int step = 0; step <= steps; ++step) states.push_back(script.state_at(t + step * dt));
  return states;
}

PlanningInput in_lattice_frame(PlanningInput input, bool follow_heading) {
  if (!follow_heading) {
    for (ActorState& state : input.actor) state.heading = 0.0;
  }
  return input;
}

}  // namespace cinemesh
