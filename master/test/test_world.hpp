#pragma once
// Small worlds and planning inputs for the planner tests.

#include "cinemesh/common/scenario.hpp"
#include "cinemesh/common/seeded_random.hpp"
#include "cinemesh/master/plan.hpp"

#include <numbers>
#include <string>

namespace cinemesh::test {

/// A 20 m x 20 m world at 0.25 m with a few obstacles near the origin and the given
/// lattice; the grid is centred so that 90-degree turns map voxels onto voxels. The tests
/// plan at random instants near the origin (random_input): the scripted walk, in a corner
/// away from every obstacle (the shifted ones of the planner tests too), only makes it a
/// scenario.
inline Scenario small_world(const std::string& lattice = "{n_theta: 8, n_phi: 3, n_rho: 3, steps: 3}",
                            const std::string& obstacles = "") {
  const std::string default_obstacles = R"(
  - {type: box, center: [2.6, 1.1, 1.5], size: [0.9, 2.3, 3.0]}
  - {type: tree, base: [-2.1, 2.9], trunk_height: 2.5, crown_radius: 1.3, occupancy: 0.7}
  - {type: wall, from: [-3.1, -2.6], to: [1.9, -3.3], thickness: 0.4, height: 4.1}
)";
  return parse_scenario(R"(name: small
world:
  bounds: {min: [-10, -10, 0], max: [10, 10, 9]}
  resolution: 0.25
obstacles:)" + (obstacles.empty() ? default_obstacles : obstacles) + R"(
actor:
  start: [-6.0, 6.0]
  path:
    - {to: [-4.0, 6.0], speed: 1.1}
    - {to: [-4.0, 4.5], speed: 1.3}
drones:
  count: 3
planner:
  lattice: )" + lattice + R"(
  check_moves: false  # cells only, as the exact and reference planners see them
  priors:
    - {type: no_overhead}
)",
                        "small.yaml");
}

/// A planning instant: the actor standing or walking, drones at random spots 2-7 m around it.
inline PlanningInput random_input(const Scenario& scenario, std::uint64_t seed, int drones) {
  SeededRandom random(seed);
  PlanningInput input;
  const int steps = scenario.planner.lattice.steps;
  ActorState actor;
  actor.position = Vec3(random.uniform(-1.0, 1.0), random.uniform(-1.0, 1.0), 0.9);
  actor.heading = random.uniform(-std::numbers::pi, std::numbers::pi);
  const Vec3 velocity(random.uniform(-1.0, 1.0), random.uniform(-1.0, 1.0), 0.0);
  for (int step = 0; step <= steps; ++step) {
    ActorState s = actor;
    s.position += velocity * step * scenario.planner.lattice.step_dt;
    input.actor.push_back(s);
  }
  for (int i = 0; i < drones; ++i) {
    const double rho = random.uniform(2.0, 7.0);
    const double theta = random.uniform(0.0, 2.0 * std::numbers::pi);
    const double phi = random.uniform(0.2, 1.3);
    input.drones.emplace_back(actor.position +
                           rho * Vec3(std::cos(theta) * std::sin(phi), std::sin(theta) * std::sin(phi), std::cos(phi)));
  }
  return input;
}

}  // namespace cinemesh::test
