#include "cinemesh/master/plan.hpp"

namespace cinemesh {

std::vector<ActorState> actor_forecast(const ActorScript& script, double t, int steps, double dt) {
  std::vector<ActorState> states;
  states.reserve(static_cast<std::size_t>(steps) + 1);
  for (int step = 0; step <= steps; ++step) states.push_back(script.state_at(t + step * dt));
  return states;
}

void ViewpointHistory::add(double now, const std::vector<int>& ids, const Plan& plan) {
  for (const DronePlan& drone : plan.drones) {
    if (drone.cells.empty() || drone.id < 0 || static_cast<std::size_t>(drone.id) >= ids.size()) continue;
    auto& cells = cells_[ids[static_cast<std::size_t>(drone.id)]];
    cells.emplace_back(now, drone.cells.front());
    while (!cells.empty() && cells.front().first < now - memory_s_) cells.pop_front();
  }
}

std::vector<int> ViewpointHistory::recent(int id, double now) const {
  std::vector<int> out;
  const auto found = cells_.find(id);
  if (found == cells_.end()) return out;
  for (const auto& [t, cell] : found->second) {
    if (t >= now - memory_s_ && t <= now) out.push_back(cell);
  }
  return out;
}

PlanningInput in_lattice_frame(PlanningInput input, bool follow_heading) {
  if (!follow_heading) {
    for (ActorState& state : input.actor) state.heading = 0.0;
  }
  return input;
}

}  // namespace cinemesh
